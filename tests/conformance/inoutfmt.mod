MODULE inoutfmt;
FROM InOut IMPORT Write, WriteLn, WriteString, WriteInt, WriteCard, WriteOct, WriteHex;
VAR i: INTEGER; c: CARDINAL;
BEGIN
  Write("["); WriteInt(42, 0); Write("]"); Write("["); WriteInt(42, 1); Write("]");
  Write("["); WriteInt(42, 6); Write("]"); Write("["); WriteInt(-42, 6); Write("]"); WriteLn;
  Write("["); WriteInt(-42, 2); Write("]"); Write("["); WriteInt(0, 3); Write("]"); WriteLn;
  Write("["); WriteCard(42, 0); Write("]"); Write("["); WriteCard(42, 6); Write("]");
  Write("["); WriteCard(4294967295, 12); Write("]"); WriteLn;
  Write("["); WriteOct(8, 0); Write("]"); Write("["); WriteOct(8, 5); Write("]");
  Write("["); WriteOct(511, 1); Write("]"); Write("["); WriteOct(0, 3); Write("]"); WriteLn;
  Write("["); WriteHex(255, 0); Write("]"); Write("["); WriteHex(255, 5); Write("]");
  Write("["); WriteHex(48879, 8); Write("]"); Write("["); WriteHex(0, 2); Write("]"); WriteLn;
  Write("["); WriteString("abc"); Write("]"); Write("["); WriteString(""); Write("]"); WriteLn;
  FOR i := -2 TO 2 DO WriteInt(i * 1000, 7) END; WriteLn;
  FOR c := 1 TO 16 BY 5 DO WriteOct(c, 4); WriteHex(c, 4) END; WriteLn;
  Write(41C); Write('"'); Write("'"); Write(11C); Write("|"); WriteLn;
  WriteLn; WriteString("after an empty line"); WriteLn
END inoutfmt.
