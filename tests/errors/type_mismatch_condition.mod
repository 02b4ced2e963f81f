MODULE type_mismatch_condition;
(* expect: compile "boolean" line=6 gm2=misplaced *)
VAR i: INTEGER;
BEGIN
  i := 1;
  IF i THEN i := 2 END
END type_mismatch_condition.
