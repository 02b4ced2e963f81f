IMPLEMENTATION MODULE Counter;

  MODULE Inner;
    EXPORT Next;
    VAR n: INTEGER;
    PROCEDURE Next(): INTEGER;
    BEGIN
      INC(n); RETURN n
    END Next;
  BEGIN
    n := 10
  END Inner;

PROCEDURE Reset;
BEGIN
  WHILE Next() < 20 DO END
END Reset;

END Counter.
