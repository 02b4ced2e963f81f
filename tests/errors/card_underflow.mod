MODULE card_underflow;
(* expect: runtime "overflow|underflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteCard;
VAR c, d: CARDINAL;
BEGIN
  c := 3; d := 5;
  WriteCard(d - c, 0); WriteLn;
  WriteCard(c - d, 0); WriteLn
END card_underflow.
