MODULE assign_const;
(* expect: compile "constant" *)
CONST Limit = 10;
VAR i: INTEGER;
BEGIN
  i := Limit;
  Limit := 20
END assign_const.
