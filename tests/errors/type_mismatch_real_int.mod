MODULE type_mismatch_real_int;
(* expect: compile "type|incompatible" *)
VAR i: INTEGER; r: REAL;
BEGIN
  i := 2; r := 1.5;
  r := r + i
END type_mismatch_real_int.
