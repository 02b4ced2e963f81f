MODULE pointers;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE
  IntPtr = POINTER TO INTEGER;
  Pair = RECORD left, right: INTEGER END;
  PairPtr = POINTER TO Pair;
  ArrPtr = POINTER TO ARRAY [1..5] OF INTEGER;
VAR p, q: IntPtr; pp: PairPtr; ap: ArrPtr; i: INTEGER;
BEGIN
  NEW(p); p^ := 42;
  q := p; q^ := q^ + 1;                     (* aliases see the same cell *)
  WriteInt(p^, 0); WriteLn;
  NEW(q); q^ := 7;
  WriteInt(p^, 0); WriteInt(q^, 3); WriteLn;
  IF p # q THEN WriteString("distinct") END; WriteLn;
  DISPOSE(q);
  q := NIL;
  IF q = NIL THEN WriteString("q is NIL") END; WriteLn;
  NEW(pp); pp^.left := 3; pp^.right := 4;
  WriteInt(pp^.left * pp^.right, 0); WriteLn;
  NEW(ap);
  FOR i := 1 TO 5 DO ap^[i] := i * i END;
  WriteInt(ap^[5] + ap^[1], 0); WriteLn;
  DISPOSE(ap); DISPOSE(pp); DISPOSE(p);
  IF p = NIL THEN WriteString("DISPOSE sets NIL") ELSE WriteString("DISPOSE kept value") END; WriteLn
END pointers.
