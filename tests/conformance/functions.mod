MODULE functions;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
FROM RealInOut IMPORT WriteReal;
VAR i: INTEGER;
PROCEDURE Max3(a, b, c: INTEGER): INTEGER;
BEGIN
  IF (a >= b) AND (a >= c) THEN RETURN a ELSIF b >= c THEN RETURN b ELSE RETURN c END
END Max3;
PROCEDURE IsPrime(n: INTEGER): BOOLEAN;
  VAR d: INTEGER;
BEGIN
  IF n < 2 THEN RETURN FALSE END;
  d := 2;
  WHILE d * d <= n DO
    IF n MOD d = 0 THEN RETURN FALSE END;
    INC(d)
  END;
  RETURN TRUE
END IsPrime;
PROCEDURE Avg(a, b: REAL): REAL; BEGIN RETURN (a + b) / 2.0 END Avg;
PROCEDURE Digit(n: CARDINAL): CHAR; BEGIN RETURN CHR(ORD("0") + n MOD 10) END Digit;
PROCEDURE Fact(n: CARDINAL): CARDINAL;
  VAR r: CARDINAL;
BEGIN
  r := 1; WHILE n > 1 DO r := r * n; DEC(n) END; RETURN r
END Fact;
PROCEDURE Answer(): INTEGER; BEGIN RETURN 42 END Answer;
PROCEDURE FirstNeg(VAR a: ARRAY OF INTEGER): INTEGER;
  VAR k: INTEGER;
BEGIN
  FOR k := 0 TO HIGH(a) DO
    IF a[k] < 0 THEN RETURN k END
  END;
  RETURN -1
END FirstNeg;
VAR arr: ARRAY [0..5] OF INTEGER;
BEGIN
  WriteInt(Max3(1, 2, 3), 0); WriteInt(Max3(3, 2, 1), 2); WriteInt(Max3(2, 3, 1), 2); WriteLn;
  FOR i := 1 TO 30 DO IF IsPrime(i) THEN WriteInt(i, 3) END END; WriteLn;
  WriteReal(Avg(1.0, 4.0), 0); WriteLn;
  Write(Digit(1234)); Write(Digit(7)); WriteLn;
  WriteCard(Fact(12), 0); WriteLn;
  WriteInt(Answer() + Answer(), 0); WriteLn;
  FOR i := 0 TO 5 DO arr[i] := 5 - i * 2 END;
  WriteInt(FirstNeg(arr), 0); arr[3] := 1; arr[4] := 1; arr[5] := 1; WriteInt(FirstNeg(arr), 3); WriteLn;
  WriteInt(Max3(Max3(1, 9, 2), Answer() DIV 10, Max3(-1, -2, -3)), 0); WriteLn
END functions.
