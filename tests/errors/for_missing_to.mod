MODULE for_missing_to;
(* expect: compile "TO" *)
VAR i, s: INTEGER;
BEGIN
  s := 0;
  FOR i := 1, 10 DO s := s + i END
END for_missing_to.
