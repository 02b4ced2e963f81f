MODULE primes;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
VAR n, count: INTEGER; c: CARDINAL;
PROCEDURE Factor(x: CARDINAL);
  VAR d: CARDINAL; first: BOOLEAN;
BEGIN
  WriteCard(x, 0); WriteString(" =");
  d := 2; first := TRUE;
  WHILE x > 1 DO
    IF x MOD d = 0 THEN
      IF NOT first THEN WriteString(" *") END;
      WriteCard(d, 1 + ORD(first) * 0 + 1); first := FALSE; x := x DIV d
    ELSIF d * d > x THEN d := x
    ELSE INC(d)
    END
  END;
  WriteLn
END Factor;
PROCEDURE IsPrime(x: INTEGER): BOOLEAN;
  VAR d: INTEGER;
BEGIN
  IF x < 2 THEN RETURN FALSE ELSIF x < 4 THEN RETURN TRUE ELSIF NOT ODD(x) THEN RETURN FALSE END;
  d := 3;
  WHILE d * d <= x DO IF x MOD d = 0 THEN RETURN FALSE END; INC(d, 2) END;
  RETURN TRUE
END IsPrime;
BEGIN
  Factor(360); Factor(97); Factor(1001); Factor(65536); Factor(2147483647); Factor(600851475);
  count := 0;
  FOR n := 1 TO 10000 DO IF IsPrime(n) THEN INC(count) END END;
  WriteInt(count, 0); WriteLn;
  n := 1000; WHILE NOT IsPrime(n) DO INC(n) END; WriteInt(n, 0); WriteLn;
  count := 0; n := 3;
  WHILE n < 1000 DO IF IsPrime(n) AND IsPrime(n + 2) THEN INC(count) END; INC(n, 2) END;
  WriteString("twin pairs below 1000: "); WriteInt(count, 0); WriteLn;
  c := 4294967291; IF IsPrime(65521) THEN WriteCard(c MOD 65521, 0) END; WriteLn
END primes.
