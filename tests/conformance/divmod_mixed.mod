MODULE divmod_mixed;
(* gm2: nocheck *)
(* Mixed-sign DIV and MOD of variables, generated without -fsoft-check-all (gm2 12's check is wrong). *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR a, b: INTEGER;
PROCEDURE Show(x, y: INTEGER);
BEGIN
  WriteInt(x, 4); WriteInt(y, 4); WriteString(" DIV"); WriteInt(x DIV y, 4);
  WriteString(" MOD"); WriteInt(x MOD y, 4); WriteLn
END Show;
BEGIN
  Show(-7, 2); Show(7, -2); Show(-7, -2); Show(7, 2);
  Show(-8, 2); Show(8, -2); Show(-1, 5); Show(1, -5); Show(-6, 4); Show(6, -4);
  a := -100; b := 7; WriteInt(a DIV b * b + a MOD b, 0); WriteLn
END divmod_mixed.
