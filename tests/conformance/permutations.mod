MODULE permutations;
(* Each activation has its own local array: value parameters and locals are copied. *)
FROM InOut IMPORT Write, WriteString, WriteLn, WriteInt;
CONST N = 4;
TYPE Perm = ARRAY [1..N] OF CHAR;
VAR count: INTEGER; start: Perm;
PROCEDURE Show(p: Perm); VAR k: INTEGER; BEGIN FOR k := 1 TO N DO Write(p[k]) END; Write(" ") END Show;
PROCEDURE Permute(p: Perm; k: INTEGER);
  VAR i: INTEGER; t: CHAR; q: Perm;
BEGIN
  IF k = N THEN
    INC(count); Show(p); IF count MOD 8 = 0 THEN WriteLn END
  ELSE
    FOR i := k TO N DO
      q := p;                              (* a fresh copy for each choice *)
      t := q[k]; q[k] := q[i]; q[i] := t;
      Permute(q, k + 1)
    END
  END;
  p[1] := "#"                              (* changes only this activation's copy *)
END Permute;
BEGIN
  start[1] := "a"; start[2] := "b"; start[3] := "c"; start[4] := "d";
  count := 0;
  Permute(start, 1);
  WriteInt(count, 0); WriteString(" permutations of "); Show(start); WriteLn
END permutations.
