MODULE nested;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR g: INTEGER;
PROCEDURE Level1(a: INTEGER);
  VAR x: INTEGER;
  PROCEDURE Level2(b: INTEGER);
    VAR y: INTEGER;
    PROCEDURE Level3(c: INTEGER);
      VAR z: INTEGER;
    BEGIN
      z := a + b + c;
      x := x + 1;             (* two levels up *)
      y := y + 10;            (* one level up *)
      g := g + 100;           (* global *)
      WriteString("L3 a,b,c,z="); WriteInt(a, 0); WriteInt(b, 3); WriteInt(c, 3); WriteInt(z, 4); WriteLn
    END Level3;
  BEGIN
    y := 0;
    Level3(b + 1); Level3(b + 2);
    WriteString("L2 y="); WriteInt(y, 0); WriteLn
  END Level2;
BEGIN
  x := 0;
  Level2(a * 2);
  WriteString("L1 x="); WriteInt(x, 0); WriteLn
END Level1;
PROCEDURE Counter(n: INTEGER): INTEGER;
  VAR total: INTEGER;
  PROCEDURE Walk(k: INTEGER);      (* recursive nested procedure updating an enclosing local *)
  BEGIN
    IF k > 0 THEN total := total + k; Walk(k - 1) END
  END Walk;
BEGIN
  total := 0; Walk(n); RETURN total
END Counter;
PROCEDURE Outer(): INTEGER;
  VAR v: INTEGER;
  PROCEDURE SetV(VAR target: INTEGER); BEGIN target := 77 END SetV;
  PROCEDURE Shadow(): INTEGER;
    VAR v: INTEGER;            (* shadows Outer's v *)
  BEGIN
    v := 5; RETURN v
  END Shadow;
BEGIN
  v := 1; SetV(v); RETURN v + Shadow()
END Outer;
PROCEDURE Rec(depth: INTEGER; acc: INTEGER);
  PROCEDURE Show; BEGIN WriteInt(depth, 2); WriteInt(acc, 4) END Show;
BEGIN
  Show;
  IF depth < 3 THEN Rec(depth + 1, acc * 2) END;
  Show                           (* each activation sees its own depth and acc *)
END Rec;
BEGIN
  g := 0;
  Level1(1); Level1(5);
  WriteString("g="); WriteInt(g, 0); WriteLn;
  WriteInt(Counter(10), 0); WriteLn;
  WriteInt(Outer(), 0); WriteLn;
  Rec(0, 1); WriteLn
END nested.
