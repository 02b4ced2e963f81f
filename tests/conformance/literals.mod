MODULE literals;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
FROM RealInOut IMPORT WriteReal;
VAR i: INTEGER; c: CARDINAL; ch: CHAR; r: REAL;
BEGIN
  i := 17B; WriteInt(i, 0); WriteLn;            (* octal 15 *)
  i := 777B; WriteInt(i, 0); WriteLn;           (* 511 *)
  i := 0FFH; WriteInt(i, 0); WriteLn;           (* 255 *)
  i := 7FFFH; WriteInt(i, 0); WriteLn;          (* 32767 *)
  c := 0ABCDH; WriteCard(c, 0); WriteLn;
  c := 0FFFFFFFFH; WriteCard(c, 0); WriteLn;
  ch := 101C; Write(ch); WriteLn;               (* 'A' *)
  ch := 60C; Write(ch);                         (* '0' *)
  ch := 172C; Write(ch); WriteLn;               (* 'z' *)
  WriteInt(ORD(0C), 0); WriteInt(ORD(40C), 4); WriteLn;
  r := 1.5; WriteReal(r, 10); WriteLn;
  r := 1.5E2; WriteReal(r, 12); WriteLn;
  r := 2.5E-3; WriteReal(r, 12); WriteLn;
  r := 1.0E+3; WriteReal(r, 12); WriteLn;
  r := 12.0E0; WriteReal(r, 12); WriteLn;
  r := 6.02E23 / 1.0E20; WriteReal(r, 12); WriteLn;
  WriteString("double 'quoted'"); WriteLn;
  WriteString('single "quoted"'); WriteLn;
  WriteString(""); WriteString('x'); WriteLn;
  Write('q'); Write("Q"); WriteLn;
  i := 0; WriteInt(i, 0); WriteInt(00012, 4); WriteLn
END literals.
