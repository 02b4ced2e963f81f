MODULE array_bounds;
(* expect: compile "type mismatch" *)
VAR x: ARRAY [0..1] OF REAL; y: ARRAY [1..2] OF REAL;
BEGIN
  y[1] := 1.0;
  x := y
END array_bounds.
