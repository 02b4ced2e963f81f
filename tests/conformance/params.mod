MODULE params;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
TYPE Vec = ARRAY [1..4] OF INTEGER;
     Rec = RECORD n: INTEGER END;
VAR a, b: INTEGER; v: Vec; w: ARRAY [0..9] OF INTEGER; r: Rec; rs: ARRAY [5..7] OF Rec;
    s: ARRAY [0..19] OF CHAR; i: INTEGER;
PROCEDURE ByValue(x: INTEGER); BEGIN x := x * 100; WriteInt(x, 0); WriteLn END ByValue;
PROCEDURE ByRef(VAR x: INTEGER); BEGIN x := x * 100 END ByRef;
PROCEDURE Swap(VAR x, y: INTEGER); VAR t: INTEGER; BEGIN t := x; x := y; y := t END Swap;
PROCEDURE VecByValue(x: Vec); BEGIN x[1] := -1; WriteInt(x[1], 0); WriteLn END VecByValue;
PROCEDURE Sum(x: ARRAY OF INTEGER): INTEGER;
  VAR k, t: INTEGER;
BEGIN
  t := 0; FOR k := 0 TO HIGH(x) DO t := t + x[k] END; RETURN t
END Sum;
PROCEDURE Fill(VAR x: ARRAY OF INTEGER; start: INTEGER);
  VAR k: INTEGER;
BEGIN
  FOR k := 0 TO HIGH(x) DO x[k] := start + k END
END Fill;
PROCEDURE Len(str: ARRAY OF CHAR): INTEGER;
  VAR k: CARDINAL;
BEGIN
  k := 0;
  WHILE (k <= HIGH(str)) AND (str[k] # 0C) DO INC(k) END;
  RETURN VAL(INTEGER, k)
END Len;
PROCEDURE Spell(str: ARRAY OF CHAR);
  VAR k: INTEGER;
BEGIN
  FOR k := 0 TO Len(str) - 1 DO Write(str[k]); Write("-") END; WriteLn
END Spell;
PROCEDURE Bump(VAR x: ARRAY OF Rec);
  VAR k: INTEGER;
BEGIN
  FOR k := 0 TO HIGH(x) DO INC(x[k].n, k + 1) END
END Bump;
PROCEDURE Inner(VAR x: INTEGER); BEGIN ByRef(x); INC(x) END Inner;
PROCEDURE HighOf(x: ARRAY OF CHAR): INTEGER; BEGIN RETURN VAL(INTEGER, HIGH(x)) END HighOf;
BEGIN
  a := 3; ByValue(a); WriteInt(a, 0); WriteLn;
  ByRef(a); WriteInt(a, 0); WriteLn;
  b := 7; Swap(a, b); WriteInt(a, 0); WriteInt(b, 5); WriteLn;
  v[1] := 1; v[2] := 2; v[3] := 3; v[4] := 4;
  VecByValue(v); WriteInt(v[1], 0); WriteLn;
  WriteInt(Sum(v), 0); WriteLn;
  Fill(w, 10); WriteInt(Sum(w), 0); WriteInt(w[9], 4); WriteLn;
  Fill(v, -2); WriteInt(Sum(v), 0); WriteLn;
  s := "Modula"; WriteInt(Len(s), 0); WriteInt(Len("abc"), 3); WriteInt(Len(""), 3); WriteLn;
  Spell(s); Spell("xyz");
  WriteInt(HighOf(s), 0); WriteInt(HighOf("four"), 3); WriteInt(HighOf("x"), 3); WriteLn;
  r.n := 5; Inner(r.n); WriteInt(r.n, 0); WriteLn;
  FOR i := 5 TO 7 DO rs[i].n := i * 10 END;
  Bump(rs); FOR i := 5 TO 7 DO WriteInt(rs[i].n, 4) END; WriteLn;
  Swap(v[1], v[4]); WriteInt(v[1], 0); WriteInt(v[4], 3); WriteLn
END params.
