MODULE subrange_param;
(* expect: runtime "range|bounds" *)
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
TYPE Percent = [0..100];
VAR k: INTEGER;
PROCEDURE Show(p: Percent); BEGIN WriteInt(p, 4) END Show;
BEGIN
  k := 100; Show(k); WriteLn;
  k := 101; Show(k); WriteLn
END subrange_param.
