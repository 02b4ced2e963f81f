"""The front end: the AST shapes and positions the parser builds, and its syntax errors."""

from __future__ import annotations

import pytest

from april_lang import ast
from april_lang.comments import blank_comments
from april_lang.errors import CompileErrors
from april_lang.parser import parse_definition, parse_module, parse_repl


def program(body: str, decls: str = "") -> ast.Module:
    return parse_module(f"MODULE T;\n{decls}\nBEGIN\n{body}\nEND T.\n")


def expr(text: str) -> ast.Expr:
    (statement,) = parse_repl(f"x := {text}")
    return statement.value


def show(e: ast.Node) -> str:
    """An expression fully parenthesized, to check precedence and associativity."""
    match e:
        case ast.Name(name=name):
            return name
        case ast.IntLit(value=v) | ast.RealLit(value=v):
            return repr(v)
        case ast.CharLit(value=v):
            return f"CHR({ord(v)})"
        case ast.StringLit(value=v):
            return repr(v)
        case ast.Binary(op=op, left=left, right=right):
            return f"({show(left)} {op} {show(right)})"
        case ast.Unary(op=op, operand=operand):
            return f"({op} {show(operand)})"
        case ast.Field(base=base, name=name):
            return f"{show(base)}.{name}"
        case ast.Index(base=base, indices=indices):
            return f"{show(base)}[{', '.join(map(show, indices))}]"
        case ast.Deref(base=base):
            return f"{show(base)}^"
        case ast.Call(func=func, args=args):
            return f"{show(func)}({', '.join(map(show, args))})"
        case ast.SetLit(type_name=type_name, elements=elements):
            name = ".".join(type_name.parts) if type_name else ""
            items = [show(el.lo) + (f"..{show(el.hi)}" if el.hi else "") for el in elements]
            return f"{name}{{{', '.join(items)}}}"
    raise AssertionError(f"no rendering for {e!r}")


def errors_of(source: str, parse=parse_module) -> list[tuple[int, int, str]]:
    with pytest.raises(CompileErrors) as caught:
        parse(source)
    return [(d.pos.line, d.pos.col, d.message) for d in caught.value.diagnostics]


# ---------------------------------------------------------------- units and positions


HELLO = """MODULE Hello;
  FROM InOut IMPORT WriteString, WriteLn;
  IMPORT Frames, Robot;
BEGIN
  WriteString("Hello, world"); WriteLn
END Hello.
"""


def test_hello_world_shape_and_positions():
    m = parse_module(HELLO)
    assert m.pos == ast.Pos(1, 1)
    assert (m.name.name, m.name.pos) == ("Hello", ast.Pos(1, 8))
    assert (m.end_name.name, m.end_name.pos) == ("Hello", ast.Pos(6, 5))
    assert not m.implementation and m.decls == []
    first, second = m.imports
    assert first.pos == ast.Pos(2, 3) and first.module.name == "InOut"
    assert [n.name for n in first.names] == ["WriteString", "WriteLn"]
    assert first.names[1].pos == ast.Pos(2, 34)
    assert second.module is None and [n.name for n in second.names] == ["Frames", "Robot"]
    call, bare = m.body
    assert isinstance(call, ast.ProcCall) and call.pos == ast.Pos(5, 3)
    assert call.proc.name == "WriteString"
    assert isinstance(call.args[0], ast.StringLit) and call.args[0].value == "Hello, world"
    assert call.args[0].pos == ast.Pos(5, 15)
    assert isinstance(bare, ast.ProcCall) and bare.args is None and bare.pos == ast.Pos(5, 32)


def test_module_without_body_and_implementation_module():
    assert parse_module("MODULE M; END M.").body is None
    assert parse_module("MODULE M; BEGIN END M.").body == []
    impl = parse_module("IMPLEMENTATION MODULE Stack; VAR top: INTEGER; BEGIN top := 0 END Stack.")
    assert impl.implementation and impl.name.name == "Stack" and len(impl.body) == 1


def test_definition_module():
    d = parse_definition(
        """DEFINITION MODULE Robot;
FROM Frames IMPORT FRAME;
EXPORT QUALIFIED Move, SENSOR;
CONST Und = 1.0E30;
TYPE SENSOR; AXIS = (X, Y, Z);
VAR PegTip: FRAME;
PROCEDURE Move(f: FRAME);
PROCEDURE Here(): FRAME;
PROCEDURE Ready;
END Robot.
"""
    )
    assert isinstance(d, ast.DefinitionModule) and d.name.name == d.end_name.name == "Robot"
    assert [i.module.name for i in d.imports] == ["Frames"]
    kinds = [type(x).__name__ for x in d.decls]
    assert kinds == ["ConstDecl", "TypeDecl", "TypeDecl", "VarDecl"] + ["ProcForward"] * 3
    opaque, axis = d.decls[1], d.decls[2]
    assert opaque.name.name == "SENSOR" and opaque.typ is None and opaque.pos == ast.Pos(5, 6)
    assert [n.name for n in axis.typ.names] == ["X", "Y", "Z"]
    here = d.decls[5].heading
    assert here.name.name == "Here" and here.params == [] and here.result.parts == ["FRAME"]
    assert d.decls[6].heading.result is None


def test_opaque_type_only_in_definition_modules():
    assert errors_of("MODULE M; TYPE T; END M.")


# ---------------------------------------------------------------- lexis


def test_numbers():
    assert show(expr("17")) == "17"
    assert show(expr("17B")) == "15"
    assert show(expr("0FFH")) == "255"
    assert show(expr("1BH")) == "27"  # B is a hex digit before H
    assert isinstance(expr("101C"), ast.CharLit) and expr("101C").value == "A"
    assert expr("0C").value == "\0"
    assert expr("1.5E-3").value == pytest.approx(0.0015)
    assert expr("2.0").value == 2.0 and expr("1.E5").value == 1e5 and expr("3.").value == 3.0
    assert isinstance(expr("2.0"), ast.RealLit)


def test_range_is_not_a_real():
    (case,) = parse_repl("CASE i OF 1..5: END")
    label = case.arms[0].labels[0]
    assert (show(label.lo), show(label.hi)) == ("1", "5")
    assert label.hi.pos == ast.Pos(1, 14)


def test_strings_in_both_quotes():
    assert expr("'say \"hi\"'").value == 'say "hi"'
    assert expr('"it\'s"').value == "it's"
    assert expr("''").value == ""
    assert expr("'(* not a comment *)'").value == "(* not a comment *)"


def test_nested_comments_and_pragmas_keep_positions():
    m = parse_module(
        "MODULE M; (* one (* two *) still one\n"
        "  comment *) <* pragma *> VAR x: INTEGER;\n"
        "BEGIN x := 1 (* (* *) *) END M."
    )
    (var,) = m.decls
    assert var.pos == ast.Pos(2, 31)
    assert m.body[0].value.pos == ast.Pos(3, 12)


def test_blanking_keeps_every_offset():
    source = "a (* b\n (* c *) d *) e 'x (* y' \"(*\" f"
    cleaned = blank_comments(source)
    assert not cleaned.errors and len(cleaned.text) == len(source)
    assert cleaned.text.split() == ["a", "e", "'x", "(*", "y'", '"(*"', "f"]
    assert cleaned.text.index("e") == source.index(" e ") + 1


def test_identifiers_are_case_sensitive_and_reserved_words_upper_case():
    (statement,) = parse_repl("begin := End + bEGIN + my_var")
    assert statement.target.name == "begin"
    assert show(statement.value) == "((End + bEGIN) + my_var)"
    assert errors_of("BEGIN := 1", parse_repl)


# ---------------------------------------------------------------- declarations


DECLS = """CONST N = 10; M = N * 2 + 1;
TYPE
  Colour = (red, green, blue);
  Alias = Colour;
  Qualified = Frames.FRAME;
  Small = [1..5];
  Warm = Colour[red..green];
  Vec = ARRAY [1..N] OF REAL;
  Mat = ARRAY [1..3], Colour OF REAL;
  CSet = SET OF Colour;
  List = POINTER TO Node;
  Node = RECORD
    val: INTEGER;
    next: List;
    inner: RECORD a, b: CHAR END;
    CASE tag: BOOLEAN OF
      TRUE: x: REAL
    | FALSE: y, z: INTEGER;
    ELSE w: CHAR
    END;
  END;
  Untagged = RECORD CASE Colour OF red: r: INTEGER | | green, blue: END END;
  Fn = PROCEDURE (VAR INTEGER, ARRAY OF CHAR): REAL;
  Plain = PROCEDURE;
VAR i, j: INTEGER; v: Vec;
"""


def test_const_and_type_declarations():
    decls = {d.name.name: d for d in program("", DECLS).decls if not isinstance(d, ast.VarDecl)}
    assert show(decls["M"].value) == "((N * 2) + 1)"
    assert decls["M"].pos == ast.Pos(2, 15)
    t = {name: d.typ for name, d in decls.items() if isinstance(d, ast.TypeDecl)}
    assert isinstance(t["Alias"], ast.NamedType) and t["Alias"].name.parts == ["Colour"]
    assert t["Qualified"].name.parts == ["Frames", "FRAME"]
    assert t["Colour"].pos == ast.Pos(4, 12)
    assert t["Small"].base is None and show(t["Small"].hi) == "5" and t["Small"].pos == ast.Pos(7, 11)
    assert t["Warm"].base.parts == ["Colour"] and show(t["Warm"].lo) == "red"
    assert isinstance(t["Vec"], ast.ArrayType) and t["Vec"].pos == ast.Pos(9, 9)
    assert [type(x) for x in t["Mat"].index_types] == [ast.SubrangeType, ast.NamedType]
    assert isinstance(t["CSet"], ast.SetType) and t["CSet"].base.name.parts == ["Colour"]
    assert isinstance(t["List"], ast.PointerType) and t["List"].target.name.parts == ["Node"]


def test_record_with_nested_record_and_variant_part():
    node = next(d for d in program("", DECLS).decls if d.name.name == "Node").typ
    val, nxt, inner, variant = node.fields
    assert [n.name for n in val.names] == ["val"] and val.pos == ast.Pos(14, 5)
    assert isinstance(inner.typ, ast.RecordType) and [n.name for n in inner.typ.fields[0].names] == ["a", "b"]
    assert isinstance(variant, ast.VariantPart) and variant.pos == ast.Pos(17, 5)
    assert variant.tag.name == "tag" and variant.tag_type.parts == ["BOOLEAN"]
    (true_labels, true_fields), (false_labels, false_fields) = variant.variants
    assert show(true_labels[0].lo) == "TRUE" and true_fields[0].names[0].name == "x"
    assert [n.name for n in false_fields[0].names] == ["y", "z"]
    assert variant.else_fields[0].names[0].name == "w"


def test_untagged_variant_with_empty_variants():
    untagged = next(d for d in program("", DECLS).decls if d.name.name == "Untagged").typ
    (variant,) = untagged.fields
    assert variant.tag is None and variant.tag_type.parts == ["Colour"]
    assert len(variant.variants) == 2 and variant.variants[1][1] == []
    assert variant.else_fields is None


def test_procedure_types():
    decls = {d.name.name: d for d in program("", DECLS).decls if isinstance(d, ast.TypeDecl)}
    fn = decls["Fn"].typ
    assert isinstance(fn, ast.ProcType) and fn.result.parts == ["REAL"]
    (var_int, open_chars) = fn.params
    assert var_int[0] and not var_int[1].open_array and var_int[1].name.parts == ["INTEGER"]
    assert not open_chars[0] and open_chars[1].open_array and open_chars[1].name.parts == ["CHAR"]
    assert decls["Plain"].typ.params == [] and decls["Plain"].typ.result is None


def test_var_declarations():
    i_j, v = [d for d in program("", DECLS).decls if isinstance(d, ast.VarDecl)]
    assert [n.name for n in i_j.names] == ["i", "j"] and i_j.pos == ast.Pos(26, 5)
    assert v.typ.name.parts == ["Vec"]


PROCS = """PROCEDURE Sum(VAR a: ARRAY OF REAL; n, m: INTEGER): REAL;
  CONST Two = 2.0;
  VAR k: INTEGER; t: REAL;
  PROCEDURE Twice(x: REAL): REAL;
  BEGIN RETURN x * Two END Twice;
BEGIN
  t := 0.0;
  RETURN t
END Sum;

PROCEDURE Nothing; END Nothing;
"""


def test_procedures():
    total, nothing = program("", PROCS).decls
    heading = total.heading
    assert isinstance(total, ast.ProcDecl) and total.pos == heading.pos == ast.Pos(2, 1)
    assert heading.name.name == "Sum" and heading.result.parts == ["REAL"]
    a, nm = heading.params
    assert a.is_var and a.pos == ast.Pos(2, 15) and a.typ.open_array and a.typ.name.parts == ["REAL"]
    assert not nm.is_var and [n.name for n in nm.names] == ["n", "m"] and nm.pos == ast.Pos(2, 37)
    assert [type(d).__name__ for d in total.decls] == ["ConstDecl", "VarDecl", "VarDecl", "ProcDecl"]
    twice = total.decls[3]
    assert twice.end_name.name == "Twice" and isinstance(twice.body[0], ast.Return)
    assert total.end_name.pos == ast.Pos(10, 5) and len(total.body) == 2
    assert nothing.body is None and nothing.heading.params == [] and nothing.heading.result is None


# ---------------------------------------------------------------- statements


def test_assignment_and_calls():
    assign, with_parens, without, qualified = program("a[i].f^ := 1; P(); P; Frames.Null()").body
    assert isinstance(assign, ast.Assign) and show(assign.target) == "a[i].f^"
    assert assign.pos == assign.target.pos == ast.Pos(4, 1)
    assert with_parens.args == [] and without.args is None
    assert show(qualified.proc) == "Frames.Null" and qualified.args == []


def test_if_elsif_else():
    (s,) = program("IF a THEN x := 1 ELSIF b THEN ELSIF c THEN y := 2; z := 3 ELSE END").body
    assert isinstance(s, ast.If) and s.pos == ast.Pos(4, 1)
    assert [show(cond) for cond, _ in s.branches] == ["a", "b", "c"]
    assert [len(body) for _, body in s.branches] == [1, 0, 2]
    assert s.else_body == []
    (plain,) = program("IF a THEN END").body
    assert plain.else_body is None


def test_case_with_label_lists_ranges_empty_arms_and_else():
    (s,) = program("CASE c OF\n| red: x := 1\n| green, blue..black: |\n| 7: ;\nELSE x := 0 END").body
    assert isinstance(s, ast.Case) and show(s.expr) == "c"
    assert len(s.arms) == 3
    second = s.arms[1]
    assert second.pos == ast.Pos(6, 3) and second.body == []
    assert [(show(lab.lo), lab.hi and show(lab.hi)) for lab in second.labels] == [
        ("green", None),
        ("blue", "black"),
    ]
    assert len(s.else_body) == 1
    (no_else,) = program("CASE c OF 1: END").body
    assert no_else.else_body is None


def test_loops():
    w, r, f, g, lp = program(
        "WHILE i < 3 DO INC(i) END;\n"
        "REPEAT DEC(i) UNTIL i = 0;\n"
        "FOR k := 1 TO n BY -1 DO END;\n"
        "FOR k := 1 TO 10 DO x := k END;\n"
        "LOOP IF x THEN EXIT END END"
    ).body
    assert isinstance(w, ast.While) and show(w.cond) == "(i < 3)" and len(w.body) == 1
    assert isinstance(r, ast.Repeat) and show(r.cond) == "(i = 0)" and r.pos == ast.Pos(5, 1)
    assert isinstance(f, ast.For) and f.var.name == "k" and f.var.pos == ast.Pos(6, 5)
    assert show(f.step) == "(- 1)" and g.step is None and len(g.body) == 1
    assert isinstance(lp, ast.Loop) and isinstance(lp.body[0].branches[0][1][0], ast.Exit)


def test_with_and_return():
    w, r1, r2 = program("WITH p^.next DO val := 3 END; RETURN; RETURN x + 1").body
    assert isinstance(w, ast.With) and show(w.record) == "p^.next"
    assert r1.value is None and show(r2.value) == "(x + 1)"


def test_empty_statements():
    body = program(";; x := 1;; ; y := 2;").body
    assert [type(s).__name__ for s in body] == ["Assign", "Assign"]
    (if_stmt,) = program("IF a THEN ; END").body
    assert if_stmt.branches[0][1] == []


# ---------------------------------------------------------------- expressions


@pytest.mark.parametrize(
    "text, shape",
    [
        ("a + b * c", "(a + (b * c))"),
        ("a - b - c", "((a - b) - c)"),
        ("a * b / c DIV d MOD e", "((((a * b) / c) DIV d) MOD e)"),
        ("a = b + c", "(a = (b + c))"),
        ("a < b OR c", "(a < (b OR c))"),
        ("a OR b AND c", "(a OR (b AND c))"),
        ("a & b", "(a AND b)"),
        ("~a", "(NOT a)"),
        ("NOT a AND b", "((NOT a) AND b)"),
        ("NOT NOT a", "(NOT (NOT a))"),
        ("-a * b", "(- (a * b))"),
        ("-a + b", "((- a) + b)"),
        ("+a", "(+ a)"),
        ("a <> b", "(a # b)"),
        ("a # b", "(a # b)"),
        ("x IN s", "(x IN s)"),
        ("a <= b", "(a <= b)"),
        ("a >= b", "(a >= b)"),
        ("(a + b) * c", "((a + b) * c)"),
        ("f(x, g(y)) + M.h()", "(f(x, g(y)) + M.h())"),
        ("a.b[i, j]^.c", "a.b[i, j]^.c"),
        ("{}", "{}"),
        ("{1, 3..5}", "{1, 3..5}"),
        ("Colours{red}", "Colours{red}"),
        ("M.Colours{red, blue..green}", "M.Colours{red, blue..green}"),
        ("s + {x} * t", "(s + ({x} * t))"),
        ("ORD(101C) - 1", "(ORD(CHR(65)) - 1)"),
    ],
)
def test_expression_precedence(text, shape):
    assert show(expr(text)) == shape


def test_expression_positions():
    e = expr("a + b * c")  # columns: x := a + b * c
    assert e.pos == ast.Pos(1, 6) and e.right.pos == ast.Pos(1, 10) and e.right.right.pos == ast.Pos(1, 14)
    assert expr("-c").pos == ast.Pos(1, 6)
    s = expr("  M.T{x}")
    assert s.pos == s.type_name.pos == ast.Pos(1, 8) and s.elements[0].pos == ast.Pos(1, 12)
    assert expr("{x}").pos == ast.Pos(1, 6)


# ---------------------------------------------------------------- the REPL


def test_repl_items():
    items = parse_repl(
        "FROM Robot IMPORT Move; IMPORT Frames;\n"
        "VAR x, y: INTEGER; f: REAL;\n"
        "CONST k = 2; m = k + 1;\n"
        "TYPE T = [0..9]; U = ARRAY T OF REAL;\n"
        "PROCEDURE P(a: INTEGER): INTEGER; BEGIN RETURN a END P;\n"
        "x := P(k); Move(Frames.Null());"
    )
    kinds = [type(i).__name__ for i in items]
    assert kinds == ["Import", "Import", "VarDecl", "VarDecl", "ConstDecl", "ConstDecl"] + [
        "TypeDecl",
        "TypeDecl",
        "ProcDecl",
        "Assign",
        "ProcCall",
    ]
    assert items[3].pos == ast.Pos(2, 20) and items[9].pos == ast.Pos(6, 1)


def test_repl_sections_end_at_statements():
    items = parse_repl("VAR i: INTEGER; i := 5; CONST c = 1; WriteInt(c, 2)")
    assert [type(i).__name__ for i in items] == ["VarDecl", "Assign", "ConstDecl", "ProcCall"]


def test_repl_separators_are_optional_at_the_end():
    assert parse_repl("") == []
    assert parse_repl(";;") == []
    assert len(parse_repl("WriteLn")) == len(parse_repl("WriteLn;")) == 1


@pytest.mark.parametrize(
    "unfinished",
    [
        "IF x > 1 THEN",
        "PROCEDURE P;\nBEGIN\n  x := 1;",
        "WHILE a DO x := 1",
        "x := 1 +",
        "x := (* a comment to be continued",
        "WriteString('a string to be continued",
        "CASE c OF 1:",
        "VAR r: RECORD a: INTEGER;",
    ],
)
def test_repl_knows_an_unfinished_input(unfinished):
    with pytest.raises(CompileErrors) as caught:
        parse_repl(unfinished)
    assert caught.value.incomplete


@pytest.mark.parametrize(
    "wrong",
    ["x := := 1", "END", "IF x THEN y := 1 END END", "WriteString('broken\n') ; x := 1", "x $ 1"],
)
def test_repl_tells_a_wrong_input_from_an_unfinished_one(wrong):
    with pytest.raises(CompileErrors) as caught:
        parse_repl(wrong)
    assert not caught.value.incomplete


# ---------------------------------------------------------------- syntax errors


TABLE_1A = """MODULE Contact;
FROM Robot IMPORT ForceRef, Speed, ForceDef, CompMove, Reached, ForceSensor, Y, FORCE;
FROM World IMPORT PegTip;
VAR Fd: FORCE; fzd: REAL;
BEGIN
  fzd := 10.0;
  ForceRef (PegTip);
  Speed (10.0);
  Fd:= ForceDef (0,0,fzd,0,0,0)
  CompMove(ForceSensor,PegTip,Target,Fd,Reached(Y));
END Contact.
"""


def test_the_misprint_of_table_1_is_a_missing_semicolon():
    # gm2 reports it at the next token, the start of line 10.
    assert errors_of(TABLE_1A) == [(10, 3, "missing ';'")]
    parse_module(TABLE_1A.replace("0,0,0)\n", "0,0,0);\n"))


@pytest.mark.parametrize(
    "source, expected",
    [
        ("MODULE M;\nVAR a: INTEGER\n  b: INTEGER;\nEND M.", (3, 3, "missing ';'")),
        ("MODULE M\nBEGIN END M.", (2, 1, "missing ';'")),
        ("MODULE M;\nPROCEDURE P\nBEGIN END P;\nEND M.", (3, 1, "missing ';'")),
        ("MODULE M; BEGIN\n  IF a THEN b := 1;\nEND M.", (3, 5, "missing 'END' for the IF opened at line 2")),
        (
            "MODULE M;\nTYPE R = RECORD a: INTEGER;\nVAR x: R;\nEND M.",
            (3, 1, "missing 'END' for the RECORD opened at line 2"),
        ),
        ("MODULE M; BEGIN\n  a := 1;\n", (2, 10, "missing 'END' for MODULE M opened at line 1")),
        ("MODULE M; BEGIN\n  IF a\n    b := 1 END\nEND M.", (3, 5, "missing 'THEN'")),
        ("MODULE M; BEGIN WHILE a b := 1 END END M.", (1, 25, "missing 'DO'")),
        ("MODULE M; BEGIN FOR i := 1 10 DO END END M.", (1, 28, "missing 'TO'")),
        ("MODULE M; BEGIN P(a, 3;\nEND M.", (1, 23, "missing ')'")),
        ("MODULE M; BEGIN a := (b + 1;\nEND M.", (1, 28, "missing ')'")),
        ("MODULE M; BEGIN\n  a = 1\nEND M.", (2, 5, "expected ':=' or '(' after a designator, found '='")),
        ("MODULE M; BEGIN a := 1 ELSE END M.", (1, 24, "expected 'END', found 'ELSE'")),
        ("MODULE M; BEGIN a := 1..5 END M.", (1, 23, "expected ';' or 'END', found '..'")),
        ("MODULE M; BEGIN IF a THEN ELSE ELSE END END M.", (1, 32, "unexpected 'ELSE'")),
        ("MODULE M; BEGIN a := b * -c END M.", (1, 26, "unexpected '-'")),
        ("MODULE M; BEGIN END M", (1, 22, "missing '.' after the module's END name")),
        ("MODULE M; BEGIN END M.\nx", (2, 1, "unexpected 'x' after the end of the module")),
        ("MODULE M; BEGIN\n  a := 1 $ 2\nEND M.", (2, 10, "illegal character '$'")),
        ("MODULE M; BEGIN a := 1 \x07 END M.", (1, 24, "illegal character (code 7)")),
        ("MODULE M; BEGIN\n  P('hello);\nEND M.", (2, 5, "unterminated string")),
        ("MODULE M; BEGIN\n  (* open (* nested *)\nEND M.", (2, 3, "unclosed comment")),
        ("MODULE M; <* pragma\nEND M.", (1, 11, "unclosed pragma '<*'")),
        ("MODULE M;\nMODULE Local; END Local\nBEGIN END M.", (3, 1, "missing ';'")),
        ("MODULE M; CONST x := 5; END M.", (1, 19, "expected '=', found ':='")),
        ("MODULE M; VAR x = INTEGER; END M.", (1, 17, "expected ',' or ':', found '='")),
        ("MODULE M; BEGIN CASE x OF 1: y := 1; 2: y := 2 END END M.", (1, 38, "missing '|'")),
        ("MODULE M; BEGIN x := 0ffH END M.", (1, 23, "malformed number '0ffH'")),
        ("MODULE M; BEGIN x := 19B END M.", (1, 24, "malformed number '19B'")),
        (
            "MODULE M; BEGIN\n  if x THEN END\nEND M.",
            (2, 3, "unexpected 'if': reserved words are upper case, write 'IF'"),
        ),
        ("MODULE M; BEGIN c := 400C END M.", (1, 22, "character code 400C is out of range (0C..377C)")),
    ],
)
def test_syntax_error_messages_and_positions(source, expected):
    assert errors_of(source)[0] == expected


def test_end_names_must_match():
    source = "MODULE Foo;\nPROCEDURE P;\nBEGIN\nEND Q;\nBEGIN\nEND Bar.\n"
    assert errors_of(source) == [
        (4, 5, "END name 'Q' does not match 'P'"),
        (6, 5, "END name 'Bar' does not match 'Foo'"),
    ]
    nested = "MODULE M; PROCEDURE A; PROCEDURE B; END C; END A; END M."
    assert errors_of(nested) == [(1, 41, "END name 'C' does not match 'B'")]
    assert errors_of("PROCEDURE P; BEGIN END Q", parse_repl) == [(1, 24, "END name 'Q' does not match 'P'")]
    assert errors_of("DEFINITION MODULE D; END E.", parse_definition) == [
        (1, 26, "END name 'E' does not match 'D'")
    ]


def test_several_errors_without_a_cascade():
    source = (
        "MODULE M;\nBEGIN\n  a := 1\n  a := 2;\n  b := 3;\n  c := a +;\n"
        "  d := 5;\n  e := 6;\n  f := 7\n  g := 8\nEND M.\n"
    )
    assert errors_of(source) == [
        (4, 3, "missing ';'"),
        (6, 11, "unexpected ';'"),
        (10, 3, "missing ';'"),
    ]


def test_no_error_is_reported_after_a_repair_that_does_not_hold():
    # After `a := 1 +;` the parser goes on at ';' only if the next tokens then parse:
    # here they do not (a second ';' is missing), so the parse stops at the first error.
    source = "MODULE M;\nBEGIN\n  a := 1 +;\n  a := 3\n  a := 4\nEND M.\n"
    assert errors_of(source) == [(3, 11, "unexpected ';'")]
    # An IF without its IF: one error, not one per THEN, ELSIF and END.
    assert len(errors_of("MODULE M;\nBEGIN\n  (i > 0) THEN x := 1 ELSIF y THEN END;\n  x := 2\nEND M.")) == 1


def test_garbage_gives_one_error_not_a_flood():
    assert len(errors_of("MODULE M; BEGIN ) ) ) ] ] } := := END M.")) == 1
    assert len(errors_of("\x00\x01\x02 garbage ### 12 'x' MODULE")) <= 3


def test_huge_numbers_and_deep_nesting_are_errors_not_crashes():
    (message,) = [m for _, _, m in errors_of("x := " + "9" * 5000, parse_repl)]
    assert "too long" in message
    assert errors_of("x := " + "NOT " * 5000 + "y", parse_repl)[0][2].startswith("nesting too deep")
    assert errors_of("x := a" + "^" * 5000, parse_repl)[0][2].startswith("nesting too deep")
    assert errors_of("x := " + " + ".join("a" * 1000), parse_repl)[0][2].startswith("nesting too deep")
    # a realistic nesting depth is fine
    parse_repl("x := " + "(" * 50 + "1" + ")" * 50 + "; " + "IF a THEN " * 30 + "END " * 30)


def test_the_tree_holds_only_ast_nodes_and_plain_values():
    """No lark Tree or Token leaks into the AST (a rule without a callback would make one)."""
    from lark import Token, Tree

    m = program("x := a.b[i]^ + {1..2} - M.T{c}; CASE x OF 1: END; FOR i := 1 TO 2 DO END", DECLS + PROCS)
    pending: list = [m]
    seen = 0
    while pending:
        value = pending.pop()
        assert not isinstance(value, Tree | Token), value
        if isinstance(value, ast.Node):
            seen += 1
            assert isinstance(value.pos, ast.Pos) and value.pos.line >= 1 and value.pos.col >= 1
            pending.extend(vars(value).values())
        elif isinstance(value, list | tuple):
            pending.extend(value)
        else:
            assert value is None or type(value) in (str, int, float, bool, ast.Pos), value
    assert seen > 200
