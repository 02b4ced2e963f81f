MODULE consts;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
FROM RealInOut IMPORT WriteReal;
CONST
  N = 10;
  M = N * 2 + 3;
  K = (M - N) DIV 4;
  R = M MOD 7;
  Neg = -N;
  Big = 1000 * 1000;
  Pi = 3.14159265;
  TwoPi = 2.0 * Pi;
  Flag = TRUE;   (* gm2 12 crashes on relational constant expressions *)
  Other = FALSE;
  Letter = "A";
  Greeting = "Hello, constants";
  Last = CHR(ORD(Letter) + 25);
  Size = MAX(INTEGER) DIV 1000000;
  Hex = 10H + 10B;
TYPE Vec = ARRAY [0..N-1] OF INTEGER;
VAR v: Vec; i: INTEGER;
BEGIN
  WriteInt(N, 4); WriteInt(M, 4); WriteInt(K, 4); WriteInt(R, 4); WriteInt(Neg, 4); WriteLn;
  WriteInt(Big, 0); WriteLn;
  WriteReal(TwoPi, 12); WriteLn;
  IF Flag THEN WriteString("Flag") END;
  IF NOT Other THEN WriteString(" NotOther") END; WriteLn;
  Write(Letter); Write(Last); WriteLn;
  WriteString(Greeting); WriteLn;
  WriteInt(Size, 0); WriteLn;
  WriteInt(Hex, 0); WriteLn;
  FOR i := 0 TO N - 1 DO v[i] := i * K END;
  WriteInt(v[N-1], 0); WriteLn
END consts.
