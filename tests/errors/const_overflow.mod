MODULE const_overflow;
(* expect: compile "overflow|range" *)
FROM InOut IMPORT WriteInt, WriteLn;
CONST Big = MAX(INTEGER);
BEGIN
  WriteInt(Big, 0); WriteLn;
  WriteInt(Big + 1, 0); WriteLn
END const_overflow.
