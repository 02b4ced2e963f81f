MODULE intedges;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
VAR i, j: INTEGER; c, d: CARDINAL;
BEGIN
  WriteInt(MAX(INTEGER), 0); WriteLn;
  WriteInt(MIN(INTEGER), 0); WriteLn;
  WriteCard(MAX(CARDINAL), 0); WriteLn;
  WriteCard(MIN(CARDINAL), 0); WriteLn;
  i := MAX(INTEGER); DEC(i); INC(i); WriteInt(i, 0); WriteLn;
  i := MIN(INTEGER); INC(i); WriteInt(i, 0); WriteLn;
  i := MIN(INTEGER) + 1; i := -i; WriteInt(i, 0); WriteLn;
  j := MAX(INTEGER) DIV 2; WriteInt(j * 2 + 1, 0); WriteLn;
  c := MAX(CARDINAL); c := c - 1; WriteCard(c, 0); WriteLn;
  c := MAX(CARDINAL) DIV 2 + 1; WriteCard(c, 0); WriteLn;
  d := 65536; c := d * 65535; WriteCard(c, 0); WriteLn;
  i := 46340; WriteInt(i * i, 0); WriteLn;
  i := -46340; WriteInt(i * i, 0); WriteLn;
  i := MAX(INTEGER); WriteInt(i - MAX(INTEGER), 0); WriteLn;
  i := MIN(INTEGER); WriteInt(i DIV 1, 0); WriteLn;
  c := 0; INC(c, 4000000000); WriteCard(c, 0); WriteLn;
  WriteInt(-2147483647 - 1, 0); WriteLn;
  i := 2147483647; WriteInt(i, 12); WriteInt(-i, 12); WriteLn
END intedges.
