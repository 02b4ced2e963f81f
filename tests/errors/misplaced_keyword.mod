MODULE misplaced_keyword;
(* expect: compile "syntax|unexpected|expected" *)
VAR x: INTEGER;
BEGIN
  x := 1;
  IF x > 0 THEN x := 2 ELSE x := 3 ELSE x := 4 END
END misplaced_keyword.
