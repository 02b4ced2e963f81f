MODULE return_value_proper;
(* expect: compile "RETURN" *)
PROCEDURE P(x: INTEGER);
BEGIN
  RETURN x + 1 END P;
BEGIN
  P(1)
END return_value_proper.
