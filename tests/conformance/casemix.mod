MODULE casemix;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
TYPE Token = (Num, Plus, Minus, Star, LParen, RParen, End, Bad);
VAR src: ARRAY [0..31] OF CHAR; pos, i, n: INTEGER; tok: Token; val: INTEGER;
PROCEDURE Next;
  VAR c: CHAR;
BEGIN
  WHILE src[pos] = " " DO INC(pos) END;
  c := src[pos];
  CASE c OF
    "0".."9":
      tok := Num; val := 0;
      WHILE (src[pos] >= "0") AND (src[pos] <= "9") DO
        val := val * 10 + VAL(INTEGER, ORD(src[pos]) - ORD("0")); INC(pos)
      END
  | "+": tok := Plus; INC(pos)
  | "-": tok := Minus; INC(pos)
  | "*": tok := Star; INC(pos)
  | "(": tok := LParen; INC(pos)
  | ")": tok := RParen; INC(pos)
  | 0C: tok := End
  ELSE tok := Bad; INC(pos)
  END
END Next;
PROCEDURE Factor(): INTEGER;
  VAR v: INTEGER;
BEGIN
  CASE tok OF
    Num: v := val; Next
  | LParen: Next; v := Expr(); IF tok = RParen THEN Next END
  | Minus: Next; v := -Factor()
  ELSE v := 0; Next
  END;
  RETURN v
END Factor;
PROCEDURE Term(): INTEGER;
  VAR v: INTEGER;
BEGIN
  v := Factor();
  WHILE tok = Star DO Next; v := v * Factor() END;
  RETURN v
END Term;
PROCEDURE Expr(): INTEGER;
  VAR v: INTEGER;
BEGIN
  v := Term();
  LOOP
    CASE tok OF
      Plus: Next; v := v + Term()
    | Minus: Next; v := v - Term()
    ELSE EXIT
    END
  END;
  RETURN v
END Expr;
PROCEDURE Calc(text: ARRAY OF CHAR);
  VAR k: CARDINAL;
BEGIN
  k := 0;
  WHILE (k <= HIGH(text)) AND (text[k] # 0C) DO src[k] := text[k]; INC(k) END;
  src[k] := 0C; pos := 0; Next;
  WriteString(text); WriteString(" = "); WriteInt(Expr(), 0); WriteLn
END Calc;
BEGIN
  Calc("1 + 2 * 3");
  Calc("(1 + 2) * 3");
  Calc("10 - 4 - 3");
  Calc("2 * (3 + 4) * 5 - -6");
  Calc("((((7))))");
  Calc("100 * 100 * 100 - 1");
  n := 0;
  FOR i := 0 TO 20 DO
    CASE i MOD 6 OF
      0, 5: INC(n)
    | 1..2: INC(n, 10)
    | 3: CASE i DIV 6 OF 0: INC(n, 100) | 1: INC(n, 1000) ELSE INC(n, 10000) END
    ELSE
    END
  END;
  WriteInt(n, 0); WriteLn
END casemix.
