MODULE bad_token;
(* expect: compile "character|token|symbol" *)
VAR x: INTEGER;
BEGIN
  x := 3 ? 4
END bad_token.
