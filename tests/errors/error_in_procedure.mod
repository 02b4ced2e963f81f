MODULE error_in_procedure;
(* expect: runtime "index|bounds" chain=Get,SumTo *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR table: ARRAY [1..10] OF INTEGER; i: INTEGER;
PROCEDURE Get(k: INTEGER): INTEGER;
BEGIN
  RETURN table[k]
END Get;
PROCEDURE SumTo(n: INTEGER): INTEGER;
  VAR s, k: INTEGER;
BEGIN
  s := 0;
  FOR k := 1 TO n DO s := s + Get(k) END;
  RETURN s
END SumTo;
BEGIN
  FOR i := 1 TO 10 DO table[i] := i END;
  WriteInt(SumTo(10), 0); WriteLn;
  WriteInt(SumTo(11), 0); WriteLn
END error_in_procedure.
