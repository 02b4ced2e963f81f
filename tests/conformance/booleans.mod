MODULE booleans;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR a, b: BOOLEAN; i: INTEGER; t: ARRAY [0..3] OF BOOLEAN;
PROCEDURE WB(x: BOOLEAN); BEGIN IF x THEN WriteString("T ") ELSE WriteString("F ") END END WB;
BEGIN
  FOR i := 0 TO 3 DO
    a := ODD(i DIV 2); b := ODD(i);
    WB(a); WB(b); WriteString("| ");
    WB(a AND b); WB(a OR b); WB(NOT a); WB(a = b); WB(a # b); WB(a <> b); WB(~b); WB(a & b);
    WB(a < b); WB(a <= b); WB(a > b); WB(a >= b);
    WriteLn
  END;
  a := TRUE; b := NOT a OR a AND FALSE;     (* NOT binds tighter than AND, AND tighter than OR *)
  WB(b); WriteLn;
  b := (3 < 4) = (5 < 6); WB(b); WriteLn;
  t[0] := TRUE; t[1] := FALSE; t[2] := t[0] AND NOT t[1]; t[3] := t[2] = t[1];
  FOR i := 0 TO 3 DO WB(t[i]) END; WriteLn;
  WriteInt(ORD(TRUE) + ORD(FALSE), 0); WriteInt(ORD(MIN(BOOLEAN)), 2); WriteLn;
  IF VAL(BOOLEAN, 1) THEN WriteString("VAL(BOOLEAN,1)=TRUE") END; WriteLn
END booleans.
