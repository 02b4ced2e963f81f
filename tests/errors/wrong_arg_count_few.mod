MODULE wrong_arg_count_few;
(* expect: compile "argument|parameter" *)
FROM InOut IMPORT WriteInt, WriteLn;
PROCEDURE Add(a, b: INTEGER): INTEGER; BEGIN RETURN a + b END Add;
BEGIN
  WriteInt(Add(1), 0); WriteLn
END wrong_arg_count_few.
