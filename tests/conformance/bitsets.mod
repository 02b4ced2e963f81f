MODULE bitsets;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR s, t, u: BITSET; i: CARDINAL; n: INTEGER;
PROCEDURE Show(x: BITSET);
  VAR k: CARDINAL;
BEGIN
  WriteString("[");
  FOR k := 0 TO 31 DO IF k IN x THEN WriteInt(k, 3) END END;
  WriteString(" ]"); WriteLn
END Show;
BEGIN
  s := {0, 1, 4..7, 31};
  t := {1..5};
  Show(s); Show(t);
  Show(s + t); Show(s * t); Show(s - t); Show(s / t);
  u := {}; Show(u);
  FOR i := 0 TO 31 BY 3 DO INCL(u, i) END; Show(u);
  FOR i := 0 TO 31 BY 6 DO EXCL(u, i) END; Show(u);
  n := 0;
  FOR i := 0 TO 31 DO IF i IN u THEN INC(n) END END;
  WriteInt(n, 0); WriteLn;
  IF {1, 2} <= t THEN WriteString("sub ") END;
  IF t >= {5} THEN WriteString("super ") END;
  IF s # t THEN WriteString("differ ") END;
  IF s * t = {1, 4, 5} THEN WriteString("meet") END; WriteLn;
  IF NOT (9 IN s) THEN WriteString("9 not in s") END; WriteLn
END bitsets.
