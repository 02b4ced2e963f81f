MODULE record_missing_end;
(* expect: compile "END|syntax|expected" gm2=warning *)
TYPE Point = RECORD x, y: INTEGER;
VAR p: Point;
BEGIN
  p.x := 1
END record_missing_end.
