MODULE missing_semicolon_decl;
(* expect: compile "';'" gm2=warning *)
VAR x: INTEGER
    y: INTEGER;
BEGIN
  x := 1; y := 2
END missing_semicolon_decl.
