MODULE scope;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
CONST x = 1;
VAR y, z: INTEGER;
PROCEDURE A(): INTEGER;
  CONST x = 10;                (* shadows the global constant *)
  VAR y: INTEGER;              (* shadows the global variable *)
BEGIN
  y := x + 5; z := z + 1; RETURN y
END A;
PROCEDURE B(y: INTEGER): INTEGER;   (* a parameter shadows the global *)
  TYPE T = ARRAY [1..x+1] OF INTEGER;
  VAR t: T;
BEGIN
  t[1] := y; t[2] := x; RETURN t[1] * 100 + t[2]
END B;
PROCEDURE C;
  VAR z: INTEGER;
  PROCEDURE D; BEGIN z := 99 END D;   (* sets C's z, not the global *)
BEGIN
  z := 0; D; WriteInt(z, 0); WriteLn
END C;
BEGIN
  y := 7; z := 0;
  WriteInt(A(), 0); WriteInt(y, 4); WriteInt(z, 4); WriteLn;
  WriteInt(B(3), 0); WriteInt(y, 4); WriteLn;
  C; WriteInt(z, 0); WriteLn;
  WriteInt(x, 0); WriteLn
END scope.
