MODULE trees;
FROM InOut IMPORT WriteString, WriteLn, WriteInt;
FROM Storage IMPORT ALLOCATE, DEALLOCATE;
TYPE
  Tree = POINTER TO TreeNode;
  TreeNode = RECORD key, count: INTEGER; left, right: Tree END;
VAR root: Tree; i, seed: INTEGER;
PROCEDURE Insert(VAR t: Tree; k: INTEGER);
BEGIN
  IF t = NIL THEN
    NEW(t); t^.key := k; t^.count := 1; t^.left := NIL; t^.right := NIL
  ELSIF k < t^.key THEN Insert(t^.left, k)
  ELSIF k > t^.key THEN Insert(t^.right, k)
  ELSE INC(t^.count)
  END
END Insert;
PROCEDURE InOrder(t: Tree);
BEGIN
  IF t # NIL THEN
    InOrder(t^.left);
    WriteInt(t^.key, 3);
    IF t^.count > 1 THEN WriteString("x"); WriteInt(t^.count, 0) END;
    InOrder(t^.right)
  END
END InOrder;
PROCEDURE Height(t: Tree): INTEGER;
  VAR l, r: INTEGER;
BEGIN
  IF t = NIL THEN RETURN 0 END;
  l := Height(t^.left); r := Height(t^.right);
  IF l > r THEN RETURN l + 1 ELSE RETURN r + 1 END
END Height;
PROCEDURE Size(t: Tree): INTEGER;
BEGIN
  IF t = NIL THEN RETURN 0 ELSE RETURN Size(t^.left) + 1 + Size(t^.right) END
END Size;
PROCEDURE Find(t: Tree; k: INTEGER): BOOLEAN;
BEGIN
  WHILE (t # NIL) AND (t^.key # k) DO
    IF k < t^.key THEN t := t^.left ELSE t := t^.right END
  END;
  RETURN t # NIL
END Find;
PROCEDURE Free(VAR t: Tree);
BEGIN
  IF t # NIL THEN Free(t^.left); Free(t^.right); DISPOSE(t) END
END Free;
BEGIN
  root := NIL; seed := 17;
  FOR i := 1 TO 30 DO
    seed := (seed * 37 + 11) MOD 101;
    Insert(root, seed MOD 40)
  END;
  InOrder(root); WriteLn;
  WriteInt(Size(root), 0); WriteInt(Height(root), 3); WriteLn;
  FOR i := 0 TO 9 DO IF Find(root, i) THEN WriteInt(i, 2) END END; WriteLn;
  Free(root);
  IF root = NIL THEN WriteString("freed") END; WriteLn
END trees.
