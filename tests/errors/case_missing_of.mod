MODULE case_missing_of;
(* expect: compile "OF" *)
VAR x: INTEGER;
BEGIN
  x := 1;
  CASE x 1: x := 2 END
END case_missing_of.
