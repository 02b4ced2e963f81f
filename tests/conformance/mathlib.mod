MODULE mathlib;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM RealInOut IMPORT WriteReal;
FROM MathLib0 IMPORT sqrt, exp, ln, sin, cos, arctan, entier;  (* gm2's MathLib0 has no real() *)
CONST Pi = 3.14159265358979;
VAR x: REAL; i: INTEGER;
BEGIN
  WriteReal(sqrt(2.0), 12); WriteReal(sqrt(144.0), 12); WriteReal(sqrt(0.0), 12); WriteLn;
  WriteReal(exp(1.0), 12); WriteReal(exp(0.0), 12); WriteReal(exp(-2.0), 12); WriteLn;
  WriteReal(ln(10.0), 12); WriteReal(ln(1.0), 12); WriteReal(ln(exp(3.5)), 12); WriteLn;
  FOR i := 0 TO 4 DO
    x := FLOAT(i) * Pi / 4.0;
    WriteReal(sin(x), 11); WriteReal(cos(x), 11); WriteLn
  END;
  WriteReal(arctan(1.0) * 4.0, 12); WriteReal(arctan(0.0), 12); WriteReal(arctan(-1.0E6), 12); WriteLn;
  WriteInt(entier(3.7), 0); WriteInt(entier(-3.7), 4); WriteInt(entier(5.0), 4); WriteInt(entier(-0.5), 4); WriteLn;
  x := sqrt(3.0) * sqrt(3.0); WriteReal(x, 12); WriteLn;
  x := sin(0.3) * sin(0.3) + cos(0.3) * cos(0.3); WriteReal(x, 12); WriteLn
END mathlib.
