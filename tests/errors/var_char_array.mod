MODULE var_char_array;
(* expect: compile "type mismatch" *)
(* A CHAR variable given to a VAR ARRAY OF CHAR formal: a CHAR is a one-character string only
   as a value; the VAR formal was given the CHAR and HIGH of it was an internal error. *)
PROCEDURE P(VAR a: ARRAY OF CHAR);
BEGIN a[0] := 'z' END P;
VAR ch: CHAR;
BEGIN
  ch := 'a'; P(ch)
END var_char_array.
