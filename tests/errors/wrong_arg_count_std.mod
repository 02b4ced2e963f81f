MODULE wrong_arg_count_std;
(* expect: compile "argument|parameter" *)
FROM InOut IMPORT WriteInt, WriteLn;
BEGIN
  WriteInt(5); WriteLn
END wrong_arg_count_std.
