MODULE withstmt;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE
  Inner = RECORD a, b: INTEGER END;
  Outer = RECORD x: INTEGER; in: Inner; list: ARRAY [1..3] OF Inner END;
  Ptr = POINTER TO Outer;
VAR o: Outer; arr: ARRAY [1..2] OF Outer; p: Ptr; i, x: INTEGER;
BEGIN
  x := 1000;                  (* a global named like a field: inside WITH the field wins *)
  WITH o DO
    x := 1; in.a := 2; in.b := 3;
    WITH in DO a := a * 10; b := b + x END;
    FOR i := 1 TO 3 DO
      WITH list[i] DO a := i; b := i * i END
    END
  END;
  WriteInt(x, 0); WriteInt(o.x, 3); WriteInt(o.in.a, 3); WriteInt(o.in.b, 3); WriteLn;
  FOR i := 1 TO 3 DO WriteInt(o.list[i].a, 3); WriteInt(o.list[i].b, 3) END; WriteLn;
  FOR i := 1 TO 2 DO
    WITH arr[i] DO x := i * 100; in.a := x + 1; in.b := x + 2 END
  END;
  WriteInt(arr[1].in.a, 0); WriteInt(arr[2].in.b, 4); WriteLn;
  NEW(p);
  WITH p^ DO x := 7; in.a := 8; in.b := 9; list[1].a := 10 END;
  WITH p^.in DO WriteInt(a + b, 0) END;
  WriteInt(p^.x, 3); WriteInt(p^.list[1].a, 3); WriteLn;
  DISPOSE(p);
  WITH o DO WITH in DO WriteInt(x + a + b, 0) END END; WriteLn
END withstmt.
