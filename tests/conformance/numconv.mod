MODULE numconv;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
VAR i: INTEGER; c: CARDINAL; buf: ARRAY [0..39] OF CHAR;
PROCEDURE Roman(n: INTEGER);
  TYPE Table = ARRAY [1..13] OF INTEGER;
  VAR k: INTEGER; vals: Table; syms: ARRAY [1..13] OF ARRAY [0..1] OF CHAR;
BEGIN
  vals[1] := 1000; syms[1] := "M";  vals[2] := 900; syms[2] := "CM"; vals[3] := 500; syms[3] := "D";
  vals[4] := 400;  syms[4] := "CD"; vals[5] := 100; syms[5] := "C";  vals[6] := 90;  syms[6] := "XC";
  vals[7] := 50;   syms[7] := "L";  vals[8] := 40;  syms[8] := "XL"; vals[9] := 10;  syms[9] := "X";
  vals[10] := 9;   syms[10] := "IX"; vals[11] := 5; syms[11] := "V"; vals[12] := 4;  syms[12] := "IV";
  vals[13] := 1;   syms[13] := "I";
  FOR k := 1 TO 13 DO
    WHILE n >= vals[k] DO WriteString(syms[k]); n := n - vals[k] END
  END
END Roman;
PROCEDURE ToBase(x: CARDINAL; base: CARDINAL; VAR s: ARRAY OF CHAR);
  VAR digits: ARRAY [0..35] OF CHAR; n, k, d: CARDINAL;
BEGIN
  digits := "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ";
  n := 0;
  REPEAT d := x MOD base; s[n] := digits[d]; x := x DIV base; INC(n) UNTIL x = 0;
  s[n] := 0C;
  k := 0;
  WHILE k < n DIV 2 DO d := ORD(s[k]); s[k] := s[n - 1 - k]; s[n - 1 - k] := CHR(d); INC(k) END
END ToBase;
PROCEDURE Parse(s: ARRAY OF CHAR; base: CARDINAL): CARDINAL;
  VAR k, v, d: CARDINAL; ch: CHAR;
BEGIN
  v := 0; k := 0;
  WHILE (k <= HIGH(s)) AND (s[k] # 0C) DO
    ch := CAP(s[k]);
    IF ch <= "9" THEN d := ORD(ch) - ORD("0") ELSE d := ORD(ch) - ORD("A") + 10 END;
    v := v * base + d; INC(k)
  END;
  RETURN v
END Parse;
BEGIN
  FOR i := 1 TO 12 DO Roman(i); Write(" ") END; WriteLn;
  Roman(1989); Write(" "); Roman(2024); Write(" "); Roman(3999); Write(" "); Roman(444); WriteLn;
  c := 1989;
  ToBase(c, 2, buf); WriteString(buf); Write(" ");
  ToBase(c, 8, buf); WriteString(buf); Write(" ");
  ToBase(c, 16, buf); WriteString(buf); Write(" ");
  ToBase(c, 36, buf); WriteString(buf); WriteLn;
  ToBase(MAX(CARDINAL), 16, buf); WriteString(buf); Write(" "); ToBase(0, 7, buf); WriteString(buf); WriteLn;
  WriteCard(Parse("7C5", 16), 0); WriteCard(Parse("11111000101", 2), 6); WriteCard(Parse("zz", 36), 6);
  WriteCard(Parse("ffffffff", 16), 12); WriteLn
END numconv.
