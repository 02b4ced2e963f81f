MODULE ifstmt;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i: INTEGER;
PROCEDURE Classify(n: INTEGER);
BEGIN
  IF n < 0 THEN WriteString("negative")
  ELSIF n = 0 THEN WriteString("zero")
  ELSIF n < 10 THEN WriteString("small")
  ELSIF n < 100 THEN WriteString("medium")
  ELSE WriteString("large")
  END;
  WriteLn
END Classify;
BEGIN
  Classify(-5); Classify(0); Classify(7); Classify(42); Classify(1000);
  FOR i := 1 TO 15 DO
    IF i MOD 15 = 0 THEN WriteString("FizzBuzz")
    ELSIF i MOD 3 = 0 THEN WriteString("Fizz")
    ELSIF i MOD 5 = 0 THEN WriteString("Buzz")
    ELSE WriteInt(i, 0)
    END;
    WriteString(" ")
  END;
  WriteLn;
  IF TRUE THEN IF FALSE THEN WriteString("no") ELSE WriteString("nested else") END END; WriteLn;
  IF 1 > 2 THEN WriteString("wrong") END;
  IF NOT (1 > 2) THEN WriteString("right") END; WriteLn
END ifstmt.
