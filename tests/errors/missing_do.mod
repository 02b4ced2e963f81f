MODULE missing_do;
(* expect: compile "DO" gm2=warning *)
VAR x: INTEGER;
BEGIN
  x := 0;
  WHILE x < 3 INC(x) END
END missing_do.
