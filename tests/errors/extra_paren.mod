MODULE extra_paren;
(* expect: compile "syntax|unexpected|expected" *)
VAR x: INTEGER;
BEGIN
  x := (1 + 2)) * 3
END extra_paren.
