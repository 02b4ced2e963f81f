MODULE card_dec_underflow;
(* expect: runtime "overflow|underflow|range" *)
FROM InOut IMPORT WriteString, WriteLn, WriteCard;
VAR c: CARDINAL;
BEGIN
  c := 2;
  WHILE TRUE DO
    DEC(c);
    WriteCard(c, 0); WriteLn
  END
END card_dec_underflow.
