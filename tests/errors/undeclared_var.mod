MODULE undeclared_var;
(* expect: compile "undeclared|not declared" *)
FROM InOut IMPORT WriteInt, WriteLn;
VAR count: INTEGER;
BEGIN
  count := 1;
  WriteInt(cuont, 0); WriteLn
END undeclared_var.
