MODULE not_a_procedure;
(* expect: compile "procedure|callable|not a" *)
VAR x: INTEGER;
BEGIN
  x := 1;
  x(2); x := 3
END not_a_procedure.
