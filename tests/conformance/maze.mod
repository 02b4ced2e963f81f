MODULE maze;
(* Breadth-first search on a grid: array queue, records, CHAR maps. *)
FROM InOut IMPORT Write, WriteString, WriteLn, WriteInt;
CONST W = 12; H = 7;
TYPE Cell = RECORD r, c: INTEGER END;
VAR map: ARRAY [0..H-1] OF ARRAY [0..W-1] OF CHAR;
    dist: ARRAY [0..H-1], [0..W-1] OF INTEGER;
    queue: ARRAY [0..W*H-1] OF Cell; head, tail, r, c, k, nr, nc: INTEGER;
    dr, dc: ARRAY [0..3] OF INTEGER; cur: Cell;
PROCEDURE Row(i: INTEGER; s: ARRAY OF CHAR);
  VAR j: INTEGER;
BEGIN
  FOR j := 0 TO W - 1 DO map[i][j] := s[j] END
END Row;
BEGIN
  Row(0, "############");
  Row(1, "#S..#......#");
  Row(2, "#.#.#.####.#");
  Row(3, "#.#...#..#.#");
  Row(4, "#.####.#.#.#");
  Row(5, "#......#..E#");
  Row(6, "############");
  dr[0] := -1; dc[0] := 0; dr[1] := 1; dc[1] := 0; dr[2] := 0; dc[2] := -1; dr[3] := 0; dc[3] := 1;
  FOR r := 0 TO H - 1 DO FOR c := 0 TO W - 1 DO dist[r, c] := -1 END END;
  head := 0; tail := 0;
  queue[tail].r := 1; queue[tail].c := 1; INC(tail); dist[1, 1] := 0;
  WHILE head < tail DO
    cur := queue[head]; INC(head);
    FOR k := 0 TO 3 DO
      nr := cur.r + dr[k]; nc := cur.c + dc[k];
      IF (map[nr][nc] # "#") AND (dist[nr, nc] < 0) THEN
        dist[nr, nc] := dist[cur.r, cur.c] + 1;
        queue[tail].r := nr; queue[tail].c := nc; INC(tail)
      END
    END
  END;
  WriteString("distance to E: "); WriteInt(dist[5, 10], 0); WriteLn;
  WriteString("cells reached: "); WriteInt(tail, 0); WriteLn;
  FOR r := 0 TO H - 1 DO
    FOR c := 0 TO W - 1 DO
      IF map[r][c] = "#" THEN Write("#")
      ELSIF dist[r, c] < 0 THEN Write("?")
      ELSE Write(CHR(ORD("0") + VAL(CARDINAL, dist[r, c] MOD 10)))
      END
    END;
    WriteLn
  END
END maze.
