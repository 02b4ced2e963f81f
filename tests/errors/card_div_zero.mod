MODULE card_div_zero;
(* expect: runtime "zero" *)
FROM InOut IMPORT WriteString, WriteLn, WriteCard;
VAR a, b: CARDINAL;
BEGIN
  a := 10; b := 0;
  WriteString("dividing"); WriteLn;
  WriteCard(a DIV b, 0); WriteLn
END card_div_zero.
