MODULE type_mismatch_assign;
(* expect: compile "type|incompatible" *)
VAR i: INTEGER; b: BOOLEAN;
BEGIN
  b := TRUE;
  i := b
END type_mismatch_assign.
