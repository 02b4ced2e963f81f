MODULE forbounds;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
VAR i, n, calls: INTEGER; c: CARDINAL;
PROCEDURE Limit(): INTEGER; BEGIN INC(calls); RETURN 4 END Limit;
BEGIN
  n := 5;
  FOR i := 1 TO n DO DEC(n); WriteInt(i, 2) END;   (* the limit is evaluated once *)
  WriteInt(n, 4); WriteLn;
  calls := 0;
  FOR i := 1 TO Limit() DO WriteInt(i, 2) END; WriteInt(calls, 4); WriteLn;
  FOR i := 1 TO 10 BY 4 DO WriteInt(i, 3) END; WriteLn;
  FOR i := 10 TO 1 BY -4 DO WriteInt(i, 3) END; WriteLn;
  FOR i := MAX(INTEGER) - 2 TO MAX(INTEGER) DO WriteInt(i, 11) END; WriteLn;
  FOR i := MIN(INTEGER) + 2 TO MIN(INTEGER) BY -1 DO WriteInt(i, 12) END; WriteLn;
  FOR c := MAX(CARDINAL) - 1 TO MAX(CARDINAL) DO WriteCard(c, 11) END; WriteLn;
  FOR c := 2 TO 0 BY -1 DO WriteCard(c, 2) END; WriteLn;
  FOR i := -3 TO 3 BY 3 DO WriteInt(i, 3) END; WriteLn;
  n := 0;
  FOR i := 1 TO 3 DO
    FOR c := 1 TO 3 DO INC(n, i * VAL(INTEGER, c)) END
  END;
  WriteInt(n, 0); WriteLn
END forbounds.
