MODULE unary_minus_operand;
(* expect: compile "syntax|unexpected|expected" *)
VAR a, b: INTEGER;
BEGIN
  a := 2;
  b := a * -1
END unary_minus_operand.
