MODULE unknown_field;
(* expect: compile "field" *)
TYPE Point = RECORD x, y: INTEGER END;
VAR p: Point;
BEGIN
  p.x := 1;
  p.z := 2
END unknown_field.
