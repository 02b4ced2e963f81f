MODULE index_open_array;
(* expect: runtime "index|bounds" chain=Sum *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR data: ARRAY [0..3] OF INTEGER;
PROCEDURE Sum(v: ARRAY OF INTEGER; n: CARDINAL): INTEGER;
  VAR k: CARDINAL; s: INTEGER;
BEGIN
  s := 0;
  FOR k := 0 TO n DO s := s + v[k] END;
  RETURN s
END Sum;
BEGIN
  data[0] := 1; data[1] := 2; data[2] := 3; data[3] := 4;
  WriteInt(Sum(data, 3), 0); WriteLn;
  WriteInt(Sum(data, 4), 0); WriteLn
END index_open_array.
