MODULE module_call;
(* expect: compile "is not a procedure" gm2=crash line=10 *)
(* A module called as a procedure (after gm2's errors/fail/testmodule.mod): gm2 12 stops with
   "confused by earlier errors" and no position; APRIL's check let it through, then compiling it
   was an internal error. *)
IMPORT Storage;
VAR x: INTEGER;
BEGIN
  x := 1;
  Storage(x)
END module_call.
