MODULE bytevar;
(* A BYTE or CHAR variable given to a VAR ARRAY OF BYTE formal (gm2's aochar): an array of that
   one byte, read and written through; an array of BYTE as before. *)
FROM SYSTEM IMPORT BYTE;
FROM InOut IMPORT Write, WriteCard, WriteLn;
PROCEDURE Bump(VAR a: ARRAY OF BYTE);
VAR i: CARDINAL;
BEGIN
  FOR i := 0 TO HIGH(a) DO a[i] := BYTE(CHR(ORD(CHAR(a[i])) + 1)) END;
  WriteCard(HIGH(a), 0); WriteLn
END Bump;
VAR b: BYTE; ch: CHAR; arr: ARRAY [0..2] OF BYTE;
BEGIN
  b := BYTE(65); Bump(b); WriteCard(ORD(CHAR(b)), 0); WriteLn;
  ch := 'a'; Bump(ch); Write(ch); WriteLn;
  arr[0] := BYTE(1); arr[1] := BYTE(2); arr[2] := BYTE(3); Bump(arr);
  WriteCard(ORD(CHAR(arr[2])), 0); WriteLn
END bytevar.
