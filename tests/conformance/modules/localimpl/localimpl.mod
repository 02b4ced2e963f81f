MODULE localimpl;
(* A procedure of a definition module implemented by a local module of its implementation
   that exports it (gm2's innermods5). *)
FROM InOut IMPORT WriteInt, WriteLn;
FROM Counter IMPORT Next, Reset;
BEGIN
  WriteInt(Next(), 0); WriteInt(Next(), 3); WriteLn;
  Reset; WriteInt(Next(), 0); WriteLn
END localimpl.
