MODULE const_cardinal_negative;
(* expect: compile "range|CARDINAL|negative" *)
VAR c: CARDINAL;
BEGIN
  c := 0;
  c := -1
END const_cardinal_negative.
