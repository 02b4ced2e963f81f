MODULE knights;
(* Backtracking: a knight's tour of a 5x5 board from a corner (Wirth, Algorithms + Data Structures). *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
CONST N = 5;
VAR board: ARRAY [1..N], [1..N] OF INTEGER; dx, dy: ARRAY [1..8] OF INTEGER;
    i, j, tries: INTEGER; ok: BOOLEAN;
PROCEDURE Try(step, x, y: INTEGER; VAR done: BOOLEAN);
  VAR k, u, v: INTEGER;
BEGIN
  k := 0; done := FALSE;
  REPEAT
    INC(k); INC(tries);
    u := x + dx[k]; v := y + dy[k];
    IF (u >= 1) AND (u <= N) AND (v >= 1) AND (v <= N) THEN
      IF board[u, v] = 0 THEN
        board[u, v] := step;
        IF step < N * N THEN
          Try(step + 1, u, v, done);
          IF NOT done THEN board[u, v] := 0 END
        ELSE done := TRUE
        END
      END
    END
  UNTIL done OR (k = 8)
END Try;
BEGIN
  dx[1] := 2; dy[1] := 1; dx[2] := 1; dy[2] := 2; dx[3] := -1; dy[3] := 2; dx[4] := -2; dy[4] := 1;
  dx[5] := -2; dy[5] := -1; dx[6] := -1; dy[6] := -2; dx[7] := 1; dy[7] := -2; dx[8] := 2; dy[8] := -1;
  FOR i := 1 TO N DO FOR j := 1 TO N DO board[i, j] := 0 END END;
  board[1, 1] := 1; tries := 0;
  Try(2, 1, 1, ok);
  IF ok THEN
    FOR i := 1 TO N DO FOR j := 1 TO N DO WriteInt(board[i, j], 4) END; WriteLn END
  ELSE WriteString("no tour") ; WriteLn
  END;
  WriteInt(tries, 0); WriteLn
END knights.
