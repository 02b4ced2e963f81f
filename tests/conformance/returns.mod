MODULE returns;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i, calls: INTEGER;
PROCEDURE Early(n: INTEGER);
BEGIN
  INC(calls);
  IF n < 0 THEN WriteString("neg"); WriteLn; RETURN END;
  WHILE n > 0 DO
    IF n = 5 THEN WriteString("five"); WriteLn; RETURN END;
    DEC(n)
  END;
  WriteString("done"); WriteLn
END Early;
PROCEDURE Find(x: INTEGER): INTEGER;
  VAR k: INTEGER;
BEGIN
  k := 0;
  LOOP
    IF k * k >= x THEN RETURN k END;   (* RETURN from inside a LOOP *)
    INC(k)
  END
END Find;
PROCEDURE Sign(x: INTEGER): INTEGER;
BEGIN
  CASE x OF
    MIN(INTEGER)..-1: RETURN -1
  | 0: RETURN 0
  ELSE RETURN 1
  END
END Sign;
BEGIN
  calls := 0;
  Early(-1); Early(3); Early(9);
  WriteInt(calls, 0); WriteLn;
  FOR i := 0 TO 30 BY 6 DO WriteInt(Find(i), 3) END; WriteLn;
  WriteInt(Sign(-9), 3); WriteInt(Sign(0), 3); WriteInt(Sign(MAX(INTEGER)), 3); WriteLn;
  IF calls = 3 THEN RETURN END;              (* RETURN in the module body ends the program *)
  WriteString("not printed"); WriteLn
END returns.
