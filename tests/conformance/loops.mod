MODULE loops;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
VAR i, j, n, sum: INTEGER; c: CHAR;
BEGIN
  i := 0; sum := 0;
  WHILE i < 10 DO INC(i); sum := sum + i END;
  WriteInt(sum, 0); WriteLn;
  i := 100; WHILE i < 10 DO WriteString("never") END;
  i := 0; REPEAT INC(i, 3) UNTIL i > 10; WriteInt(i, 0); WriteLn;
  i := 100; REPEAT WriteString("once") UNTIL TRUE; WriteLn;
  FOR i := 1 TO 5 DO WriteInt(i, 2) END; WriteLn;
  FOR i := 10 TO 1 BY -3 DO WriteInt(i, 3) END; WriteLn;
  FOR i := 0 TO 20 BY 7 DO WriteInt(i, 3) END; WriteLn;
  FOR i := 5 TO 1 DO WriteString("never") END;
  FOR i := 1 TO 1 DO WriteString("one") END; WriteLn;
  FOR i := -5 TO -15 BY -5 DO WriteInt(i, 4) END; WriteLn;
  FOR c := "a" TO "e" DO Write(c) END; WriteLn;
  c := "z"; FOR i := 1 TO 2 DO INC(c) END;  (* gm2 12 miscounts a CHAR FOR with constant bounds and BY -1 *)
  FOR c := c TO "v" BY -1 DO Write(c) END; WriteLn;
  n := 0;
  LOOP
    INC(n);
    IF n MOD 2 = 0 THEN WriteInt(n, 3) END;
    IF n >= 9 THEN EXIT END
  END;
  WriteLn;
  n := 0;
  FOR i := 1 TO 3 DO
    j := 0;
    LOOP
      INC(j); INC(n);
      IF j = i THEN EXIT END          (* EXIT leaves only the innermost LOOP *)
    END
  END;
  WriteInt(n, 0); WriteLn;
  sum := 0;
  FOR i := 1 TO 10 DO FOR j := i TO 10 DO sum := sum + j - i END END;
  WriteInt(sum, 0); WriteLn;
  i := 0;
  LOOP
    WHILE i < 100 DO
      INC(i);
      IF i MOD 17 = 0 THEN EXIT END  (* WHILE is not a LOOP: EXIT leaves the LOOP *)
    END;
    WriteString("not reached")
  END;
  WriteInt(i, 0); WriteLn;
  i := 0; j := 0;
  REPEAT
    REPEAT INC(j) UNTIL j MOD 4 = 0;
    INC(i)
  UNTIL i = 3;
  WriteInt(i, 0); WriteInt(j, 3); WriteLn;
  FOR i := 1 TO 3 DO n := i END; WriteInt(n, 0); WriteLn
END loops.
