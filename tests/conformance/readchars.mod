MODULE readchars;
FROM InOut IMPORT Read, Write, WriteString, WriteLn, WriteInt, EOL, Done;
VAR c: CHAR; lines, letters, others: INTEGER;
BEGIN
  lines := 0; letters := 0; others := 0;
  LOOP
    Read(c);
    IF NOT Done THEN EXIT END;
    IF c = EOL THEN INC(lines)
    ELSIF (CAP(c) >= "A") AND (CAP(c) <= "Z") THEN INC(letters); Write(CAP(c))
    ELSE INC(others)
    END
  END;
  WriteLn;
  WriteInt(lines, 0); WriteInt(letters, 4); WriteInt(others, 4); WriteLn
END readchars.
