MODULE stray_comment_close;
(* expect: compile "syntax|unexpected|expected|comment" *)
VAR x: INTEGER;
BEGIN
  x := 1; *)
  x := 2
END stray_comment_close.
