MODULE queens;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
CONST N = 8;
VAR col: ARRAY [1..N] OF BOOLEAN;
    up: ARRAY [2..2*N] OF BOOLEAN;        (* row + column *)
    down: ARRAY [-N+1..N-1] OF BOOLEAN;   (* row - column *)
    pos: ARRAY [1..N] OF INTEGER;
    solutions, i: INTEGER;
PROCEDURE Print;
  VAR r: INTEGER;
BEGIN
  FOR r := 1 TO N DO WriteInt(pos[r], 2) END; WriteLn
END Print;
PROCEDURE Try(row: INTEGER);
  VAR c: INTEGER;
BEGIN
  FOR c := 1 TO N DO
    IF col[c] AND up[row + c] AND down[row - c] THEN
      pos[row] := c; col[c] := FALSE; up[row + c] := FALSE; down[row - c] := FALSE;
      IF row = N THEN
        INC(solutions);
        IF solutions <= 4 THEN Print END
      ELSE Try(row + 1)
      END;
      col[c] := TRUE; up[row + c] := TRUE; down[row - c] := TRUE
    END
  END
END Try;
BEGIN
  FOR i := 1 TO N DO col[i] := TRUE END;
  FOR i := 2 TO 2 * N DO up[i] := TRUE END;
  FOR i := -N + 1 TO N - 1 DO down[i] := TRUE END;
  solutions := 0;
  Try(1);
  WriteString("solutions: "); WriteInt(solutions, 0); WriteLn
END queens.
