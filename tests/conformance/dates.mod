MODULE dates;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE Weekday = (Sunday, Monday, Tuesday, Wednesday, Thursday, Friday, Saturday);
     Date = RECORD y, m, d: INTEGER END;
VAR dt: Date; w: Weekday; y, m, count: INTEGER;
PROCEDURE Leap(year: INTEGER): BOOLEAN;
BEGIN
  RETURN (year MOD 4 = 0) AND (year MOD 100 # 0) OR (year MOD 400 = 0)
END Leap;
PROCEDURE DaysIn(year, month: INTEGER): INTEGER;
BEGIN
  CASE month OF
    4, 6, 9, 11: RETURN 30
  | 2: IF Leap(year) THEN RETURN 29 ELSE RETURN 28 END
  ELSE RETURN 31
  END
END DaysIn;
PROCEDURE DayOfWeek(x: Date): Weekday;     (* Zeller-like, Sakamoto's method *)
  VAR t: ARRAY [1..12] OF INTEGER; yy: INTEGER;
BEGIN
  t[1] := 0; t[2] := 3; t[3] := 2; t[4] := 5; t[5] := 0; t[6] := 3;
  t[7] := 5; t[8] := 1; t[9] := 4; t[10] := 6; t[11] := 2; t[12] := 4;
  yy := x.y; IF x.m < 3 THEN DEC(yy) END;
  RETURN VAL(Weekday, (yy + yy DIV 4 - yy DIV 100 + yy DIV 400 + t[x.m] + x.d) MOD 7)
END DayOfWeek;
PROCEDURE WriteDay(x: Weekday);
BEGIN
  CASE x OF
    Sunday: WriteString("Sun") | Monday: WriteString("Mon") | Tuesday: WriteString("Tue")
  | Wednesday: WriteString("Wed") | Thursday: WriteString("Thu") | Friday: WriteString("Fri")
  | Saturday: WriteString("Sat")
  END
END WriteDay;
PROCEDURE DayOfYear(x: Date): INTEGER;
  VAR k, n: INTEGER;
BEGIN
  n := x.d; FOR k := 1 TO x.m - 1 DO n := n + DaysIn(x.y, k) END; RETURN n
END DayOfYear;
BEGIN
  dt.y := 1989; dt.m := 5; dt.d := 14; WriteDay(DayOfWeek(dt)); WriteInt(DayOfYear(dt), 4); WriteLn;
  dt.y := 2000; dt.m := 2; dt.d := 29; WriteDay(DayOfWeek(dt)); WriteInt(DayOfYear(dt), 4); WriteLn;
  dt.y := 2026; dt.m := 12; dt.d := 31; WriteDay(DayOfWeek(dt)); WriteInt(DayOfYear(dt), 4); WriteLn;
  count := 0; FOR y := 1900 TO 2100 DO IF Leap(y) THEN INC(count) END END; WriteInt(count, 0); WriteLn;
  count := 0;
  FOR y := 1901 TO 2000 DO
    FOR m := 1 TO 12 DO
      dt.y := y; dt.m := m; dt.d := 1; IF DayOfWeek(dt) = Sunday THEN INC(count) END
    END
  END;
  WriteInt(count, 0); WriteLn;
  FOR w := Monday TO Friday DO WriteDay(w); WriteString(" ") END; WriteLn
END dates.
