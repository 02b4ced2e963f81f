MODULE type_mismatch_array;
(* expect: compile "type|incompatible|assign" *)
VAR short: ARRAY [0..4] OF CHAR; long: ARRAY [0..9] OF CHAR;
BEGIN
  short := "abc";
  long := short
END type_mismatch_array.
