MODULE setvars;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
TYPE Day = (Mon, Tue, Wed, Thu, Fri, Sat, Sun);
     Days = SET OF Day;
     Person = RECORD name: ARRAY [0..7] OF CHAR; free: Days END;
VAR i, j, k, n: CARDINAL; b: BITSET; d: Day; a, w: Days; people: ARRAY [1..3] OF Person;
    common: Days;
PROCEDURE Sq(x: CARDINAL): CARDINAL; BEGIN RETURN x * x END Sq;
PROCEDURE ShowBits(s: BITSET);
  VAR n: CARDINAL;
BEGIN
  FOR n := 0 TO 31 DO IF n IN s THEN WriteCard(n, 3) END END; WriteLn
END ShowBits;
PROCEDURE ShowDays(s: Days);
  VAR x: Day;
BEGIN
  FOR x := Mon TO Sun DO IF x IN s THEN WriteInt(ORD(x), 2) END END; WriteLn
END ShowDays;
PROCEDURE Book(VAR s: Days; x: Day); BEGIN EXCL(s, x) END Book;
PROCEDURE Count(s: Days): INTEGER;
  VAR x: Day; n: INTEGER;
BEGIN
  n := 0; FOR x := Mon TO Sun DO IF x IN s THEN INC(n) END END; RETURN n
END Count;
BEGIN
  i := 2; j := 5; k := 9;
  (* gm2 12 takes one variable element in a set constructor, but not several, no variable
     ranges and no function calls: those sets are built with INCL *)
  b := {i}; INCL(b, j); INCL(b, k); ShowBits(b);
  b := {}; FOR n := 1 TO 5 DO INCL(b, Sq(n)) END; ShowBits(b);
  b := {7..12} - {10}; ShowBits(b);
  d := Wed; a := Days{d}; INCL(a, Mon); INCL(a, Thu); INCL(a, Fri); ShowDays(a);
  w := Days{Mon..Fri}; ShowDays(w - a); ShowDays(w / a);
  people[1].name := "ann"; people[1].free := Days{Mon, Tue, Thu, Sat};
  people[2].name := "bob"; people[2].free := Days{Tue..Sat};
  people[3].name := "cyd"; people[3].free := Days{Mon..Sun} - Days{Wed};
  common := Days{Mon..Sun};
  FOR i := 1 TO 3 DO common := common * people[i].free END;
  ShowDays(common);
  Book(people[3].free, Thu); Book(people[3].free, Sun);
  ShowDays(people[3].free); WriteInt(Count(people[3].free), 0); WriteLn;
  IF Days{Tue} <= common THEN WriteString("all free on Tue") END; WriteLn;
  INCL(people[1].free, Sun); IF Sun IN people[1].free THEN WriteString("ann free on Sun") END; WriteLn
END setvars.
