MODULE end_name_proc;
(* expect: compile "Calculate|Compute" line=6 *)
PROCEDURE Compute(x: INTEGER): INTEGER;
BEGIN
  RETURN x * 2
END Calculate;
BEGIN
END end_name_proc.
