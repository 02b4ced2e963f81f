MODULE chars;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
VAR c: CHAR; i, n: INTEGER; s: ARRAY [0..40] OF CHAR;
PROCEDURE IsLetter(x: CHAR): BOOLEAN;
BEGIN RETURN ((x >= "a") AND (x <= "z")) OR ((x >= "A") AND (x <= "Z")) END IsLetter;
PROCEDURE Lower(x: CHAR): CHAR;
BEGIN
  IF (x >= "A") AND (x <= "Z") THEN RETURN CHR(ORD(x) - ORD("A") + ORD("a")) ELSE RETURN x END
END Lower;
PROCEDURE Rot13(x: CHAR): CHAR;
BEGIN
  IF (x >= "a") AND (x <= "z") THEN RETURN CHR((ORD(x) - ORD("a") + 13) MOD 26 + ORD("a"))
  ELSIF (x >= "A") AND (x <= "Z") THEN RETURN CHR((ORD(x) - ORD("A") + 13) MOD 26 + ORD("A"))
  ELSE RETURN x
  END
END Rot13;
BEGIN
  FOR c := "A" TO "Z" DO Write(c) END; WriteLn;
  FOR i := 0 TO 9 DO Write(CHR(ORD("0") + VAL(CARDINAL, i))) END; WriteLn;
  s := "Hello, World! Modula-2 in 1989.";
  i := 0; n := 0;
  WHILE s[i] # 0C DO IF IsLetter(s[i]) THEN INC(n) END; INC(i) END;
  WriteInt(n, 0); WriteInt(i, 3); WriteLn;
  i := 0; WHILE s[i] # 0C DO Write(CAP(s[i])); INC(i) END; WriteLn;
  i := 0; WHILE s[i] # 0C DO Write(Lower(s[i])); INC(i) END; WriteLn;
  i := 0; WHILE s[i] # 0C DO Write(Rot13(s[i])); INC(i) END; WriteLn;
  IF "a" < "b" THEN WriteString("a<b ") END;
  IF "Z" < "a" THEN WriteString("Z<a ") END;
  IF 0C < " " THEN WriteString("0C<space") END; WriteLn;
  c := "x"; c := VAL(CHAR, ORD(c) + 1); Write(c); WriteCard(ORD(c), 4); WriteLn;
  c := 12C; WriteCard(ORD(c), 0); c := 177C; WriteCard(ORD(c), 4); WriteLn;
  s[0] := "o"; s[1] := "k"; s[2] := 0C; WriteString(s); WriteLn
END chars.
