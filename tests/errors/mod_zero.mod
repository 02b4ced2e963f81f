MODULE mod_zero;
(* expect: runtime "zero" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR a, b: INTEGER;
BEGIN
  a := 10; b := 3;
  WriteInt(a MOD b, 0); WriteLn;
  b := 0;
  WriteInt(a MOD b, 0); WriteLn
END mod_zero.
