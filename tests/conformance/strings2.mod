MODULE strings2;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
VAR full: ARRAY [0..4] OF CHAR; big: ARRAY [0..9] OF CHAR; one: ARRAY [0..0] OF CHAR;
    i: INTEGER; c: CHAR;
PROCEDURE Len(s: ARRAY OF CHAR): CARDINAL;
  VAR k: CARDINAL;
BEGIN
  k := 0; WHILE (k <= HIGH(s)) AND (s[k] # 0C) DO INC(k) END; RETURN k
END Len;
BEGIN
  full := "hello";                       (* exactly fills the array: no 0C terminator *)
  WriteString(full); WriteString("|"); WriteInt(Len(full), 2); WriteLn;
  big := "hi";                           (* the rest is filled with 0C *)
  WriteString(big); WriteString("|"); WriteInt(Len(big), 2); WriteInt(ORD(big[5]), 2); WriteLn;
  FOR i := 0 TO 4 DO big[i] := full[i] END; WriteString(big); WriteString("|"); WriteLn;
  full[0] := "j"; WriteString(full); WriteString(" "); WriteString(big); WriteLn;
  one := "x"; WriteString(one); WriteInt(Len(one), 2); WriteLn;
  c := "q"; big := "abc"; big[1] := c; WriteString(big); WriteLn;
  big := ""; WriteString("["); WriteString(big); WriteString("]"); WriteInt(Len(big), 2); WriteLn;
  WriteInt(Len("ten chars!"), 0); WriteInt(Len(""), 3); WriteLn;
  FOR i := 0 TO 4 DO Write(full[4 - i]) END; WriteLn
END strings2.
