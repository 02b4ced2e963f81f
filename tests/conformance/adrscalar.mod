MODULE adrscalar;
(* ADR of any variable (gm2's bitset, charset, arrayrecord take it of a scalar): of a CARDINAL,
   a record field, an array element, a CHAR, a VAR parameter and a local, read and written through
   a pointer of its type; two ADRs of one variable are equal. *)
FROM SYSTEM IMPORT ADR, ADDRESS;
FROM InOut IMPORT WriteString, WriteInt, WriteCard, Write, WriteLn;
TYPE R = RECORD a, b: CARDINAL END;
VAR c: CARDINAL; i: INTEGER; ch: CHAR; r: R; arr: ARRAY [0..3] OF INTEGER;
  pc, pc2: POINTER TO CARDINAL; pi: POINTER TO INTEGER; pch: POINTER TO CHAR; a: ADDRESS;
PROCEDURE Set(VAR v: INTEGER; p: ADDRESS);
VAR q: POINTER TO INTEGER;
BEGIN q := p; q^ := v * 2; v := 1 END Set;
PROCEDURE Local(): INTEGER;
VAR x: INTEGER; px: POINTER TO INTEGER;
BEGIN x := 5; px := ADR(x); px^ := px^ + 1; RETURN x END Local;
BEGIN
  c := 7; pc := ADR(c); pc^ := pc^ + 3; WriteCard(c, 0); WriteLn;
  pc2 := ADR(c); IF pc = pc2 THEN WriteString('same') END; WriteLn;
  pc := ADR(r.b); pc^ := 42; WriteCard(r.b, 0); WriteLn;
  pi := ADR(arr[2]); pi^ := -9; WriteInt(arr[2], 0); WriteLn;
  ch := 'a'; pch := ADR(ch); pch^ := 'z'; Write(ch); WriteLn;
  i := 21; Set(i, ADR(i)); WriteInt(i, 0); WriteLn;
  WriteInt(Local(), 0); WriteLn;
  a := ADR(c); IF a = ADR(c) THEN WriteString('addr same') END; WriteLn
END adrscalar.
