MODULE recursion_depth;
(* expect: runtime "recursion|depth|stack" line=9 gm2=crash stdout="going deep\n" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
PROCEDURE Deep(n: INTEGER): INTEGER;
  VAR pad: ARRAY [0..99] OF INTEGER;
BEGIN
  pad[0] := n;
  IF n = 0 THEN RETURN 0 END;
  RETURN Deep(n - 1) + pad[0] MOD 2
END Deep;
BEGIN
  WriteString("going deep"); WriteLn;
  WriteInt(Deep(100000), 0); WriteLn
END recursion_depth.
