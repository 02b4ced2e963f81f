MODULE gcd;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
VAR i, j: INTEGER; x, y: CARDINAL;
PROCEDURE Gcd(a, b: INTEGER): INTEGER;
BEGIN
  WHILE b # 0 DO a := a MOD b; IF a = 0 THEN RETURN b END; b := b MOD a END;
  RETURN a
END Gcd;
PROCEDURE GcdRec(a, b: CARDINAL): CARDINAL;
BEGIN
  IF b = 0 THEN RETURN a ELSE RETURN GcdRec(b, a MOD b) END
END GcdRec;
PROCEDURE GcdSub(a, b: INTEGER): INTEGER;   (* Euclid's original: by subtraction *)
BEGIN
  WHILE a # b DO IF a > b THEN a := a - b ELSE b := b - a END END;
  RETURN a
END GcdSub;
PROCEDURE Lcm(a, b: INTEGER): INTEGER; BEGIN RETURN a DIV Gcd(a, b) * b END Lcm;
BEGIN
  WriteInt(Gcd(48, 18), 0); WriteInt(Gcd(17, 5), 3); WriteInt(Gcd(100, 75), 4); WriteInt(Gcd(7, 0), 3); WriteLn;
  x := 1071; y := 462; WriteCard(GcdRec(x, y), 0); WriteCard(GcdRec(4000000000, 3000000000), 12); WriteLn;
  WriteInt(GcdSub(1071, 462), 0); WriteInt(Lcm(4, 6), 4); WriteInt(Lcm(21, 6), 4); WriteLn;
  FOR i := 1 TO 6 DO
    FOR j := 1 TO 6 DO WriteInt(Gcd(i, j), 2) END; WriteLn
  END
END gcd.
