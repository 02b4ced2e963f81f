MODULE const_subrange;
(* expect: compile "range" *)
VAR d: [0..9];
BEGIN
  d := 9;
  d := 10
END const_subrange.
