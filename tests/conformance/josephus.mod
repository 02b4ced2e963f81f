MODULE josephus;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE Ring = POINTER TO Cell;
     Cell = RECORD id: INTEGER; next: Ring END;
VAR i: INTEGER;
PROCEDURE Solve(n, k: INTEGER): INTEGER;
  VAR first, last, p, dead: Ring; j: INTEGER;
BEGIN
  NEW(first); first^.id := 1; last := first;
  FOR j := 2 TO n DO NEW(p); p^.id := j; last^.next := p; last := p END;
  last^.next := first;
  p := last;
  WHILE p^.next # p DO
    FOR j := 1 TO k - 1 DO p := p^.next END;
    dead := p^.next; p^.next := dead^.next;
    IF n <= 10 THEN WriteInt(dead^.id, 3) END;
    DISPOSE(dead)
  END;
  IF n <= 10 THEN WriteLn END;
  j := p^.id; DISPOSE(p);
  RETURN j
END Solve;
BEGIN
  WriteInt(Solve(7, 3), 0); WriteLn;
  WriteInt(Solve(10, 2), 0); WriteLn;
  FOR i := 1 TO 8 DO WriteInt(Solve(40 + i, 3), 4) END; WriteLn
END josephus.
