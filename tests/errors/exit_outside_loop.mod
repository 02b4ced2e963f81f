MODULE exit_outside_loop;
(* expect: compile "EXIT" *)
VAR i: INTEGER;
BEGIN
  i := 0;
  WHILE i < 10 DO INC(i) END;
  EXIT; i := 0
END exit_outside_loop.
