MODULE unterminated_char;
(* expect: compile "string" line=5 *)
FROM InOut IMPORT Write, WriteLn;
BEGIN
  Write('x); WriteLn
END unterminated_char.
