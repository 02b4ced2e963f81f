MODULE subrange_assign;
(* expect: runtime "range|bounds" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE Digit = [0..9];
VAR d: Digit; k: INTEGER;
BEGIN
  FOR k := 7 TO 12 DO
    d := k;
    WriteInt(d, 2)
  END;
  WriteLn
END subrange_assign.
