MODULE unknown_module;
(* expect: compile "NoSuchModule" line=3 gm2=misplaced *)
FROM NoSuchModule IMPORT Something;
BEGIN
  Something
END unknown_module.
