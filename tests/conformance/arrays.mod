MODULE arrays;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
CONST N = 4;
TYPE
  Matrix = ARRAY [1..N], [1..N] OF INTEGER;
  Cube = ARRAY [0..2] OF ARRAY [0..2] OF ARRAY [0..2] OF INTEGER;
  Shade = (Light, Dark);
VAR m, t: Matrix; c: Cube; i, j, k, s: INTEGER;
    board: ARRAY [-2..2], ["a".."c"] OF CHAR; ch: CHAR;
    byShade: ARRAY Shade OF INTEGER;
    flags: ARRAY BOOLEAN OF INTEGER;
BEGIN
  FOR i := 1 TO N DO FOR j := 1 TO N DO m[i, j] := i * N + j END END;
  FOR i := 1 TO N DO FOR j := 1 TO N DO t[j][i] := m[i][j] END END;
  FOR i := 1 TO N DO
    FOR j := 1 TO N DO WriteInt(t[i, j], 4) END; WriteLn
  END;
  s := 0;
  FOR i := 0 TO 2 DO FOR j := 0 TO 2 DO FOR k := 0 TO 2 DO
    c[i][j][k] := i * 9 + j * 3 + k; s := s + c[i, j, k]
  END END END;
  WriteInt(s, 0); WriteInt(c[2, 1, 0], 4); WriteLn;
  FOR i := -2 TO 2 DO FOR ch := "a" TO "c" DO board[i, ch] := "." END END;
  board[0, "b"] := "X"; board[-2, "a"] := "O"; board[2, "c"] := "O";
  FOR i := -2 TO 2 DO
    FOR ch := "a" TO "c" DO Write(board[i, ch]) END; WriteLn
  END;
  byShade[Light] := 3; byShade[Dark] := 4;
  flags[FALSE] := 10; flags[TRUE] := 20;
  WriteInt(byShade[Dark] * byShade[Light], 0); WriteInt(flags[3 > 2], 4); WriteLn;
  t := m; t[1, 1] := 99; WriteInt(m[1, 1], 0); WriteInt(t[1, 1], 4); WriteLn
END arrays.
