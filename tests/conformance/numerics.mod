MODULE numerics;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM RealInOut IMPORT WriteReal;
FROM MathLib0 IMPORT sqrt, exp, ln, sin, cos, arctan;
TYPE Func = PROCEDURE (REAL): REAL;
VAR i, steps: INTEGER; x, s, term: REAL;
PROCEDURE Sq(t: REAL): REAL; BEGIN RETURN t * t END Sq;
PROCEDURE Gauss(t: REAL): REAL; BEGIN RETURN exp(-t * t) END Gauss;
PROCEDURE Newton(a: REAL): REAL;      (* square root by Newton's iteration *)
  VAR r: REAL; k: INTEGER;
BEGIN
  r := a; IF r < 1.0 THEN r := 1.0 END;
  FOR k := 1 TO 30 DO r := 0.5 * (r + a / r) END;
  RETURN r
END Newton;
PROCEDURE Simpson(f: Func; a, b: REAL; n: INTEGER): REAL;
  VAR h, sum: REAL; k: INTEGER;
BEGIN
  h := (b - a) / FLOAT(n); sum := f(a) + f(b);
  FOR k := 1 TO n - 1 DO
    IF ODD(k) THEN sum := sum + 4.0 * f(a + FLOAT(k) * h) ELSE sum := sum + 2.0 * f(a + FLOAT(k) * h) END
  END;
  RETURN sum * h / 3.0
END Simpson;
PROCEDURE Bisect(f: Func; lo, hi, target: REAL): REAL;
  VAR mid: REAL; k: INTEGER;
BEGIN
  FOR k := 1 TO 60 DO
    mid := (lo + hi) / 2.0;
    IF f(mid) < target THEN lo := mid ELSE hi := mid END
  END;
  RETURN (lo + hi) / 2.0
END Bisect;
BEGIN
  WriteReal(Newton(2.0), 12); WriteReal(Newton(1.0E6), 14); WriteReal(Newton(0.25), 12); WriteLn;
  WriteReal(Newton(2.0) - sqrt(2.0), 12); WriteLn;
  WriteReal(Simpson(Sq, 0.0, 3.0, 10), 12); WriteReal(Simpson(Gauss, -5.0, 5.0, 100) * Simpson(Gauss, -5.0, 5.0, 100), 12); WriteLn;
  WriteReal(Bisect(Sq, 0.0, 10.0, 2.0), 12); WriteLn;
  s := 0.0; FOR i := 0 TO 9999 DO s := s + 4.0 * (1.0 - 2.0 * FLOAT(i MOD 2)) / FLOAT(2 * i + 1) END;
  WriteReal(s, 12); WriteLn;
  s := 1.0; term := 1.0; FOR i := 1 TO 20 DO term := term / FLOAT(i); s := s + term END;
  WriteReal(s, 12); WriteReal(s - exp(1.0), 12); WriteLn;
  x := 0.5; WriteReal(sin(x) / cos(x), 12); WriteReal(arctan(sin(x) / cos(x)), 12); WriteReal(ln(exp(x)), 12); WriteLn;
  steps := 0; x := 27.0;
  WHILE x > 1.0 DO x := x / 3.0; INC(steps) END; WriteInt(steps, 0); WriteLn
END numerics.
