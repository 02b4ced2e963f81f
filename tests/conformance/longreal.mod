MODULE longreal;
(* REAL and LONGREAL are two types (gm2's longtypes2): assignment compatible both ways, a value
   parameter of one takes the other, and = and # compare them; a VAR parameter needs the identical type
   (errors/var_longreal.mod), and they do not mix in arithmetic or in < (gm2). *)
FROM InOut IMPORT WriteString, WriteLn;
FROM RealInOut IMPORT WriteReal;
VAR
  r: REAL; l: LONGREAL;

PROCEDURE Twice(x: LONGREAL): REAL;
BEGIN
  RETURN x * 2.0
END Twice;

PROCEDURE Halve(VAR x: LONGREAL);
BEGIN
  x := x / 2.0
END Halve;

BEGIN
  r := 1.25; l := r; Halve(l); r := l;
  WriteReal(r, 12); WriteLn;
  r := Twice(r); WriteReal(r, 12); WriteLn;
  IF r = l THEN WriteString('equal') ELSE WriteString('different') END; WriteLn;
  IF l # r THEN WriteString('l # r') END; WriteLn
END longreal.
