MODULE statement_in_decls;
(* expect: compile "syntax|unexpected|expected|BEGIN" *)
VAR x: INTEGER;
x := 1;
BEGIN
  x := 2
END statement_in_decls.
