MODULE reals;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
FROM RealInOut IMPORT WriteReal;
VAR x, y, z: REAL; i: INTEGER; lr: LONGREAL;
BEGIN
  x := 1.5; y := 0.25;
  WriteReal(x + y, 12); WriteReal(x - y, 12); WriteReal(x * y, 12); WriteReal(x / y, 12); WriteLn;
  WriteReal(-x, 12); WriteReal(-x * (-y), 12); WriteLn;
  z := 1.0 / 3.0; WriteReal(z, 12); WriteReal(z * 3.0, 12); WriteLn;
  x := 0.0; FOR i := 1 TO 10 DO x := x + 0.1 END; WriteReal(x, 12); WriteLn;
  IF x # 1.0 THEN WriteString("0.1*10 # 1.0 in binary") END; WriteLn;
  x := 1.0; y := 2.5;
  IF (x < 2.0) AND (y >= 2.5) AND (3.0 > -x) AND (x <= 1.0) AND NOT (y < x) THEN WriteString("compare ok") END; WriteLn;
  x := 1.0E10; WriteReal(x, 0); WriteLn;
  x := 123456.789; WriteReal(x, 0); WriteReal(x, 20); WriteLn;
  x := 0.000001; WriteReal(x, 12); x := 0.0000004; WriteReal(x, 12); x := 0.0000006; WriteReal(x, 12); WriteLn;
  x := 2.5; WriteReal(x, 3); WriteReal(-0.0000001, 12); WriteLn;
  x := 7.9; WriteInt(TRUNC(x), 0); WriteInt(TRUNC(FLOAT(12) / 5.0), 3); WriteLn;
  x := 2.0; y := 1.0; FOR i := 1 TO 20 DO y := y * x END; WriteReal(y, 0); WriteLn;
  x := 1.0; FOR i := 1 TO 10 DO x := x / 10.0 END; WriteReal(x * 1.0E10, 12); WriteLn;
  lr := 2.0; lr := lr * lr; x := 0.5; WriteReal(x * 4.0, 8); WriteLn;
  WriteReal(1.25E2 + 2.5E-1, 12); WriteLn;
  x := 9.87654321; y := x * 1000.0; WriteCard(TRUNC(y), 0); WriteLn
END reals.
