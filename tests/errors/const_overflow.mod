MODULE const_overflow;
(* expect: compile "overflow|range" xfail="APRIL bug: constant folding does not check the INTEGER range (Big + 1 prints 2147483648)" *)
FROM InOut IMPORT WriteInt, WriteLn;
CONST Big = MAX(INTEGER);
BEGIN
  WriteInt(Big, 0); WriteLn;
  WriteInt(Big + 1, 0); WriteLn
END const_overflow.
