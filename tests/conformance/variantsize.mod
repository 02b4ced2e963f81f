MODULE variantsize;
(* SIZE and TSIZE of records with variant parts, as gm2 lays them out on x86-64: a variant part
   is a C union of its arms (ELSE the last), each arm a struct of its fields, nested parts too;
   a named tag is a field before the union, an unnamed one takes no room. A record with one arm
   written, passed to ARRAY OF BYTE, gives that arm's bytes. *)
FROM InOut IMPORT WriteString, WriteCard, WriteLn;
FROM SYSTEM IMPORT TSIZE, BYTE;
TYPE
  Color = (red, green, blue);
  Tagged = RECORD CASE b: BOOLEAN OF TRUE: c: CARDINAL | FALSE: d: INTEGER END END;
  Untagged = RECORD CASE : BOOLEAN OF TRUE: c: CARDINAL | FALSE: d: INTEGER END END;
  WithElse = RECORD x: CHAR; CASE k: Color OF red: r: REAL | green: g: CHAR ELSE e: LONGINT END END;
  Nested = RECORD
    CASE k: CARDINAL OF
      0: a, b, c: CHAR
    | 1: n: INTEGER; CASE m: BOOLEAN OF TRUE: p: REAL | FALSE: q: CHAR END
    END;
    y: CHAR
  END;
  Strings = RECORD CASE : Color OF red: r: CHAR | green, blue: s: ARRAY [0..9] OF CHAR END END;
  Chars = RECORD c: CHAR; CASE : BOOLEAN OF TRUE: d: CHAR | FALSE: e: CHAR END; f: CHAR END;
  Long = RECORD CASE t: CHAR OF 'a': x: LONGREAL | 'b': y: CHAR ELSE END; z: CHAR END;
  Arms = RECORD CASE b: BOOLEAN OF TRUE: c: CHAR; d: REAL | FALSE: e, f: CHAR; g: INTEGER END END;
  Empty = RECORD CASE b: BOOLEAN OF TRUE: | FALSE: END END;
  Two = RECORD
    CASE b: BOOLEAN OF TRUE: x: CHAR | FALSE: y: CHAR END;
    CASE c: BOOLEAN OF TRUE: z: REAL END
  END;
  Padded = RECORD CASE : BOOLEAN OF TRUE: x: CHAR | FALSE: y: CHAR; i: INTEGER END; z: CHAR END;
  Row = ARRAY [0..2] OF WithElse;
VAR
  t: Tagged; w: Untagged; n: Nested;

PROCEDURE Show(name: ARRAY OF CHAR; size: CARDINAL);
BEGIN
  WriteString(name); WriteString(' '); WriteCard(size, 0); WriteLn
END Show;

PROCEDURE Bytes(b: ARRAY OF BYTE);
VAR i: CARDINAL;
BEGIN
  FOR i := 0 TO HIGH(b) DO WriteCard(ORD(CHAR(b[i])), 4) END;
  WriteLn
END Bytes;

BEGIN
  Show('Tagged', TSIZE(Tagged)); Show('Untagged', TSIZE(Untagged));
  Show('WithElse', TSIZE(WithElse)); Show('Nested', TSIZE(Nested));
  Show('Strings', TSIZE(Strings)); Show('Chars', TSIZE(Chars)); Show('Long', TSIZE(Long));
  Show('Arms', TSIZE(Arms)); Show('Empty', TSIZE(Empty)); Show('Two', TSIZE(Two));
  Show('Padded', TSIZE(Padded)); Show('Row', TSIZE(Row));
  Show('t', SIZE(t)); Show('n', SIZE(n));
  t.b := TRUE; t.c := 258; Bytes(t);
  w.d := -2; Bytes(w);
  n.k := 1; n.n := 7; n.m := FALSE; n.q := 'A'; n.y := 'z'; Bytes(n)
END variantsize.
