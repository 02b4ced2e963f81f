MODULE enum_inc_range;
(* expect: runtime "range|bounds|overflow" *)
FROM InOut IMPORT WriteInt, WriteLn;
TYPE Color = (Red, Green, Blue);
VAR c: Color;
BEGIN
  c := Green; INC(c); WriteInt(ORD(c), 0); WriteLn;
  INC(c);
  WriteInt(ORD(c), 0); WriteLn
END enum_inc_range.
