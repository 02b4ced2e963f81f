MODULE index_2d;
(* expect: runtime "index|bounds" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR m: ARRAY [1..3], [1..3] OF INTEGER; i, j: INTEGER;
BEGIN
  FOR i := 1 TO 3 DO FOR j := 1 TO 3 DO m[i, j] := i * j END END;
  WriteInt(m[3, 3], 0); WriteLn;
  j := 4;
  m[2, j] := 0
END index_2d.
