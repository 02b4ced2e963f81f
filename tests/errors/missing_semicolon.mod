MODULE missing_semicolon;
(* expect: compile "';'" *)
FROM InOut IMPORT WriteInt, WriteLn;
VAR x, y: INTEGER;
BEGIN
  x := 1 y := 2;
  WriteInt(x + y, 0); WriteLn
END missing_semicolon.
