MODULE card_overflow;
(* expect: runtime "overflow|underflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteCard;
VAR c: CARDINAL;
BEGIN
  c := 4000000000;
  WriteCard(c, 0); WriteLn;
  c := c + 300000000;
  WriteCard(c, 0); WriteLn
END card_overflow.
