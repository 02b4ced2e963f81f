MODULE div_zero;
(* expect: runtime "zero" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR a, b: INTEGER;
BEGIN
  a := 10; b := 2;
  WriteInt(a DIV b, 0); WriteLn;
  b := b - 2;
  WriteInt(a DIV b, 0); WriteLn
END div_zero.
