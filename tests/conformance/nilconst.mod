MODULE nilconst;
(* A type transfer of NIL is NIL of that type (gm2's badpointer): P(NIL) in an expression, a
   constant declared as P(NIL), and a dereference of it that compiles (the procedure that would
   dereference it is never called). gm2 12 cannot assign such a constant to a variable. *)
FROM InOut IMPORT WriteString, WriteLn;
TYPE
  P = POINTER TO CARDINAL;
  Q = POINTER TO RECORD a: INTEGER END;
CONST
  bar = P(NIL);
VAR
  p: P; q: Q; c: CARDINAL;

PROCEDURE Never;
BEGIN
  bar^ := c
END Never;

BEGIN
  p := P(NIL); q := Q(NIL);
  IF p = P(NIL) THEN WriteString('p is NIL') END; WriteLn;
  IF (q = NIL) AND (Q(NIL) = q) THEN WriteString('q is NIL') END; WriteLn;
  c := 0;
  IF c > 0 THEN Never END
END nilconst.
