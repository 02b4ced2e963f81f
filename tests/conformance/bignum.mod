MODULE bignum;
(* 50! and 2^200 with arrays of decimal digits *)
FROM InOut IMPORT Write, WriteLn, WriteString, WriteInt;
CONST Digits = 100;
TYPE Big = RECORD d: ARRAY [0..Digits-1] OF INTEGER; len: INTEGER END;
VAR x: Big; i: INTEGER;
PROCEDURE SetSmall(VAR b: Big; v: INTEGER);
  VAR k: INTEGER;
BEGIN
  FOR k := 0 TO Digits - 1 DO b.d[k] := 0 END;
  b.len := 0;
  REPEAT b.d[b.len] := v MOD 10; v := v DIV 10; INC(b.len) UNTIL v = 0
END SetSmall;
PROCEDURE MulSmall(VAR b: Big; m: INTEGER);
  VAR k, carry, t: INTEGER;
BEGIN
  carry := 0;
  FOR k := 0 TO b.len - 1 DO t := b.d[k] * m + carry; b.d[k] := t MOD 10; carry := t DIV 10 END;
  WHILE carry > 0 DO b.d[b.len] := carry MOD 10; carry := carry DIV 10; INC(b.len) END
END MulSmall;
PROCEDURE Print(VAR b: Big);
  VAR k: INTEGER;
BEGIN
  FOR k := b.len - 1 TO 0 BY -1 DO Write(CHR(ORD("0") + VAL(CARDINAL, b.d[k]))) END;
  WriteString(" ("); WriteInt(b.len, 0); WriteString(" digits)"); WriteLn
END Print;
PROCEDURE DigitSum(VAR b: Big): INTEGER;
  VAR k, s: INTEGER;
BEGIN
  s := 0; FOR k := 0 TO b.len - 1 DO s := s + b.d[k] END; RETURN s
END DigitSum;
BEGIN
  SetSmall(x, 1); FOR i := 2 TO 50 DO MulSmall(x, i) END; Print(x);
  WriteInt(DigitSum(x), 0); WriteLn;
  SetSmall(x, 1); FOR i := 1 TO 200 DO MulSmall(x, 2) END; Print(x);
  WriteInt(DigitSum(x), 0); WriteLn
END bignum.
