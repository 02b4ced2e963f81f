MODULE duplicate_decl;
(* expect: compile "duplicate|already|redeclared|twice" line=4 *)
VAR x: INTEGER;
    x: REAL;
BEGIN
  x := 1
END duplicate_decl.
