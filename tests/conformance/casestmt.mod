MODULE casestmt;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
TYPE Shape = (Circle, Square, Triangle, Hexagon);
VAR i: INTEGER; c: CHAR; s: Shape; vowels, digits, others: INTEGER; text: ARRAY [0..31] OF CHAR;
    k: CARDINAL;
PROCEDURE Sides(x: Shape): INTEGER;
BEGIN
  CASE x OF
    Circle: RETURN 0
  | Square: RETURN 4
  | Triangle: RETURN 3
  ELSE RETURN 6
  END
END Sides;
BEGIN
  FOR i := -3 TO 12 DO
    CASE i OF
      -3..-1: WriteString("n")
    | 0: WriteString("z")
    | 1, 3, 5, 7, 9: WriteString("o")
    | 2, 4, 6, 8: WriteString("e")
    ELSE WriteString("?")
    END
  END;
  WriteLn;
  text := "Hello World 2024, ok?";
  vowels := 0; digits := 0; others := 0; i := 0;
  WHILE text[i] # 0C DO
    c := CAP(text[i]);
    CASE c OF
      "A", "E", "I", "O", "U": INC(vowels)
    | "0".."9": INC(digits)
    | "B".."D", "F".."H", "J".."N", "P".."T", "V".."Z":
    ELSE INC(others)
    END;
    INC(i)
  END;
  WriteInt(vowels, 0); WriteInt(digits, 3); WriteInt(others, 3); WriteLn;
  FOR s := Circle TO Hexagon DO WriteInt(Sides(s), 2) END; WriteLn;
  FOR k := 0 TO 5 DO
    CASE k MOD 3 OF
      0: Write("a") | 1: Write("b") | 2: Write("c")
    END
  END;
  WriteLn;
  CASE 7 OF 1..5: WriteString("low") | 6..10: WriteString("high") END; WriteLn
END casestmt.
