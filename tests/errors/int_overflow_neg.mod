MODULE int_overflow_neg;
(* expect: runtime "overflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i: INTEGER;
BEGIN
  i := MIN(INTEGER);
  WriteInt(i, 0); WriteLn;
  i := -i;
  WriteInt(i, 0); WriteLn
END int_overflow_neg.
