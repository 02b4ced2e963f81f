MODULE var_longreal;
(* expect: compile "type mismatch" *)
VAR r: REAL;
PROCEDURE Halve(VAR x: LONGREAL);
BEGIN
  x := x / 2.0
END Halve;
BEGIN r := 315.0; Halve(r) END var_longreal.
