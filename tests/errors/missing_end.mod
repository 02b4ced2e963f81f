MODULE missing_end;
(* expect: compile "END" gm2=warning *)
FROM InOut IMPORT WriteInt, WriteLn;
VAR i: INTEGER;
BEGIN
  FOR i := 1 TO 3 DO
    WriteInt(i, 0); WriteLn;
END missing_end.
