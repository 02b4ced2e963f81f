MODULE cardinals;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
VAR a, b, c: CARDINAL; i: INTEGER;
BEGIN
  a := 3000000000; b := 1000000000;
  WriteCard(a + b, 0); WriteCard(a - b, 12); WriteCard(a DIV b, 3); WriteCard(a MOD 7, 3); WriteLn;
  c := 1; FOR i := 1 TO 31 DO c := c * 2 END; WriteCard(c, 0); WriteLn;
  c := c - 1 + c; WriteCard(c, 0); WriteLn;
  a := 17; b := 5; WriteCard(a DIV b, 0); WriteCard(a MOD b, 3); WriteLn;
  i := 10; a := 20; a := a + VAL(CARDINAL, i); WriteCard(a, 0); WriteLn;
  i := VAL(INTEGER, a) - 100; WriteInt(i, 0); WriteLn;
  a := 0; WHILE a < 5 DO INC(a) END; WriteCard(a, 0); WriteLn;
  a := 5; REPEAT DEC(a) UNTIL a = 0; WriteCard(a, 0); WriteLn;
  IF a < b THEN WriteString("a<b") END; WriteLn;
  a := 123456789; b := 0;
  WHILE a > 0 DO b := b * 10 + a MOD 10; a := a DIV 10 END; WriteCard(b, 0); WriteLn
END cardinals.
