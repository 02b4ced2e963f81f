MODULE byteconst;
(* A type transfer or VAL of a whole-number constant to BYTE or WORD (gm2's testcse35: BYTE(0)
   was "cannot convert"): the constant's low bits. *)
FROM SYSTEM IMPORT BYTE, WORD;
FROM InOut IMPORT WriteCard, WriteInt, WriteLn;
VAR b: BYTE; w: WORD;
BEGIN
  b := BYTE(65); WriteCard(ORD(CHAR(b)), 0); WriteLn;
  b := VAL(BYTE, 7); WriteCard(ORD(CHAR(b)), 0); WriteLn;
  w := WORD(100000); WriteCard(CARDINAL(w), 0); WriteLn;
  w := WORD(-2); WriteInt(INTEGER(w), 0); WriteLn
END byteconst.
