MODULE enums;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE
  Color = (Red, Orange, Yellow, Green, Blue, Indigo, Violet);
  Day = (Mon, Tue, Wed, Thu, Fri, Sat, Sun);
VAR c: Color; d: Day; n: INTEGER;
    names: ARRAY Color OF ARRAY [0..7] OF CHAR;
PROCEDURE WriteDay(x: Day);
BEGIN
  CASE x OF
    Mon: WriteString("Mon") | Tue: WriteString("Tue") | Wed: WriteString("Wed")
  | Thu: WriteString("Thu") | Fri: WriteString("Fri")
  | Sat, Sun: WriteString("Weekend")
  END
END WriteDay;
PROCEDURE Next(x: Day): Day;
BEGIN
  IF x = MAX(Day) THEN RETURN MIN(Day) ELSE INC(x); RETURN x END
END Next;
BEGIN
  names[Red] := "red"; names[Orange] := "orange"; names[Yellow] := "yellow";
  names[Green] := "green"; names[Blue] := "blue"; names[Indigo] := "indigo";
  names[Violet] := "violet";
  FOR c := Red TO Violet DO
    WriteInt(ORD(c), 2); WriteString(" "); WriteString(names[c]); WriteLn
  END;
  FOR c := Violet TO Red BY -2 DO WriteString(names[c]); WriteString(" ") END; WriteLn;
  c := VAL(Color, 4); WriteString(names[c]); WriteLn;
  c := MIN(Color); INC(c, 3); WriteString(names[c]); DEC(c); WriteString(names[c]); WriteLn;
  IF Red < Blue THEN WriteString("Red<Blue") END;
  IF Violet > Indigo THEN WriteString(" Violet>Indigo") END; WriteLn;
  d := Fri; n := 0;
  REPEAT WriteDay(d); WriteString(" "); d := Next(d); INC(n) UNTIL n = 9; WriteLn;
  WriteInt(ORD(MAX(Day)), 0); WriteInt(ORD(MIN(Color)), 2); WriteLn;
  d := Sun; IF d # Sat THEN WriteString("Sun#Sat") END; WriteLn
END enums.
