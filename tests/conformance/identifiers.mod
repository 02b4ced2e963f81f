MODULE identifiers;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE Digits = SET OF [0..9];
CONST Odd = Digits{1, 3, 5, 7, 9}; Low = Digits{0..4};
VAR abc, ABC, Abc, aBc: INTEGER; end, begin, x1, x2: INTEGER; d, e: Digits; i: INTEGER;
BEGIN
  abc := 1; ABC := 2; Abc := 3; aBc := 4;        (* identifiers are case-sensitive *)
  end := 5; begin := 6;                          (* reserved words are upper case only *)
  x1 := 7; x2 := 8;
  WriteInt(abc, 0); WriteInt(ABC, 2); WriteInt(Abc, 2); WriteInt(aBc, 2);
  WriteInt(end, 2); WriteInt(begin, 2); WriteInt(x1, 2); WriteInt(x2, 2); WriteLn;
  d := Odd; e := Low; d := d * e;   (* gm2 12 folds constant set expressions wrongly *)
  FOR i := 0 TO 9 DO IF i IN d THEN WriteInt(i, 2) END END; WriteLn;
  d := Odd; d := d + e - Digits{0};
  FOR i := 0 TO 9 DO IF i IN d THEN WriteInt(i, 2) END END; WriteLn
END identifiers.
