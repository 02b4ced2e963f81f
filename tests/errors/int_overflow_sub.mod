MODULE int_overflow_sub;
(* expect: runtime "overflow|underflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i: INTEGER;
BEGIN
  i := MIN(INTEGER) + 1;
  WriteInt(i, 0); WriteLn;
  i := i - 2;
  WriteInt(i, 0); WriteLn
END int_overflow_sub.
