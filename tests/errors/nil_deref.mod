MODULE nil_deref;
(* expect: runtime "NIL" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE List = POINTER TO Node;
     Node = RECORD v: INTEGER; next: List END;
VAR head, p: List; i: INTEGER;
BEGIN
  head := NIL;
  FOR i := 1 TO 3 DO NEW(p); p^.v := i; p^.next := head; head := p END;
  p := head;
  FOR i := 1 TO 4 DO
    WriteInt(p^.v, 2);
    p := p^.next
  END;
  WriteLn
END nil_deref.
