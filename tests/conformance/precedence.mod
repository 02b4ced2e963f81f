MODULE precedence;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM RealInOut IMPORT WriteReal;
VAR a, b, c: INTEGER; x: REAL; p: BOOLEAN;
PROCEDURE WB(v: BOOLEAN); BEGIN IF v THEN WriteString("T ") ELSE WriteString("F ") END END WB;
BEGIN
  a := 2; b := 3; c := 4;
  WriteInt(a + b * c, 0); WriteInt((a + b) * c, 4); WriteInt(a * b + c, 4); WriteInt(a - b - c, 4); WriteLn;
  WriteInt(100 DIV 10 DIV 5, 0); WriteInt(100 DIV (10 DIV 5), 4); WriteInt(17 MOD 5 * 2, 4); WriteLn;
  WriteInt(-a * b, 0); WriteInt(-a + b, 4); WriteInt(- a - b, 4); WriteInt(+a, 4); WriteLn;
  WriteInt(a * (-1) + 0, 0) ; WriteLn;
  x := 1.0 + 2.0 * 3.0 / 4.0 - 0.5; WriteReal(x, 10); WriteLn;
  x := -2.0 * 3.0; WriteReal(x, 10); WriteLn;
  p := (a < b) AND (b < c); WB(p);
  p := a < b + c; WB(p);                     (* + binds tighter than < *)
  p := (a = 2) OR (b = 0) AND (c = 0); WB(p);  (* AND binds tighter than OR *)
  p := NOT (a > b) AND (c > b); WB(p);
  p := a IN {1, 2, 3}; WB(p);
  WriteLn;
  WriteInt(a * b MOD c, 0); WriteInt(a + b MOD c, 4); WriteInt(((a + b) * (c - a)) DIV b, 4); WriteLn
END precedence.
