MODULE unknown_import_name;
(* expect: compile "WriteNumber" *)
FROM InOut IMPORT WriteLn, WriteNumber;
BEGIN
  WriteNumber(3); WriteLn
END unknown_import_name.
