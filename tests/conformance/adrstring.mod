MODULE adrstring;
(* ADR of a string constant (gm2's stringaddr, stringaddr2): an ADDRESS, kept, passed and
   compared; reading it through a pointer is address arithmetic APRIL does not give. *)
FROM SYSTEM IMPORT ADDRESS, ADR;
FROM InOut IMPORT WriteString, WriteLn;
VAR
  a, b: ADDRESS;

PROCEDURE Keep(x: ADDRESS): ADDRESS;
BEGIN
  RETURN x
END Keep;

BEGIN
  a := ADR("hello world");
  b := Keep(a);
  IF a = b THEN WriteString('kept') END; WriteLn;
  IF b # NIL THEN WriteString('not NIL') END; WriteLn
END adrstring.
