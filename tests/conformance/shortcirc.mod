MODULE shortcirc;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
VAR calls, i: INTEGER; b: BOOLEAN; arr: ARRAY [0..4] OF INTEGER;
PROCEDURE T(tag: CHAR): BOOLEAN; BEGIN Write(tag); INC(calls); RETURN TRUE END T;
PROCEDURE F(tag: CHAR): BOOLEAN; BEGIN Write(tag); INC(calls); RETURN FALSE END F;
BEGIN
  calls := 0;
  b := F("a") AND T("b"); WriteLn;            (* b not evaluated *)
  b := T("c") AND T("d"); WriteLn;
  b := T("e") OR F("f"); WriteLn;             (* f not evaluated *)
  b := F("g") OR T("h"); WriteLn;
  b := F("i") & T("j"); WriteLn;              (* & is AND *)
  b := ~T("k") OR T("l"); WriteLn;             (* ~ is NOT *)
  b := (F("m") AND T("n")) OR (T("o") AND F("p")) OR T("q"); WriteLn;
  IF T("r") OR F("s") THEN WriteString(" taken") END; WriteLn;
  WHILE F("t") AND T("u") DO END; WriteLn;
  WriteInt(calls, 0); WriteLn;
  FOR i := 0 TO 4 DO arr[i] := i * 10 END;
  i := 5;
  IF (i <= 4) AND (arr[i] = 0) THEN WriteString("bad") ELSE WriteString("guarded index") END; WriteLn;
  i := 0;
  WHILE (i <= 4) AND (arr[i] < 30) DO INC(i) END; WriteInt(i, 0); WriteLn;
  b := NOT F("v") AND NOT T("w"); IF NOT b THEN WriteString(" false") END; WriteLn
END shortcirc.
