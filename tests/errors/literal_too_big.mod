MODULE literal_too_big;
(* expect: compile "overflow|range|too large|big" *)
VAR i: INTEGER;
BEGIN
  i := 1;
  i := 99999999999
END literal_too_big.
