MODULE for_designator;
(* expect: compile "syntax|unexpected|expected|FOR|':='" *)
TYPE Date = RECORD y, m: INTEGER END;
VAR dt: Date;
BEGIN
  FOR dt.m := 1 TO 12 DO dt.y := 0 END
END for_designator.
