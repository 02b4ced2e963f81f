MODULE real_div_zero;
(* expect: runtime "zero" *)
FROM InOut IMPORT WriteString, WriteLn;
FROM RealInOut IMPORT WriteReal;
VAR x, y: REAL;
BEGIN
  x := 1.0; y := 4.0;
  WriteReal(x / y, 10); WriteLn;
  y := 0.0;
  WriteReal(x / y, 10); WriteLn
END real_div_zero.
