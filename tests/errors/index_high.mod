MODULE index_high;
(* expect: runtime "index|bounds" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR a: ARRAY [1..5] OF INTEGER; i: INTEGER;
BEGIN
  FOR i := 1 TO 5 DO a[i] := i * i END;
  WriteString("filled"); WriteLn;
  i := 6;
  WriteInt(a[i], 0); WriteLn;
  WriteString("not reached"); WriteLn
END index_high.
