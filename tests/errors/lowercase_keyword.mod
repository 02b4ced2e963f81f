MODULE lowercase_keyword;
(* expect: compile "syntax|unexpected|expected|missing" *)
VAR x: INTEGER;
BEGIN
  x := 1;
  if x > 0 THEN x := 2 END
END lowercase_keyword.
