MODULE mix_longreal;
(* expect: compile "type mismatch" *)
VAR r: REAL; l: LONGREAL;
BEGIN
  r := 1.5; l := r;
  l := l * r
END mix_longreal.
