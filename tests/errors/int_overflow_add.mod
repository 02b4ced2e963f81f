MODULE int_overflow_add;
(* expect: runtime "overflow|underflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i: INTEGER;
BEGIN
  i := MAX(INTEGER) - 2;
  WriteInt(i, 0); WriteLn;
  i := i + 5;
  WriteInt(i, 0); WriteLn
END int_overflow_add.
