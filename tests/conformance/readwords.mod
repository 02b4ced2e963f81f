MODULE readwords;
(* ReadString reads one blank-delimited word; ReadInt skips blanks and line ends.
   (gm2's readers hang at the end of input, so the input says how much follows.) *)
FROM InOut IMPORT ReadString, ReadInt, WriteString, WriteLn, WriteInt, Done;
VAR s, longest: ARRAY [0..31] OF CHAR; n, i, len, best, k: INTEGER;
BEGIN
  ReadInt(n);
  best := 0; longest := "";
  FOR i := 1 TO n DO
    ReadString(s);
    len := 0; WHILE s[len] # 0C DO INC(len) END;
    WriteInt(i, 2); WriteString(" ["); WriteString(s); WriteString("]"); WriteInt(len, 3); WriteLn;
    IF len > best THEN best := len; longest := s END
  END;
  ReadInt(k);
  IF Done THEN WriteString("last number "); WriteInt(k, 0); WriteLn END;
  WriteString("longest: "); WriteString(longest); WriteLn
END readwords.
