MODULE unbalanced_paren;
(* expect: compile "')'" gm2=warning *)
VAR x: INTEGER;
BEGIN
  x := (1 + 2 * (3 - 1);
  x := x + 1
END unbalanced_paren.
