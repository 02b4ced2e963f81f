MODULE comments;
(* A comment (* with a nested comment (* two deep *) *) still inside *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR (* between keyword and name *) x: INTEGER;
BEGIN
  x := 1 (* x := 2 *);
  (* WriteString("must not print"); WriteLn; *)
  WriteInt(x, 0); WriteLn;
  x := x (* (* *) *) + 41;
  WriteInt(x, 0); WriteLn;
  WriteString("(* not a comment in a string *)"); WriteLn;
  WriteString('*) also fine'); WriteLn
  (* a trailing comment with symbols: ; := END BEGIN " ' *)
END comments.
