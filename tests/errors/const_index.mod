MODULE const_index;
(* expect: compile "range|index|bounds" *)
VAR a: ARRAY [1..5] OF INTEGER;
BEGIN
  a[5] := 1;
  a[6] := 1
END const_index.
