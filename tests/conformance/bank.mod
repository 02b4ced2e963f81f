MODULE bank;
FROM InOut IMPORT WriteString, WriteLn, WriteInt, WriteCard;
FROM RealInOut IMPORT WriteReal;
CONST MaxAccounts = 5;
TYPE
  Kind = (Checking, Savings);
  Money = INTEGER;   (* cents *)
  Account = RECORD
    id: CARDINAL;
    owner: ARRAY [0..19] OF CHAR;
    kind: Kind;
    balance: Money;
    history: ARRAY [1..10] OF Money;
    nhist: INTEGER
  END;
  Bank = RECORD accounts: ARRAY [1..MaxAccounts] OF Account; count: INTEGER END;
VAR b: Bank; ok: BOOLEAN; i: INTEGER;
PROCEDURE Open(VAR bk: Bank; name: ARRAY OF CHAR; k: Kind; initial: Money);
  VAR j: CARDINAL;
BEGIN
  INC(bk.count);
  WITH bk.accounts[bk.count] DO
    id := 1000 + VAL(CARDINAL, bk.count);
    j := 0;
    WHILE (j <= HIGH(name)) AND (j < 19) AND (name[j] # 0C) DO owner[j] := name[j]; INC(j) END;
    owner[j] := 0C;
    kind := k; balance := initial; nhist := 0
  END
END Open;
PROCEDURE Record(VAR a: Account; amount: Money);
BEGIN
  IF a.nhist < 10 THEN INC(a.nhist); a.history[a.nhist] := amount END
END Record;
PROCEDURE Deposit(VAR a: Account; amount: Money);
BEGIN
  a.balance := a.balance + amount; Record(a, amount)
END Deposit;
PROCEDURE Withdraw(VAR a: Account; amount: Money): BOOLEAN;
BEGIN
  IF (a.kind = Savings) AND (amount > a.balance) THEN RETURN FALSE END;
  IF a.balance - amount < -50000 THEN RETURN FALSE END;
  a.balance := a.balance - amount; Record(a, -amount);
  RETURN TRUE
END Withdraw;
PROCEDURE Transfer(VAR from, to: Account; amount: Money): BOOLEAN;
BEGIN
  IF Withdraw(from, amount) THEN Deposit(to, amount); RETURN TRUE END;
  RETURN FALSE
END Transfer;
PROCEDURE AddInterest(VAR a: Account; ratePercent: REAL);
  VAR interest: Money;
BEGIN
  IF (a.kind = Savings) AND (a.balance > 0) THEN
    interest := TRUNC(FLOAT(a.balance) * ratePercent / 100.0 + 0.5);
    Deposit(a, interest)
  END
END AddInterest;
PROCEDURE WriteMoney(m: Money);
BEGIN
  IF m < 0 THEN WriteString("-"); m := -m ELSE WriteString(" ") END;
  WriteInt(m DIV 100, 0); WriteString(".");
  IF m MOD 100 < 10 THEN WriteString("0") END;
  WriteInt(m MOD 100, 0)
END WriteMoney;
PROCEDURE Statement(VAR a: Account);
  VAR k: INTEGER;
BEGIN
  WriteCard(a.id, 0); WriteString(" "); WriteString(a.owner);
  IF a.kind = Savings THEN WriteString(" (savings)") ELSE WriteString(" (checking)") END;
  WriteString(":"); WriteMoney(a.balance); WriteLn;
  FOR k := 1 TO a.nhist DO WriteString("   "); WriteMoney(a.history[k]); WriteLn END
END Statement;
BEGIN
  b.count := 0;
  Open(b, "Alice", Checking, 10000); Open(b, "Bob", Savings, 250075); Open(b, "Carol", Savings, 0);
  Deposit(b.accounts[1], 2550);
  ok := Withdraw(b.accounts[3], 100); IF NOT ok THEN WriteString("Carol: refused") END; WriteLn;
  ok := Transfer(b.accounts[2], b.accounts[3], 50000); IF ok THEN WriteString("Bob->Carol done") END; WriteLn;
  ok := Transfer(b.accounts[1], b.accounts[2], 70000);
  IF ok THEN WriteString("Alice overdraft ok") END; WriteLn;
  ok := Transfer(b.accounts[1], b.accounts[2], 1000); IF NOT ok THEN WriteString("Alice limit") END; WriteLn;
  AddInterest(b.accounts[2], 2.5); AddInterest(b.accounts[3], 2.5); AddInterest(b.accounts[1], 2.5);
  FOR i := 1 TO b.count DO Statement(b.accounts[i]) END;
  WriteReal(FLOAT(b.accounts[2].balance) / 100.0, 12); WriteLn
END bank.
