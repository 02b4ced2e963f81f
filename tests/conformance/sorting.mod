MODULE sorting;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
CONST N = 20;
TYPE Vec = ARRAY [1..N] OF INTEGER;
VAR orig, a: Vec; i, seed: INTEGER;
PROCEDURE Print(VAR v: Vec);
  VAR k: INTEGER;
BEGIN
  FOR k := 1 TO N DO WriteInt(v[k], 4) END; WriteLn
END Print;
PROCEDURE Bubble(VAR v: Vec);
  VAR k, m, t: INTEGER; swapped: BOOLEAN;
BEGIN
  m := N;
  REPEAT
    swapped := FALSE;
    FOR k := 1 TO m - 1 DO
      IF v[k] > v[k + 1] THEN t := v[k]; v[k] := v[k + 1]; v[k + 1] := t; swapped := TRUE END
    END;
    DEC(m)
  UNTIL NOT swapped
END Bubble;
PROCEDURE Insertion(VAR v: Vec);
  VAR k, j, x: INTEGER;
BEGIN
  FOR k := 2 TO N DO
    x := v[k]; j := k - 1;
    WHILE (j >= 1) AND (v[j] > x) DO v[j + 1] := v[j]; DEC(j) END;
    v[j + 1] := x
  END
END Insertion;
PROCEDURE Selection(VAR v: ARRAY OF INTEGER);
  VAR k, j, min, t: CARDINAL; tmp: INTEGER;
BEGIN
  FOR k := 0 TO HIGH(v) - 1 DO
    min := k;
    FOR j := k + 1 TO HIGH(v) DO IF v[j] < v[min] THEN min := j END END;
    tmp := v[k]; v[k] := v[min]; v[min] := tmp
  END
END Selection;
PROCEDURE QuickSort(VAR v: Vec; lo, hi: INTEGER);
  VAR l, r, pivot, t: INTEGER;
BEGIN
  l := lo; r := hi; pivot := v[(lo + hi) DIV 2];
  REPEAT
    WHILE v[l] < pivot DO INC(l) END;
    WHILE pivot < v[r] DO DEC(r) END;
    IF l <= r THEN t := v[l]; v[l] := v[r]; v[r] := t; INC(l); DEC(r) END
  UNTIL l > r;
  IF lo < r THEN QuickSort(v, lo, r) END;
  IF l < hi THEN QuickSort(v, l, hi) END
END QuickSort;
PROCEDURE Sorted(VAR v: Vec): BOOLEAN;
  VAR k: INTEGER;
BEGIN
  FOR k := 1 TO N - 1 DO IF v[k] > v[k + 1] THEN RETURN FALSE END END;
  RETURN TRUE
END Sorted;
BEGIN
  seed := 12345;
  FOR i := 1 TO N DO seed := (seed * 1103 + 12345) MOD 32768; orig[i] := seed MOD 200 - 100 END;
  Print(orig);
  a := orig; Bubble(a); Print(a);
  a := orig; Insertion(a); Print(a);
  a := orig; Selection(a); Print(a);
  a := orig; QuickSort(a, 1, N); Print(a);
  IF Sorted(a) AND NOT Sorted(orig) THEN WriteString("ok") END; WriteLn
END sorting.
