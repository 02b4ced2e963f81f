MODULE wrong_arg_count_many;
(* expect: compile "argument|parameter" *)
FROM InOut IMPORT WriteInt, WriteLn;
PROCEDURE Add(a, b: INTEGER): INTEGER; BEGIN RETURN a + b END Add;
BEGIN
  WriteInt(Add(1, 2, 3), 0); WriteLn
END wrong_arg_count_many.
