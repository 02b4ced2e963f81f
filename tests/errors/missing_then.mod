MODULE missing_then;
(* expect: compile "THEN" gm2=warning *)
VAR x: INTEGER;
BEGIN
  x := 1;
  IF x > 0 x := 2 END
END missing_then.
