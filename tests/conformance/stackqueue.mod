MODULE stackqueue;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, Write;
CONST Cap = 8;
TYPE
  Stack = RECORD items: ARRAY [1..Cap] OF CHAR; top: [0..Cap] END;
  Queue = RECORD items: ARRAY [0..Cap-1] OF INTEGER; head, count: INTEGER END;
VAR s: Stack; q: Queue; i: INTEGER; expr: ARRAY [0..31] OF CHAR;
PROCEDURE Push(VAR st: Stack; c: CHAR); BEGIN INC(st.top); st.items[st.top] := c END Push;
PROCEDURE Pop(VAR st: Stack): CHAR; BEGIN DEC(st.top); RETURN st.items[st.top + 1] END Pop;
PROCEDURE Balanced(e: ARRAY OF CHAR): BOOLEAN;
  VAR st: Stack; k: CARDINAL; c: CHAR;
BEGIN
  st.top := 0; k := 0;
  WHILE (k <= HIGH(e)) AND (e[k] # 0C) DO
    c := e[k];
    IF (c = "(") OR (c = "[") OR (c = "{") THEN Push(st, c)
    ELSIF (c = ")") OR (c = "]") OR (c = "}") THEN
      IF st.top = 0 THEN RETURN FALSE END;
      CASE Pop(st) OF
        "(": IF c # ")" THEN RETURN FALSE END
      | "[": IF c # "]" THEN RETURN FALSE END
      | "{": IF c # "}" THEN RETURN FALSE END
      END
    END;
    INC(k)
  END;
  RETURN st.top = 0
END Balanced;
PROCEDURE Enqueue(VAR qu: Queue; v: INTEGER);
BEGIN qu.items[(qu.head + qu.count) MOD Cap] := v; INC(qu.count) END Enqueue;
PROCEDURE Dequeue(VAR qu: Queue): INTEGER;
  VAR v: INTEGER;
BEGIN v := qu.items[qu.head]; qu.head := (qu.head + 1) MOD Cap; DEC(qu.count); RETURN v END Dequeue;
BEGIN
  s.top := 0;
  expr := "stack";
  FOR i := 0 TO 4 DO Push(s, expr[i]) END;
  WHILE s.top > 0 DO Write(Pop(s)) END; WriteLn;
  IF Balanced("(a[b]{c}(d))") THEN WriteString("balanced ") END;
  IF NOT Balanced("(a[b)]") THEN WriteString("unbalanced ") END;
  IF NOT Balanced("((") THEN WriteString("open ") END;
  IF NOT Balanced(")") THEN WriteString("close") END; WriteLn;
  q.head := 0; q.count := 0;
  FOR i := 1 TO 6 DO Enqueue(q, i * i) END;
  FOR i := 1 TO 4 DO WriteInt(Dequeue(q), 4) END;
  FOR i := 7 TO 11 DO Enqueue(q, i) END;
  WHILE q.count > 0 DO WriteInt(Dequeue(q), 4) END; WriteLn;
  WriteInt(q.head, 0); WriteLn
END stackqueue.
