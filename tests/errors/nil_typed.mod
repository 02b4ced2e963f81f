MODULE nil_typed;
(* expect: compile "type mismatch" *)
TYPE P = POINTER TO CARDINAL; Q = POINTER TO CHAR;
VAR q: Q;
BEGIN
  q := NIL;
  q := P(NIL)
END nil_typed.
