MODULE unclosed_comment;
(* expect: compile "comment" line=6 gm2=misplaced *)
FROM InOut IMPORT WriteString, WriteLn;
BEGIN
  WriteString("before"); WriteLn;
  (* this comment (* is nested *) but never closed
  WriteString("after"); WriteLn
END unclosed_comment.
