MODULE undeclared_proc;
(* expect: compile "undeclared|not declared" *)
FROM InOut IMPORT WriteString, WriteLn;
BEGIN
  WriteString("hi"); WriteLn;
  Frobnicate(3)
END undeclared_proc.
