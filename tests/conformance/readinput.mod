MODULE readinput;
FROM InOut IMPORT ReadInt, ReadString, WriteString, WriteLn, WriteInt;
VAR n, i, x, sum, max: INTEGER; name: ARRAY [0..31] OF CHAR;
BEGIN
  ReadString(name);
  ReadInt(n);
  sum := 0; max := MIN(INTEGER);
  FOR i := 1 TO n DO
    ReadInt(x); sum := sum + x;
    IF x > max THEN max := x END
  END;
  WriteString("name: "); WriteString(name); WriteLn;
  WriteString("count: "); WriteInt(n, 0); WriteLn;
  WriteString("sum: "); WriteInt(sum, 0); WriteLn;
  WriteString("max: "); WriteInt(max, 0); WriteLn
END readinput.
