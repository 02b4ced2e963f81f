MODULE matrix;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM RealInOut IMPORT WriteReal;
CONST N = 3;
TYPE IMat = ARRAY [1..N], [1..N] OF INTEGER;
     RMat = ARRAY [1..N], [1..N] OF REAL;
VAR a, b, c, id: IMat; r, s: RMat; i, j, k: INTEGER;
PROCEDURE Mul(VAR x, y, z: IMat);
  VAR p, q, t: INTEGER; sum: INTEGER;
BEGIN
  FOR p := 1 TO N DO FOR q := 1 TO N DO
    sum := 0;
    FOR t := 1 TO N DO sum := sum + x[p, t] * y[t, q] END;
    z[p, q] := sum
  END END
END Mul;
PROCEDURE Print(VAR x: IMat);
  VAR p, q: INTEGER;
BEGIN
  FOR p := 1 TO N DO FOR q := 1 TO N DO WriteInt(x[p, q], 6) END; WriteLn END
END Print;
PROCEDURE Det(VAR x: IMat): INTEGER;
BEGIN
  RETURN x[1,1] * (x[2,2] * x[3,3] - x[2,3] * x[3,2])
       - x[1,2] * (x[2,1] * x[3,3] - x[2,3] * x[3,1])
       + x[1,3] * (x[2,1] * x[3,2] - x[2,2] * x[3,1])
END Det;
BEGIN
  FOR i := 1 TO N DO FOR j := 1 TO N DO
    a[i, j] := i + 2 * j; b[i, j] := i * j - 3;
    IF i = j THEN id[i, j] := 1 ELSE id[i, j] := 0 END
  END END;
  Mul(a, b, c); Print(c); WriteLn;
  Mul(a, id, c); Print(c); WriteLn;
  Mul(c, c, b); Print(b);
  a[1,1] := 2; a[1,2] := -3; a[1,3] := 1; a[2,1] := 2; a[2,2] := 0; a[2,3] := -1;
  a[3,1] := 1; a[3,2] := 4; a[3,3] := 5;
  WriteInt(Det(a), 0); WriteInt(Det(id), 3); WriteLn;
  FOR i := 1 TO N DO FOR j := 1 TO N DO r[i, j] := FLOAT(i) / FLOAT(j) END END;
  FOR i := 1 TO N DO FOR j := 1 TO N DO
    s[i, j] := 0.0;
    FOR k := 1 TO N DO s[i, j] := s[i, j] + r[i, k] * r[k, j] END
  END END;
  FOR i := 1 TO N DO FOR j := 1 TO N DO WriteReal(s[i, j], 11) END; WriteLn END
END matrix.
