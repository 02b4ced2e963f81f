MODULE sorting2;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
CONST N = 25;
VAR a, b: ARRAY [0..N-1] OF INTEGER; tmp: ARRAY [0..N-1] OF INTEGER; i, seed: INTEGER;
PROCEDURE Print(v: ARRAY OF INTEGER);
  VAR k: CARDINAL;
BEGIN
  FOR k := 0 TO HIGH(v) DO WriteInt(v[k], 4) END; WriteLn
END Print;
PROCEDURE Sift(VAR v: ARRAY OF INTEGER; lo, hi: INTEGER);
  VAR i, j, x: INTEGER;
BEGIN
  i := lo; j := 2 * i + 1; x := v[i];
  WHILE j <= hi DO
    IF (j < hi) AND (v[j] < v[j + 1]) THEN INC(j) END;
    IF x >= v[j] THEN j := hi + 1
    ELSE v[i] := v[j]; i := j; j := 2 * i + 1
    END
  END;
  v[i] := x
END Sift;
PROCEDURE HeapSort(VAR v: ARRAY OF INTEGER);
  VAR l, r, x: INTEGER;
BEGIN
  r := VAL(INTEGER, HIGH(v));
  FOR l := r DIV 2 TO 0 BY -1 DO Sift(v, l, r) END;
  WHILE r > 0 DO x := v[0]; v[0] := v[r]; v[r] := x; DEC(r); Sift(v, 0, r) END
END HeapSort;
PROCEDURE MergeSort(VAR v: ARRAY OF INTEGER; lo, hi: INTEGER);
  VAR mid, i, j, k: INTEGER;
BEGIN
  IF lo >= hi THEN RETURN END;
  mid := (lo + hi) DIV 2;
  MergeSort(v, lo, mid); MergeSort(v, mid + 1, hi);
  i := lo; j := mid + 1; k := lo;
  WHILE (i <= mid) OR (j <= hi) DO
    IF (j > hi) OR ((i <= mid) AND (v[i] <= v[j])) THEN tmp[k] := v[i]; INC(i)
    ELSE tmp[k] := v[j]; INC(j)
    END;
    INC(k)
  END;
  FOR k := lo TO hi DO v[k] := tmp[k] END
END MergeSort;
PROCEDURE BinSearch(VAR v: ARRAY OF INTEGER; x: INTEGER): INTEGER;
  VAR lo, hi, m: INTEGER;
BEGIN
  lo := 0; hi := VAL(INTEGER, HIGH(v));
  WHILE lo <= hi DO
    m := (lo + hi) DIV 2;
    IF v[m] = x THEN RETURN m ELSIF v[m] < x THEN lo := m + 1 ELSE hi := m - 1 END
  END;
  RETURN -1
END BinSearch;
BEGIN
  seed := 7;
  FOR i := 0 TO N - 1 DO seed := (seed * 75 + 74) MOD 65537; a[i] := seed MOD 1000 - 500 END;
  b := a;
  Print(a);
  HeapSort(a); Print(a);
  MergeSort(b, 0, N - 1); Print(b);
  WriteInt(BinSearch(a, a[17]), 0); WriteInt(BinSearch(a, 9999), 4); WriteInt(BinSearch(a, a[0]), 4); WriteLn
END sorting2.
