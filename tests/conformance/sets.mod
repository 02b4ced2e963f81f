MODULE sets;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE
  Fruit = (Apple, Banana, Cherry, Date, Elder, Fig, Grape);
  Basket = SET OF Fruit;
  Small = SET OF [0..15];
VAR a, b, c: Basket; f: Fruit; s, t: Small; i: INTEGER;
PROCEDURE Show(x: Basket);
  VAR g: Fruit;
BEGIN
  WriteString("{");
  FOR g := Apple TO Grape DO
    IF g IN x THEN WriteInt(ORD(g), 2) END
  END;
  WriteString(" }"); WriteLn
END Show;
PROCEDURE ShowSmall(x: Small);
  VAR k: INTEGER;
BEGIN
  FOR k := 0 TO 15 DO IF k IN x THEN WriteInt(k, 3) END END; WriteLn
END ShowSmall;
BEGIN
  a := Basket{Apple, Cherry..Elder};
  b := Basket{Banana, Date, Grape};
  Show(a); Show(b);
  c := a + b; Show(c);            (* union *)
  c := a * b; Show(c);            (* intersection *)
  c := a - b; Show(c);            (* difference *)
  c := a / b; Show(c);            (* symmetric difference *)
  c := Basket{}; Show(c);
  INCL(c, Fig); INCL(c, Apple); Show(c);
  EXCL(c, Apple); EXCL(c, Banana); Show(c);
  IF Basket{Cherry} <= a THEN WriteString("subset ") END;
  IF a >= Basket{Cherry, Date} THEN WriteString("superset ") END;
  IF NOT (b <= a) THEN WriteString("notsubset ") END;
  IF a = Basket{Apple, Cherry, Date, Elder} THEN WriteString("equal ") END;
  IF a # b THEN WriteString("different") END; WriteLn;
  IF Fig IN a THEN WriteString("fig in a") ELSE WriteString("no fig in a") END; WriteLn;
  s := Small{0, 2..5, 15}; t := Small{1..4};
  ShowSmall(s + t); ShowSmall(s * t); ShowSmall(s - t); ShowSmall(s / t);
  i := 3; INCL(s, i + 7); ShowSmall(s);
  f := Cherry; IF f IN a * b THEN WriteString("yes") ELSE WriteString("no") END; WriteLn;
  c := Basket{};
  FOR f := Apple TO Grape DO IF ODD(ORD(f)) THEN INCL(c, f) END END; Show(c)
END sets.
