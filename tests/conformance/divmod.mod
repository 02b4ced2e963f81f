MODULE divmod;
(* DIV and MOD as gm2 computes them. Mixed-sign DIV of variables is in divmod_mixed.mod:
   gm2 12's soft checks abort on it. *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
VAR a, b: INTEGER; c, d: CARDINAL;
PROCEDURE Show(x, y: INTEGER);
BEGIN
  WriteInt(x, 4); WriteInt(y, 4); WriteString(" MOD"); WriteInt(x MOD y, 4); WriteLn
END Show;
BEGIN
  WriteInt(17 DIV 5, 0); WriteInt(17 MOD 5, 3); WriteLn;
  WriteInt(-17 DIV 5, 0); WriteInt(-17 MOD 5, 3); WriteLn;       (* unary minus binds looser: -(17 DIV 5) *)
  WriteInt((-17) DIV 5, 0); WriteInt((-17) MOD 5, 3); WriteLn;
  WriteInt((-17) DIV (-5), 0); WriteInt((-17) MOD (-5), 3); WriteLn;
  WriteInt(17 DIV (-5), 0); WriteInt(17 MOD (-5), 3); WriteLn;
  a := 17; b := 5; WriteInt(a DIV b, 0); WriteInt(a MOD b, 3); WriteLn;
  a := -17; b := -5; WriteInt(a DIV b, 0); WriteInt(a MOD b, 3); WriteLn;
  a := 0; b := -5; WriteInt(a DIV b, 0); WriteInt(a MOD b, 3); WriteLn;
  Show(-17, 5); Show(17, -5); Show(-17, -5); Show(-1, 3); Show(-3, 3); Show(-4, 3); Show(4, -3);
  a := -20; b := 4; WriteInt(a MOD b, 0); WriteLn;
  a := 7; b := 7; WriteInt(a DIV b, 0); WriteInt(a MOD b, 3); WriteLn;
  c := 4000000000; d := 7; WriteCard(c DIV d, 0); WriteCard(c MOD d, 3); WriteLn;
  WriteInt(-7 DIV 2 * 2, 0); WriteInt(- 7 MOD 3, 3); WriteLn
END divmod.
