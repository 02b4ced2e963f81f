MODULE int_overflow_mul;
(* expect: runtime "overflow|underflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i, f: INTEGER;
BEGIN
  f := 1;
  FOR i := 1 TO 20 DO
    f := f * i;
    WriteInt(f, 0); WriteLn
  END
END int_overflow_mul.
