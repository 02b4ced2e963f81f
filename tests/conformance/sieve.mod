MODULE sieve;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
CONST N = 2000;
VAR prime: ARRAY [2..N] OF BOOLEAN; i, j, count, last: INTEGER;
BEGIN
  FOR i := 2 TO N DO prime[i] := TRUE END;
  i := 2;
  WHILE i * i <= N DO
    IF prime[i] THEN
      j := i * i;
      WHILE j <= N DO prime[j] := FALSE; j := j + i END
    END;
    INC(i)
  END;
  count := 0;
  FOR i := 2 TO N DO
    IF prime[i] THEN
      INC(count); last := i;
      IF count <= 25 THEN WriteInt(i, 4); IF count MOD 10 = 0 THEN WriteLn END END
    END
  END;
  WriteLn;
  WriteString("primes below "); WriteInt(N, 0); WriteString(": "); WriteInt(count, 0);
  WriteString(", largest "); WriteInt(last, 0); WriteLn
END sieve.
