MODULE aliases;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
TYPE
  Count = INTEGER;
  Number = Count;          (* alias of an alias *)
  Natural = CARDINAL;
  Letter = CHAR;
  Row = ARRAY [1..3] OF Number;
  Table = ARRAY [1..2] OF Row;
VAR
  a: Count; b: Number; n: Natural; f: BOOLEAN; l: Letter; t: Table; r: Row; i, j: INTEGER;
PROCEDURE Sum(x: Row): Count;
  VAR s: Count; k: INTEGER;
BEGIN
  s := 0;
  FOR k := 1 TO 3 DO s := s + x[k] END;
  RETURN s
END Sum;
BEGIN
  a := 5; b := a * 2; a := b + a;       (* INTEGER aliases are the same type *)
  WriteInt(a, 0); WriteInt(b, 4); WriteLn;
  n := 7; n := n * 6; WriteCard(n, 0); WriteLn;
  f := a > b; IF f THEN WriteString("a>b") END; WriteLn;
  l := "x"; IF l = 'x' THEN WriteString("letter x") END; WriteLn;
  FOR i := 1 TO 2 DO FOR j := 1 TO 3 DO t[i][j] := i * 10 + j END END;
  r := t[2];                             (* whole-array assignment copies *)
  r[1] := 0;
  WriteInt(Sum(t[1]), 0); WriteInt(Sum(t[2]), 4); WriteInt(Sum(r), 4); WriteLn
END aliases.
