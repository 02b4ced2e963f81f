MODULE stdprocs;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
FROM RealInOut IMPORT WriteReal;
TYPE Color = (Red, Green, Blue);
     Small = [1..5];
VAR i, j: INTEGER; c: CARDINAL; ch: CHAR; r: REAL; col: Color; s: BITSET; b: BOOLEAN;
    arr: ARRAY [3..12] OF INTEGER;
PROCEDURE HighOf(a: ARRAY OF INTEGER): CARDINAL; BEGIN RETURN HIGH(a) END HighOf;
BEGIN
  WriteInt(ABS(-17), 0); WriteInt(ABS(17), 4); WriteInt(ABS(0), 4); WriteLn;
  r := ABS(-2.5); WriteReal(r, 10); WriteLn;
  Write(CAP("a")); Write(CAP("z")); Write(CAP("Q")); Write(CAP("5")); WriteLn;
  Write(CHR(72)); Write(CHR(105)); WriteLn;
  WriteInt(ORD("A"), 0); WriteInt(ORD(Blue), 3); WriteInt(ORD(TRUE), 3); WriteInt(ORD(FALSE), 3); WriteLn;
  i := 7; r := FLOAT(i) / 2.0; WriteReal(r, 10); WriteLn;
  c := 10; r := FLOAT(c); WriteReal(r, 10); WriteLn;
  WriteCard(HighOf(arr), 0); WriteLn;   (* HIGH of an open array: 9 for 10 elements *)
  WriteInt(MAX(Small), 0); WriteInt(MIN(Small), 3); WriteInt(ORD(MAX(Color)), 3); WriteLn;
  WriteCard(ORD(MAX(CHAR)), 0); WriteCard(ORD(MIN(CHAR)), 2); WriteLn;   (* 377C and 0C *)
  IF MAX(BOOLEAN) THEN WriteString("MAX(BOOLEAN)=TRUE") END; WriteLn;
  FOR i := -3 TO 3 DO b := ODD(i); IF b THEN Write("o") ELSE Write("e") END END; WriteLn;
  WriteInt(TRUNC(3.99), 0); WriteInt(TRUNC(0.5), 3); WriteCard(TRUNC(1.0E9), 12); WriteLn;
  col := VAL(Color, 1); WriteInt(ORD(col), 0);
  ch := VAL(CHAR, 66); Write(ch);
  i := VAL(INTEGER, 12); c := VAL(CARDINAL, 99); WriteInt(i, 3); WriteCard(c, 3); WriteLn;
  i := 10; INC(i); INC(i, 5); DEC(i); DEC(i, 3); WriteInt(i, 0); WriteLn;
  c := 1; INC(c, 100); DEC(c, 50); WriteCard(c, 0); WriteLn;
  ch := "a"; INC(ch, 2); Write(ch); DEC(ch); Write(ch); WriteLn;
  col := Red; INC(col); INC(col); WriteInt(ORD(col), 0); DEC(col, 2); WriteInt(ORD(col), 2); WriteLn;
  s := {}; INCL(s, 3); INCL(s, 5); EXCL(s, 3); INCL(s, 7);
  FOR c := 0 TO 8 DO IF c IN s THEN WriteCard(c, 2) END END; WriteLn;
  i := 4; INC(arr[i + 3], 0); arr[7] := 1; INC(arr[i + 3], 41); WriteInt(arr[7], 0); WriteLn;
  j := -5; WriteInt(ABS(j) * 2, 0); WriteInt(ABS(j - 10), 4); WriteLn
END stdprocs.
