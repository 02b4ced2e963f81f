MODULE unterminated_string;
(* expect: compile "string" line=5 *)
FROM InOut IMPORT WriteString, WriteLn;
BEGIN
  WriteString("no closing quote);
  WriteLn
END unterminated_string.
