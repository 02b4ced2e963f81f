MODULE end_name_module;
(* expect: compile "Something" line=6 *)
FROM InOut IMPORT WriteString, WriteLn;
BEGIN
  WriteString("x"); WriteLn
END Something.
