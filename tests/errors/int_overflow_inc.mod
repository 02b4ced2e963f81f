MODULE int_overflow_inc;
(* expect: runtime "overflow|underflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i: INTEGER;
BEGIN
  i := MAX(INTEGER) - 1;
  INC(i);
  WriteInt(i, 0); WriteLn;
  INC(i);
  WriteInt(i, 0); WriteLn
END int_overflow_inc.
