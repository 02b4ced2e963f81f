MODULE proctypes;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE
  IntFunc = PROCEDURE (INTEGER): INTEGER;
  BinOp = PROCEDURE (INTEGER, INTEGER): INTEGER;
  Action = PROCEDURE;
  Visitor = PROCEDURE (VAR INTEGER);
VAR f: IntFunc; ops: ARRAY [1..4] OF BinOp; a: Action; i, counter: INTEGER;
    data: ARRAY [1..5] OF INTEGER;
PROCEDURE Square(x: INTEGER): INTEGER; BEGIN RETURN x * x END Square;
PROCEDURE Twice(x: INTEGER): INTEGER; BEGIN RETURN 2 * x END Twice;
PROCEDURE Add(x, y: INTEGER): INTEGER; BEGIN RETURN x + y END Add;
PROCEDURE Sub(x, y: INTEGER): INTEGER; BEGIN RETURN x - y END Sub;
PROCEDURE Mul(x, y: INTEGER): INTEGER; BEGIN RETURN x * y END Mul;
PROCEDURE Max(x, y: INTEGER): INTEGER;
BEGIN IF x > y THEN RETURN x ELSE RETURN y END END Max;
PROCEDURE Hello; BEGIN WriteString("hello from a procedure variable"); WriteLn END Hello;
PROCEDURE Tick; BEGIN INC(counter) END Tick;
PROCEDURE Bump(VAR x: INTEGER); BEGIN x := x + 100 END Bump;
PROCEDURE Apply(g: IntFunc; x: INTEGER): INTEGER; BEGIN RETURN g(x) END Apply;
PROCEDURE Compose(g, h: IntFunc; x: INTEGER): INTEGER; BEGIN RETURN g(h(x)) END Compose;
PROCEDURE Fold(op: BinOp; init: INTEGER; VAR v: ARRAY OF INTEGER): INTEGER;
  VAR k, acc: INTEGER;
BEGIN
  acc := init;
  FOR k := 0 TO HIGH(v) DO acc := op(acc, v[k]) END;
  RETURN acc
END Fold;
PROCEDURE ForEach(visit: Visitor; VAR v: ARRAY OF INTEGER);
  VAR k: INTEGER;
BEGIN
  FOR k := 0 TO HIGH(v) DO visit(v[k]) END
END ForEach;
PROCEDURE Repeat(n: INTEGER; p: Action);
BEGIN
  WHILE n > 0 DO p; DEC(n) END
END Repeat;
BEGIN
  f := Square; WriteInt(f(7), 0); WriteLn;
  f := Twice; WriteInt(f(7), 0); WriteLn;
  WriteInt(Apply(Square, 5), 0); WriteInt(Compose(Square, Twice, 3), 4);
  WriteInt(Compose(Twice, Square, 3), 4); WriteLn;
  ops[1] := Add; ops[2] := Sub; ops[3] := Mul; ops[4] := Max;
  FOR i := 1 TO 4 DO WriteInt(ops[i](12, 5), 4) END; WriteLn;
  FOR i := 1 TO 5 DO data[i] := i END;
  WriteInt(Fold(Add, 0, data), 0); WriteInt(Fold(Mul, 1, data), 5); WriteInt(Fold(Max, -1, data), 3); WriteLn;
  ForEach(Bump, data);
  FOR i := 1 TO 5 DO WriteInt(data[i], 4) END; WriteLn;
  a := Hello; a;
  counter := 0; Repeat(5, Tick); WriteInt(counter, 0); WriteLn
END proctypes.
