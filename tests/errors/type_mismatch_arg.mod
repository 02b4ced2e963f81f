MODULE type_mismatch_arg;
(* expect: compile "type|incompatible" line=6 *)
FROM InOut IMPORT WriteInt, WriteLn;
PROCEDURE Twice(x: INTEGER): INTEGER; BEGIN RETURN 2 * x END Twice;
BEGIN
  WriteInt(Twice("abc"), 0); WriteLn
END type_mismatch_arg.
