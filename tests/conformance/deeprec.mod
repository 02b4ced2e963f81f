MODULE deeprec;
(* Legitimate deep recursion (5000 levels) must work: the depth limit is for runaway programs. *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE List = POINTER TO Node;
     Node = RECORD v: INTEGER; next: List END;
VAR l: List; i: INTEGER;
PROCEDURE SumTo(n: INTEGER): INTEGER;
BEGIN
  IF n = 0 THEN RETURN 0 ELSE RETURN n + SumTo(n - 1) END
END SumTo;
PROCEDURE Build(n: INTEGER): List;
  VAR c: List;
BEGIN
  IF n = 0 THEN RETURN NIL END;
  NEW(c); c^.v := n; c^.next := Build(n - 1); RETURN c
END Build;
PROCEDURE Count(x: List): INTEGER;
BEGIN
  IF x = NIL THEN RETURN 0 ELSE RETURN 1 + Count(x^.next) END
END Count;
PROCEDURE Depth(n: INTEGER; VAR max: INTEGER);
BEGIN
  IF n > max THEN max := n END;
  IF n < 3000 THEN Depth(n + 1, max) END
END Depth;
BEGIN
  WriteInt(SumTo(5000), 0); WriteLn;
  l := Build(4000); WriteInt(Count(l), 0); WriteInt(l^.v, 6); WriteLn;
  i := 0; Depth(1, i); WriteInt(i, 0); WriteLn
END deeprec.
