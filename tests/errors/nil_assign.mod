MODULE nil_assign;
(* expect: runtime "NIL" *)
FROM InOut IMPORT WriteString, WriteLn;
TYPE P = POINTER TO INTEGER;
VAR p: P;
BEGIN
  p := NIL;
  WriteString("storing"); WriteLn;
  p^ := 5
END nil_assign.
