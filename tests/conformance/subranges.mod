MODULE subranges;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard, Write;
TYPE
  Digit = [0..9];
  Index = [1..100];
  Upper = ["A".."Z"];
  Neg = [-10..-1];
  Day = (Mon, Tue, Wed, Thu, Fri, Sat, Sun);
  Work = [Mon..Fri];
VAR d: Digit; i: Index; u: Upper; n: Neg; w: Work; sum: INTEGER; k: INTEGER;
    counts: ARRAY Digit OF INTEGER;
BEGIN
  sum := 0;
  FOR d := 0 TO 9 DO k := d; counts[d] := k * k; sum := sum + counts[d] END;
  WriteInt(sum, 0); WriteLn;
  WriteInt(MIN(Digit), 0); WriteInt(MAX(Digit), 3); WriteInt(MIN(Neg), 4); WriteInt(MAX(Neg), 4); WriteLn;
  i := 50; i := i * 2; WriteInt(i, 0); WriteLn;
  k := 37; d := k MOD 10; WriteInt(d, 0); WriteLn;
  u := "M"; INC(u); Write(u); u := MAX(Upper); Write(u); Write(MIN(Upper)); WriteLn;
  n := -5; n := n - 5; WriteInt(n, 0); WriteLn;
  w := Thu; INC(w); WriteInt(ORD(w), 0); WriteInt(ORD(MAX(Work)), 2); WriteLn;
  FOR w := Mon TO Fri DO WriteInt(ORD(w), 2) END; WriteLn
END subranges.
