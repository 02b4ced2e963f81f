MODULE case_no_label;
(* expect: runtime "CASE" *)
FROM InOut IMPORT WriteString, WriteLn;
VAR i: INTEGER;
BEGIN
  FOR i := 1 TO 4 DO
    CASE i OF 1: WriteString("one") | 2: WriteString("two") | 3: WriteString("three") END;
    WriteLn
  END
END case_no_label.
