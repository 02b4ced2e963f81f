MODULE literal_too_big;
(* expect: compile "overflow|range|too large|big" xfail="APRIL bug: an integer literal beyond MAX(INTEGER) is assigned to an INTEGER without error" *)
VAR i: INTEGER;
BEGIN
  i := 1;
  i := 99999999999
END literal_too_big.
