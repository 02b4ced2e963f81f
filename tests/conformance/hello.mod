MODULE hello;
FROM InOut IMPORT WriteString, WriteLn;
BEGIN
  WriteString("Hello, world!"); WriteLn;
  WriteString('Single quotes work too.'); WriteLn
END hello.
