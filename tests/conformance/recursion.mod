MODULE recursion;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
VAR moves, i: INTEGER;
PROCEDURE Ack(m, n: INTEGER): INTEGER;
BEGIN
  IF m = 0 THEN RETURN n + 1
  ELSIF n = 0 THEN RETURN Ack(m - 1, 1)
  ELSE RETURN Ack(m - 1, Ack(m, n - 1))
  END
END Ack;
PROCEDURE Hanoi(n: INTEGER; from, to, via: CHAR);
BEGIN
  IF n > 0 THEN
    Hanoi(n - 1, from, via, to);
    INC(moves);
    IF n >= 3 THEN
      WriteString("disk "); WriteInt(n, 0); WriteString(" "); Write(from);
      WriteString("->"); Write(to); WriteLn
    END;
    Hanoi(n - 1, via, to, from)
  END
END Hanoi;
PROCEDURE IsOdd(n: CARDINAL): BOOLEAN;
BEGIN
  IF n = 0 THEN RETURN FALSE ELSE RETURN IsEven(n - 1) END
END IsOdd;
PROCEDURE IsEven(n: CARDINAL): BOOLEAN;
BEGIN
  IF n = 0 THEN RETURN TRUE ELSE RETURN IsOdd(n - 1) END
END IsEven;
PROCEDURE Fact(n: CARDINAL): CARDINAL;
BEGIN
  IF n <= 1 THEN RETURN 1 ELSE RETURN n * Fact(n - 1) END
END Fact;
PROCEDURE Fib(n: INTEGER): INTEGER;
BEGIN
  IF n < 2 THEN RETURN n ELSE RETURN Fib(n - 1) + Fib(n - 2) END
END Fib;
PROCEDURE Binomial(n, k: INTEGER): INTEGER;
BEGIN
  IF (k = 0) OR (k = n) THEN RETURN 1 ELSE RETURN Binomial(n - 1, k - 1) + Binomial(n - 1, k) END
END Binomial;
BEGIN
  FOR i := 0 TO 3 DO WriteInt(Ack(2, i), 4); WriteInt(Ack(3, i), 5) END; WriteLn;
  moves := 0; Hanoi(5, "A", "C", "B");
  WriteString("moves: "); WriteInt(moves, 0); WriteLn;
  FOR i := 0 TO 7 DO
    IF IsEven(i) THEN WriteString("e") ELSE WriteString("o") END;
    IF IsOdd(i) THEN WriteString("O ") ELSE WriteString("E ") END
  END; WriteLn;
  WriteCard(Fact(10), 0); WriteLn;
  FOR i := 0 TO 15 DO WriteInt(Fib(i), 0); WriteString(" ") END; WriteLn;
  FOR i := 0 TO 6 DO WriteInt(Binomial(6, i), 3) END; WriteLn
END recursion.
