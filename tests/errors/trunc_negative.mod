MODULE trunc_negative;
(* expect: runtime "range|overflow|negative" *)
FROM InOut IMPORT WriteCard, WriteLn;
VAR x: REAL;
BEGIN
  x := 3.7; WriteCard(TRUNC(x), 0); WriteLn;
  x := -3.7;
  WriteCard(TRUNC(x), 0); WriteLn
END trunc_negative.
