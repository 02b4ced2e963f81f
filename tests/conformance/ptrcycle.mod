MODULE ptrcycle;
(* Types that reach themselves through a pointer, declared in any order (gm2's arrayptr,
   arrayptr6): an array of pointers to records holding the array, an alias of a pointer to an
   array of that alias, a pointer's inline record naming a later type. *)
FROM InOut IMPORT WriteString, WriteInt, WriteLn;
FROM Storage IMPORT ALLOCATE;
TYPE
  Row = ARRAY [0..2] OF Node;
  Node = POINTER TO RECORD v: INTEGER; kids: Row END;
  P = Q;
  Q = POINTER TO ARRAY [0..1] OF P;
  List = POINTER TO RECORD item: Item; next: List END;
  Item = [0..99];
VAR
  r: Row; q: P; l, m: List; i: INTEGER;

PROCEDURE Sum(n: Node): INTEGER;
VAR s, k: INTEGER;
BEGIN
  IF n = NIL THEN RETURN 0 END;
  s := n^.v;
  FOR k := 0 TO 2 DO s := s + Sum(n^.kids[k]) END;
  RETURN s
END Sum;

BEGIN
  FOR i := 0 TO 2 DO NEW(r[i]); r[i]^.v := i + 1 END;
  NEW(r[0]^.kids[1]); r[0]^.kids[1]^.v := 10;
  WriteString('sum '); WriteInt(Sum(r[0]) + Sum(r[1]) + Sum(r[2]), 0); WriteLn;
  NEW(q); NEW(q^[1]); q^[1]^[0] := q;
  IF q^[1]^[0] = q THEN WriteString('q reaches itself') ELSE WriteString('no') END; WriteLn;
  l := NIL;
  FOR i := 1 TO 4 DO NEW(m); m^.item := i * i; m^.next := l; l := m END;
  WHILE l # NIL DO WriteInt(l^.item, 3); l := l^.next END; WriteLn
END ptrcycle.
