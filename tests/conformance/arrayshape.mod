MODULE arrayshape;
(* Array types declared apart with the same bounds and element type are one type to gm2 (its
   another.mod): assignment, value and VAR parameters, procedure variables whose open-array
   parameters' elements are aliases. Other bounds are a type mismatch (errors/array_bounds.mod). *)
FROM InOut IMPORT WriteString, WriteInt, WriteLn;
FROM RealInOut IMPORT WriteReal;
TYPE
  Real = REAL;
  A = ARRAY [0..2] OF INTEGER;
  B = ARRAY [0..2] OF INTEGER;
  PA = PROCEDURE (VAR ARRAY OF REAL);
  PB = PROCEDURE (VAR ARRAY OF Real);
VAR
  x: ARRAY [0..1] OF REAL; y: ARRAY [0..1] OF Real;
  a: A; b: B; c: ARRAY [0..2] OF INTEGER;
  pa: PA; pb: PB; i: INTEGER;

PROCEDURE Sum(v: A): INTEGER;
BEGIN
  RETURN v[0] + v[1] + v[2]
END Sum;

PROCEDURE Bump(VAR v: A);
BEGIN
  INC(v[2], 100)
END Bump;

PROCEDURE Scale(VAR z: ARRAY OF REAL);
VAR k: CARDINAL;
BEGIN
  FOR k := 0 TO HIGH(z) DO z[k] := z[k] * 2.0 END
END Scale;

BEGIN
  FOR i := 0 TO 2 DO b[i] := i * 10 END;
  a := b; c := a; Bump(c); b := c;
  WriteInt(Sum(a), 0); WriteString(' '); WriteInt(Sum(b), 0); WriteString(' ');
  WriteInt(Sum(c), 0); WriteLn;
  y[0] := 1.5; y[1] := 2.5; x := y;
  pa := Scale; pb := Scale; pa := pb;
  pa(x); pb(y); pa(y);
  WriteReal(x[0], 10); WriteReal(x[1], 10); WriteReal(y[0], 10); WriteReal(y[1], 10); WriteLn
END arrayshape.
