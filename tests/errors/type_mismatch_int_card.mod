MODULE type_mismatch_int_card;
(* expect: compile "type|incompatible" *)
VAR i: INTEGER; c: CARDINAL;
BEGIN
  i := 2; c := 3;
  i := i + c
END type_mismatch_int_card.
