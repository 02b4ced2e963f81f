MODULE openarrays;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
TYPE Row = ARRAY [1..4] OF INTEGER;
VAR m: ARRAY [1..3] OF Row; i, j: INTEGER; words: ARRAY [1..3] OF ARRAY [0..7] OF CHAR;
    x: INTEGER;
PROCEDURE Sum(v: ARRAY OF INTEGER): INTEGER;
  VAR k: CARDINAL; s: INTEGER;
BEGIN
  s := 0; FOR k := 0 TO HIGH(v) DO s := s + v[k] END; RETURN s
END Sum;
PROCEDURE Scale(VAR v: ARRAY OF INTEGER; f: INTEGER);
  VAR k: CARDINAL;
BEGIN
  FOR k := 0 TO HIGH(v) DO v[k] := v[k] * f END
END Scale;
PROCEDURE Swap(VAR a, b: INTEGER); VAR t: INTEGER; BEGIN t := a; a := b; b := t END Swap;
PROCEDURE AddTo(VAR acc: INTEGER; v: INTEGER); BEGIN acc := acc + v END AddTo;
PROCEDURE Twice(VAR a, b: INTEGER); BEGIN a := a + 1; b := b * 10 END Twice;
PROCEDURE Copy(src: ARRAY OF INTEGER; VAR dst: ARRAY OF INTEGER);
  VAR k: CARDINAL;
BEGIN
  FOR k := 0 TO HIGH(src) DO dst[k] := src[k] END
END Copy;
PROCEDURE ShiftLeft(VAR v: ARRAY OF INTEGER);   (* value copy needed: v is changed while read *)
  VAR k: CARDINAL; first: INTEGER;
BEGIN
  first := v[0];
  FOR k := 0 TO HIGH(v) - 1 DO v[k] := v[k + 1] END;
  v[HIGH(v)] := first
END ShiftLeft;
BEGIN
  FOR i := 1 TO 3 DO FOR j := 1 TO 4 DO m[i][j] := i * 10 + j END END;
  WriteInt(Sum(m[2]), 0); WriteLn;                 (* a row as an open array *)
  Scale(m[3], 2); WriteInt(m[3][1], 0); WriteInt(m[3][4], 4); WriteLn;
  Swap(m[1][1], m[1][4]); WriteInt(m[1][1], 0); WriteInt(m[1][4], 3); WriteLn;
  i := 2; Swap(m[1][i], m[1][i]); WriteInt(m[1][2], 0); WriteLn;   (* the same variable twice *)
  x := 5; AddTo(x, x); WriteInt(x, 0); WriteLn;
  x := 5; Twice(x, x); WriteInt(x, 0); WriteLn;    (* both VAR parameters alias x *)
  Copy(m[3], m[1]); WriteInt(Sum(m[1]), 0); WriteLn;
  ShiftLeft(m[2]); FOR j := 1 TO 4 DO WriteInt(m[2][j], 3) END; WriteLn;
  words[1] := "alpha"; words[2] := "beta"; words[3] := "gamma";
  FOR i := 1 TO 3 DO Write(words[i][0]) END; WriteLn
END openarrays.
