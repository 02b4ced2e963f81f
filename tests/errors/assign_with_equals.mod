MODULE assign_with_equals;
(* expect: compile "syntax|unexpected|expected" *)
VAR x: INTEGER;
BEGIN
  x = 1
END assign_with_equals.
