MODULE life;
FROM InOut IMPORT Write, WriteLn, WriteString, WriteInt;
CONST W = 10; H = 8;
TYPE Grid = ARRAY [0..H+1], [0..W+1] OF BOOLEAN;
VAR g, next: Grid; gen, r, c: INTEGER;
PROCEDURE Neighbours(VAR x: Grid; row, col: INTEGER): INTEGER;
  VAR dr, dc, n: INTEGER;
BEGIN
  n := 0;
  FOR dr := -1 TO 1 DO FOR dc := -1 TO 1 DO
    IF ((dr # 0) OR (dc # 0)) AND x[row + dr, col + dc] THEN INC(n) END
  END END;
  RETURN n
END Neighbours;
PROCEDURE Show(VAR x: Grid);
  VAR i, j: INTEGER;
BEGIN
  FOR i := 1 TO H DO
    FOR j := 1 TO W DO IF x[i, j] THEN Write("#") ELSE Write(".") END END; WriteLn
  END
END Show;
BEGIN
  FOR r := 0 TO H + 1 DO FOR c := 0 TO W + 1 DO g[r, c] := FALSE END END;
  next := g;
  g[1, 2] := TRUE; g[2, 3] := TRUE; g[3, 1] := TRUE; g[3, 2] := TRUE; g[3, 3] := TRUE;  (* glider *)
  g[6, 7] := TRUE; g[6, 8] := TRUE; g[6, 9] := TRUE;                                   (* blinker *)
  FOR gen := 0 TO 4 DO
    WriteString("generation "); WriteInt(gen, 0); WriteLn; Show(g);
    FOR r := 1 TO H DO FOR c := 1 TO W DO
      CASE Neighbours(g, r, c) OF
        2: next[r, c] := g[r, c]
      | 3: next[r, c] := TRUE
      ELSE next[r, c] := FALSE
      END
    END END;
    g := next
  END
END life.
