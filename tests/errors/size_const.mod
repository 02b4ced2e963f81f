MODULE size_const;
(* expect: compile "SIZE needs a type or a variable" gm2=crash line=7 *)
(* SIZE of a constant (after gm2's errors/fail/testsize.mod; gm2 12 crashes on it) *)
FROM SYSTEM IMPORT SIZE;
VAR c: CARDINAL;
BEGIN
  c := SIZE(1)
END size_const.
