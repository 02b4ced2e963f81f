MODULE pointers2;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE
  IntPtr = POINTER TO INTEGER;
  PtrPtr = POINTER TO IntPtr;
  Item = RECORD name: ARRAY [0..7] OF CHAR; qty: INTEGER END;
  ItemPtr = POINTER TO Item;
  Shelf = RECORD items: ARRAY [1..3] OF ItemPtr; count: INTEGER END;
  Vec = ARRAY [1..3] OF INTEGER;
  VecPtr = POINTER TO Vec;
VAR p: IntPtr; pp: PtrPtr; s: Shelf; i, total: INTEGER; v1, v2: VecPtr; it: ItemPtr;
PROCEDURE NewItem(name: ARRAY OF CHAR; q: INTEGER): ItemPtr;
  VAR r: ItemPtr; k: CARDINAL;
BEGIN
  NEW(r);
  k := 0;
  WHILE (k <= HIGH(name)) AND (k < 7) AND (name[k] # 0C) DO r^.name[k] := name[k]; INC(k) END;
  r^.name[k] := 0C; r^.qty := q;
  RETURN r
END NewItem;
PROCEDURE Restock(x: ItemPtr; n: INTEGER); BEGIN INC(x^.qty, n) END Restock;  (* a value pointer still reaches the record *)
BEGIN
  NEW(p); p^ := 5; NEW(pp); pp^ := p; pp^^ := pp^^ * 3;
  WriteInt(p^, 0); WriteLn;
  s.count := 3;
  s.items[1] := NewItem("bolts", 100); s.items[2] := NewItem("nuts", 250); s.items[3] := NewItem("washers", 75);
  Restock(s.items[2], 50);
  total := 0;
  FOR i := 1 TO s.count DO
    WITH s.items[i]^ DO WriteString(name); WriteInt(qty, 5); WriteLn; total := total + qty END
  END;
  WriteInt(total, 0); WriteLn;
  it := s.items[1]; s.items[1] := s.items[3]; s.items[3] := it;
  WriteString(s.items[1]^.name); WriteString(" "); WriteString(s.items[3]^.name); WriteLn;
  NEW(v1); NEW(v2);
  FOR i := 1 TO 3 DO v1^[i] := i * 7 END;
  v2^ := v1^;                       (* copies the array, not the pointer *)
  v1^[2] := 0;
  WriteInt(v2^[2], 0); WriteInt(v1^[2], 3); WriteLn;
  IF (v1 # v2) AND (pp^ = p) THEN WriteString("pointer compare ok") END; WriteLn;
  FOR i := 1 TO 3 DO DISPOSE(s.items[i]) END;
  DISPOSE(v1); DISPOSE(v2); DISPOSE(pp); DISPOSE(p)
END pointers2.
