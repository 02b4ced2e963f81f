MODULE localforward;
(* A local module may import from a local module declared after it in the same block (gm2's
   innermods4): the later module is declared first, its body still runs in declaration order. *)
FROM InOut IMPORT WriteString, WriteInt, WriteLn;

MODULE b;
  IMPORT WriteString, WriteInt, WriteLn;
  FROM a IMPORT x, Twice;
  EXPORT y;
  PROCEDURE y(): INTEGER;
  BEGIN
    RETURN Twice(x)
  END y;
BEGIN
  WriteString('b starts'); WriteLn
END b;

MODULE a;
  IMPORT WriteString, WriteLn;
  EXPORT x, Twice;
  VAR x: INTEGER;
  PROCEDURE Twice(n: INTEGER): INTEGER;
  BEGIN
    RETURN 2 * n
  END Twice;
BEGIN
  x := 21; WriteString('a starts'); WriteLn
END a;

BEGIN
  WriteInt(y(), 0); WriteLn
END localforward.
