MODULE elsif_after_else;
(* expect: compile "syntax|unexpected|expected|ELSIF" *)
VAR x: INTEGER;
BEGIN
  x := 1;
  IF x > 0 THEN x := 2 ELSE x := 3 ELSIF x < 0 THEN x := 4 END
END elsif_after_else.
