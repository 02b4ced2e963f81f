MODULE duplicate_case_label;
(* expect: compile "case|label" *)
VAR i: INTEGER;
BEGIN
  i := 3;
  CASE i OF
    1..5: i := 0
  | 4: i := 1
  END
END duplicate_case_label.
