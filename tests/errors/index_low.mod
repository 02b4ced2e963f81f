MODULE index_low;
(* expect: runtime "index|bounds" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR a: ARRAY [-3..3] OF INTEGER; i, sum: INTEGER;
BEGIN
  sum := 0;
  i := 3;
  WHILE i >= -3 DO a[i] := i; DEC(i) END;
  WriteString("ok so far"); WriteLn;
  i := 3;
  WHILE i > -10 DO sum := sum + a[i]; DEC(i) END;
  WriteInt(sum, 0); WriteLn
END index_low.
