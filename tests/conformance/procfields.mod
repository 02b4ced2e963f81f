MODULE procfields;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE
  Op = PROCEDURE (INTEGER, INTEGER): INTEGER;
  Named = RECORD sym: CHAR; apply: Op END;
  Handler = PROCEDURE (VAR INTEGER);
VAR table: ARRAY [1..4] OF Named; i, acc: INTEGER; h: Handler; chosen: Op;
PROCEDURE Plus(a, b: INTEGER): INTEGER; BEGIN RETURN a + b END Plus;
PROCEDURE Minus(a, b: INTEGER): INTEGER; BEGIN RETURN a - b END Minus;
PROCEDURE Times(a, b: INTEGER): INTEGER; BEGIN RETURN a * b END Times;
PROCEDURE Power(a, b: INTEGER): INTEGER;
  VAR r: INTEGER;
BEGIN
  r := 1; WHILE b > 0 DO r := r * a; DEC(b) END; RETURN r
END Power;
PROCEDURE Double(VAR x: INTEGER); BEGIN x := 2 * x END Double;
PROCEDURE Negate(VAR x: INTEGER); BEGIN x := -x END Negate;
PROCEDURE Pick(sym: CHAR; VAR op: Op): BOOLEAN;
  VAR k: INTEGER;
BEGIN
  FOR k := 1 TO 4 DO
    IF table[k].sym = sym THEN op := table[k].apply; RETURN TRUE END
  END;
  RETURN FALSE
END Pick;
PROCEDURE Eval(a: INTEGER; sym: CHAR; b: INTEGER): INTEGER;
  VAR op: Op;
BEGIN
  IF Pick(sym, op) THEN RETURN op(a, b) ELSE RETURN 0 END
END Eval;
BEGIN
  table[1].sym := "+"; table[1].apply := Plus;
  table[2].sym := "-"; table[2].apply := Minus;
  table[3].sym := "*"; table[3].apply := Times;
  table[4].sym := "^"; table[4].apply := Power;
  FOR i := 1 TO 4 DO WriteInt(table[i].apply(7, 3), 5) END; WriteLn;
  WriteInt(Eval(2, "^", 10), 0); WriteInt(Eval(9, "-", 12), 5); WriteInt(Eval(1, "?", 1), 3); WriteLn;
  acc := 3; h := Double; h(acc); h(acc); h := Negate; h(acc); WriteInt(acc, 0); WriteLn;
  IF Pick("*", chosen) THEN WriteInt(chosen(chosen(2, 3), 4), 0) END; WriteLn;
  table[1].apply := table[3].apply; WriteInt(table[1].apply(6, 7), 0); WriteLn
END procfields.
