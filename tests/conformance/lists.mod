MODULE lists;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE
  List = POINTER TO Node;
  Node = RECORD value: INTEGER; next: List END;
VAR head: List; i: INTEGER;
PROCEDURE Push(VAR l: List; v: INTEGER);
  VAR n: List;
BEGIN
  NEW(n); n^.value := v; n^.next := l; l := n
END Push;
PROCEDURE InsertSorted(VAR l: List; v: INTEGER);
  VAR n, p: List;
BEGIN
  NEW(n); n^.value := v;
  IF (l = NIL) OR (v <= l^.value) THEN n^.next := l; l := n
  ELSE
    p := l;
    WHILE (p^.next # NIL) AND (p^.next^.value < v) DO p := p^.next END;
    n^.next := p^.next; p^.next := n
  END
END InsertSorted;
PROCEDURE Print(l: List);
BEGIN
  WHILE l # NIL DO WriteInt(l^.value, 4); l := l^.next END; WriteLn
END Print;
PROCEDURE Length(l: List): INTEGER;
BEGIN
  IF l = NIL THEN RETURN 0 ELSE RETURN 1 + Length(l^.next) END
END Length;
PROCEDURE Reverse(l: List): List;
  VAR prev, next: List;
BEGIN
  prev := NIL;
  WHILE l # NIL DO next := l^.next; l^.next := prev; prev := l; l := next END;
  RETURN prev
END Reverse;
PROCEDURE Delete(VAR l: List; v: INTEGER);
  VAR p, dead: List;
BEGIN
  IF l = NIL THEN RETURN END;
  IF l^.value = v THEN dead := l; l := l^.next; DISPOSE(dead); RETURN END;
  p := l;
  WHILE (p^.next # NIL) AND (p^.next^.value # v) DO p := p^.next END;
  IF p^.next # NIL THEN dead := p^.next; p^.next := dead^.next; DISPOSE(dead) END
END Delete;
PROCEDURE FreeAll(VAR l: List);
  VAR n: List;
BEGIN
  WHILE l # NIL DO n := l; l := l^.next; DISPOSE(n) END
END FreeAll;
BEGIN
  head := NIL;
  FOR i := 1 TO 6 DO Push(head, i * i) END;
  Print(head); WriteInt(Length(head), 0); WriteLn;
  head := Reverse(head); Print(head);
  Delete(head, 1); Delete(head, 16); Delete(head, 36); Delete(head, 99); Print(head);
  FreeAll(head);
  IF head = NIL THEN WriteString("empty") END; WriteLn;
  FOR i := 0 TO 9 DO InsertSorted(head, (i * 7) MOD 10) END;
  Print(head);
  FreeAll(head)
END lists.
