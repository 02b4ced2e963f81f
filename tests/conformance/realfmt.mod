MODULE realfmt;
FROM InOut IMPORT Write, WriteLn, WriteString;
FROM RealInOut IMPORT WriteReal;
VAR x: REAL; w: CARDINAL;
BEGIN
  x := 3.14159265;
  FOR w := 0 TO 12 BY 3 DO Write("["); WriteReal(x, w); Write("]") END; WriteLn;
  Write("["); WriteReal(-x, 12); Write("]"); Write("["); WriteReal(-x, 2); Write("]"); WriteLn;
  Write("["); WriteReal(0.0, 10); Write("]"); Write("["); WriteReal(1.0E6, 16); Write("]"); WriteLn;
  Write("["); WriteReal(0.0000005, 10); Write("]"); Write("["); WriteReal(0.0000015, 10); Write("]"); WriteLn;
  Write("["); WriteReal(2.0000005, 10); Write("]"); Write("["); WriteReal(99.9999994, 10); Write("]"); WriteLn;
  Write("["); WriteReal(-1.5E-3, 14); Write("]"); Write("["); WriteReal(123.456, 11); Write("]"); WriteLn;
  Write("["); WriteReal(1.0 / 7.0, 0); Write("]"); Write("["); WriteReal(1.0E15 + 0.5, 0); Write("]"); WriteLn
END realfmt.
