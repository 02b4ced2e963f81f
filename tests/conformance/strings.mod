MODULE strings;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
CONST Max = 63;
TYPE String = ARRAY [0..Max] OF CHAR;
VAR s, t, u: String; n: INTEGER;
PROCEDURE Length(VAR x: ARRAY OF CHAR): INTEGER;
  VAR k: INTEGER;
BEGIN
  k := 0;
  WHILE (k <= VAL(INTEGER, HIGH(x))) AND (x[k] # 0C) DO INC(k) END;
  RETURN k
END Length;
PROCEDURE Assign(src: ARRAY OF CHAR; VAR dst: ARRAY OF CHAR);
  VAR k: CARDINAL;
BEGIN
  k := 0;
  WHILE (k <= HIGH(src)) AND (k <= HIGH(dst)) AND (src[k] # 0C) DO dst[k] := src[k]; INC(k) END;
  IF k <= HIGH(dst) THEN dst[k] := 0C END
END Assign;
PROCEDURE Concat(a, b: ARRAY OF CHAR; VAR r: ARRAY OF CHAR);
  VAR i, j: INTEGER;
BEGIN
  i := 0;
  WHILE (i <= VAL(INTEGER, HIGH(a))) AND (a[i] # 0C) DO r[i] := a[i]; INC(i) END;
  j := 0;
  WHILE (j <= VAL(INTEGER, HIGH(b))) AND (b[j] # 0C) DO r[i] := b[j]; INC(i); INC(j) END;
  r[i] := 0C
END Concat;
PROCEDURE Reverse(VAR x: ARRAY OF CHAR);
  VAR i, j: INTEGER; c: CHAR;
BEGIN
  i := 0; j := Length(x) - 1;
  WHILE i < j DO c := x[i]; x[i] := x[j]; x[j] := c; INC(i); DEC(j) END
END Reverse;
PROCEDURE Compare(VAR a, b: ARRAY OF CHAR): INTEGER;
  VAR k: INTEGER;
BEGIN
  k := 0;
  WHILE (a[k] = b[k]) AND (a[k] # 0C) DO INC(k) END;
  IF a[k] < b[k] THEN RETURN -1 ELSIF a[k] > b[k] THEN RETURN 1 ELSE RETURN 0 END
END Compare;
PROCEDURE IsPalindrome(x: ARRAY OF CHAR): BOOLEAN;
  VAR i, j: INTEGER;
BEGIN
  i := 0; j := Length(x) - 1;
  WHILE i < j DO
    WHILE (i < j) AND (x[i] = " ") DO INC(i) END;
    WHILE (i < j) AND (x[j] = " ") DO DEC(j) END;
    IF CAP(x[i]) # CAP(x[j]) THEN RETURN FALSE END;
    INC(i); DEC(j)
  END;
  RETURN TRUE
END IsPalindrome;
PROCEDURE CountWords(VAR x: ARRAY OF CHAR): INTEGER;
  VAR k, words: INTEGER; inWord: BOOLEAN;
BEGIN
  words := 0; inWord := FALSE; k := 0;
  WHILE x[k] # 0C DO
    IF x[k] = " " THEN inWord := FALSE
    ELSIF NOT inWord THEN inWord := TRUE; INC(words)
    END;
    INC(k)
  END;
  RETURN words
END CountWords;
PROCEDURE Pos(VAR pat, x: ARRAY OF CHAR): INTEGER;
  VAR i, j, lp, lx: INTEGER;
BEGIN
  lp := Length(pat); lx := Length(x);
  FOR i := 0 TO lx - lp DO
    j := 0;
    WHILE (j < lp) AND (x[i + j] = pat[j]) DO INC(j) END;
    IF j = lp THEN RETURN i END
  END;
  RETURN -1
END Pos;
BEGIN
  s := "Programming in Modula-2";
  WriteString(s); WriteInt(Length(s), 4); WriteLn;
  Assign("Wirth", t); WriteString(t); WriteInt(Length(t), 3); WriteLn;
  Concat(t, ", Niklaus", u); WriteString(u); WriteLn;
  Reverse(u); WriteString(u); WriteLn;
  t := "apple"; u := "apricot"; WriteInt(Compare(t, u), 0);
  WriteInt(Compare(u, t), 3); WriteInt(Compare(t, t), 3); WriteLn;
  t := "app"; u := "apple"; WriteInt(Compare(t, u), 0); WriteLn;
  IF IsPalindrome("A man a plan a canal Panama") THEN WriteString("palindrome") END; WriteLn;
  IF NOT IsPalindrome("Modula") THEN WriteString("not palindrome") END; WriteLn;
  WriteInt(CountWords(s), 0); WriteLn;
  t := "Modula"; WriteInt(Pos(t, s), 0); t := "Pascal"; WriteInt(Pos(t, s), 3); WriteLn;
  n := 0; s := "";
  WHILE n < 10 DO s[n] := CHR(ORD("a") + VAL(CARDINAL, n)); INC(n) END; s[n] := 0C;
  WriteString(s); WriteLn;
  s[3] := 0C; WriteString(s); WriteInt(Length(s), 2); WriteLn
END strings.
