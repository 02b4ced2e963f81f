MODULE records;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
FROM RealInOut IMPORT WriteReal;
TYPE
  Date = RECORD day, month, year: INTEGER END;
  Point = RECORD x, y: REAL END;
  Person = RECORD
    name: ARRAY [0..15] OF CHAR;
    born: Date;
    home: RECORD street: ARRAY [0..15] OF CHAR; number: INTEGER; at: Point END;
    grades: ARRAY [1..3] OF INTEGER
  END;
VAR p, q: Person; people: ARRAY [1..3] OF Person; i, total: INTEGER;
PROCEDURE WriteDate(d: Date);
BEGIN
  WriteInt(d.day, 2); Write("/"); WriteInt(d.month, 2); Write("/"); WriteInt(d.year, 4)
END WriteDate;
PROCEDURE Older(VAR a, b: Person): BOOLEAN;
BEGIN
  RETURN a.born.year < b.born.year
END Older;
BEGIN
  p.name := "Ada"; p.born.day := 10; p.born.month := 12; p.born.year := 1815;
  p.home.street := "St James"; p.home.number := 12; p.home.at.x := 1.5; p.home.at.y := -2.25;
  p.grades[1] := 9; p.grades[2] := 8; p.grades[3] := 10;
  q := p;                                   (* record assignment copies everything *)
  q.name := "Charles"; q.born.year := 1791; q.home.at.x := 7.0; q.grades[2] := 1;
  WriteString(p.name); WriteString(" "); WriteDate(p.born); WriteLn;
  WriteString(q.name); WriteString(" "); WriteDate(q.born); WriteLn;
  WriteString(p.home.street); WriteInt(p.home.number, 3);
  WriteReal(p.home.at.x, 8); WriteReal(p.home.at.y, 10); WriteReal(q.home.at.x, 10); WriteLn;
  WriteInt(p.grades[2], 0); WriteInt(q.grades[2], 3); WriteLn;
  IF Older(q, p) THEN WriteString("Charles is older") END; WriteLn;
  people[1] := p; people[2] := q; people[3] := p; people[3].born.year := 2000;
  total := 0;
  FOR i := 1 TO 3 DO total := total + people[i].born.year END;
  WriteInt(total, 0); WriteLn
END records.
