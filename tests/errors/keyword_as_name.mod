MODULE keyword_as_name;
(* expect: compile "syntax|unexpected|expected" *)
VAR x, END: INTEGER;
BEGIN
  x := 1
END keyword_as_name.
