MODULE undeclared_type;
(* expect: compile "undeclared|not declared" *)
VAR x: Integer;
BEGIN
  x := 1
END undeclared_type.
