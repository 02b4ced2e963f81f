MODULE halting;
(* gm2: halts *)  (* gm2 12 ends HALT with abort(); the output before it is the reference *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
VAR i: INTEGER;
PROCEDURE Check(n: INTEGER);
BEGIN
  IF n = 3 THEN WriteString("halting in a procedure"); WriteLn; HALT END;
  WriteInt(n, 0); WriteLn
END Check;
BEGIN
  FOR i := 1 TO 10 DO Check(i) END;
  WriteString("not printed"); WriteLn
END halting.
