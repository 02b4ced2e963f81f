MODULE type_mismatch_return;
(* expect: compile "type|incompatible|return" *)
PROCEDURE F(x: INTEGER): BOOLEAN;
BEGIN
  RETURN x + 1 END F;
BEGIN
  IF F(1) THEN END
END type_mismatch_return.
