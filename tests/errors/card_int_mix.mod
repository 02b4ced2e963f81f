MODULE card_int_mix;
(* expect: compile "type|incompatible" *)
FROM InOut IMPORT WriteInt, WriteLn;
VAR i: INTEGER; c: CHAR;
BEGIN
  i := 3; c := "A";
  WriteInt(ORD(c) + i, 0); WriteLn
END card_int_mix.
