"""Issue 25's rules where gm2 gives no reference to compare with (gm2 12 accepts the program, or
crashes on it): each program must be rejected with a positioned error, or print what the rule
says. The cases gm2 does judge are in tests/conformance/ (outputs) and tests/errors/ (errors)."""

from __future__ import annotations

import io

import pytest

from april_lang import cli


def april(command: str, source: str, tmp_path) -> tuple[int, str, str]:
    path = tmp_path / "t.mod"
    path.write_text(source)
    out, err = io.StringIO(), io.StringIO()
    status = cli.main([command, str(path)], out=out, err=err, stdin=io.StringIO(""))
    return status, out.getvalue(), err.getvalue()


REJECTED = {
    # gm2 12 compiles these two without a word: types of infinite size.
    "array of itself": ("TYPE T = ARRAY [0..1] OF T;", 3, 26, "in terms of itself"),
    "record of itself": ("TYPE R = RECORD n: INTEGER; again: S END; S = R;", 3, 47, "in terms of itself"),
    "size of itself": ("TYPE T = ARRAY [0..N] OF CHAR; CONST N = SIZE(T);", 3, 47, "in terms of itself"),
    "three constants": ("CONST a = c + 1; b = a; c = b;", 3, 22, "in terms of itself"),
}


@pytest.mark.parametrize("name", REJECTED)
def test_cycles_of_declarations_are_positioned_errors(name, tmp_path):
    decls, line, col, fragment = REJECTED[name]
    source = f"MODULE t;\n(* {name} *)\n{decls}\nBEGIN\nEND t.\n"
    for command in ("check", "run"):
        status, _, err = april(command, source, tmp_path)
        assert status == 1, err
        assert err.startswith(f"{tmp_path / 't.mod'}:{line}:{col}: error: "), err
        assert fragment in err.splitlines()[0]


def test_a_pointer_may_name_a_type_declared_after_it(tmp_path):
    source = (
        "MODULE t;\nFROM InOut IMPORT WriteInt;\n"
        "TYPE R = RECORD next: P; v: INTEGER END; P = POINTER TO R;\n"
        "Q = POINTER TO Q2; Q2 = RECORD q: Q END;\n"
        "VAR r: R;\nBEGIN r.next := NIL; r.v := 4; WriteInt(r.v, 0)\nEND t.\n"
    )
    assert april("run", source, tmp_path) == (0, "4", "")


def test_a_set_type_is_bounded_with_a_positioned_error(tmp_path):
    """Sets of up to 65,536 elements (gm2 allows more than 256); beyond, an error at the base type."""
    ok = "MODULE t;\nTYPE S = SET OF [0..65535];\nVAR s: S;\nBEGIN INCL(s, 65535)\nEND t.\n"
    assert april("run", ok, tmp_path) == (0, "", "")
    source = "MODULE t;\nTYPE S = SET OF [0..65536];\nBEGIN\nEND t.\n"
    status, _, err = april("check", source, tmp_path)
    assert status == 1
    assert err.startswith(f"{tmp_path / 't.mod'}:2:17: error: set base type has too many elements"), err
    assert "(65537; the limit is 65536)" in err


SYSTEM_PROGRAM = """MODULE t;
FROM SYSTEM IMPORT ADDRESS, ADR;
FROM Storage IMPORT ALLOCATE;
FROM InOut IMPORT WriteString, WriteLn;
TYPE R = RECORD a, b: INTEGER END; PR = POINTER TO R; PC = POINTER TO CHAR;
VAR r: PR; c: PC; a: ADDRESS; x: ARRAY [0..1] OF INTEGER;
BEGIN
  %s
END t.
"""


OTHER_TYPE = "runtime error: the ADDRESS points to a value of another type"


@pytest.mark.parametrize(
    ("body", "message"),
    [
        # gm2 reads the record's bytes as a CHAR; APRIL stops: an ADDRESS never reads a value wrongly
        ('NEW(r); a := r; c := a; WriteString("no")', f"8:19: {OTHER_TYPE}"),
        ('ALLOCATE(a, 1); c := a; r := a; WriteString("no")', f"8:27: {OTHER_TYPE}"),
        ('ALLOCATE(a, 4); r := a; WriteString("no")', "8:19: runtime error: the ADDRESS is a block of 4"),
        ('r := ADR(x); WriteString("no")', f"8:3: {OTHER_TYPE}"),
        ('c := ADR(x[1]); WriteString("no")', f"8:3: {OTHER_TYPE}"),  # an INTEGER read as a CHAR
        ('c := ADR("ab"); WriteString("no")', f"8:3: {OTHER_TYPE}"),  # a string's characters as one CHAR
    ],
)
def test_an_address_becomes_a_pointer_only_of_its_own_type(body, message, tmp_path):
    status, out, err = april("run", SYSTEM_PROGRAM % body, tmp_path)
    assert (status, out) == (3, ""), err
    assert err.startswith(f"{tmp_path / 't.mod'}:{message}"), err


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("a := ADR(5)", "8:12: error: ADR needs a variable or a string"),  # gm2: an address of it
        ("a := ADR(TRUE)", "8:12: error: ADR needs a variable or a string"),
        ("a := a + 1", "8:8: error: type mismatch: operands of + have types ADDRESS and"),  # no arithmetic
        ("x[0] := CARDINAL(a)", "8:11: error: cannot convert ADDRESS to CARDINAL"),
        ("x[0] := INTEGER(r)", "8:11: error: cannot convert PR to INTEGER"),
    ],
)
def test_system_gives_no_access_to_memory(body, message, tmp_path):
    status, _, err = april("check", SYSTEM_PROGRAM % body, tmp_path)
    assert status == 1
    assert err.startswith(f"{tmp_path / 't.mod'}:{message}"), err


def test_size_of_an_open_array_is_a_positioned_error(tmp_path):
    source = "MODULE t;\nPROCEDURE P(a: ARRAY OF CHAR): CARDINAL;\nBEGIN RETURN SIZE(a) END P;\nEND t.\n"
    status, _, err = april("check", source, tmp_path)
    assert status == 1
    assert err.startswith(f"{tmp_path / 't.mod'}:3:19: error: SIZE of an open array is not a constant"), err


BYTES_PROGRAM = """MODULE t;
FROM SYSTEM IMPORT BYTE;
TYPE P = POINTER TO INTEGER; Q = PROCEDURE;
PROCEDURE V(b: ARRAY OF BYTE); BEGIN END V;
PROCEDURE W(VAR b: ARRAY OF BYTE); BEGIN END W;
VAR p: P; q: Q; i: INTEGER;
BEGIN
  %s
END t.
"""


@pytest.mark.parametrize(
    ("body", "message"),
    [
        # gm2 passes the bytes of anything, and takes any variable for a VAR ARRAY OF BYTE
        ("V(p)", "8:5: error: type mismatch: argument 1 of V expects ARRAY OF BYTE, found P"),
        ("V(q)", "8:5: error: type mismatch: argument 1 of V expects ARRAY OF BYTE, found Q"),
        ("W(i)", "8:5: error: type mismatch: argument 1 of W expects ARRAY OF BYTE, found INTEGER"),
    ],
)
def test_an_array_of_byte_takes_the_bytes_of_a_value_never_of_a_pointer(body, message, tmp_path):
    """A value ARRAY OF BYTE formal takes the bytes of any value that is not a pointer, a
    procedure or opaque (tests/conformance/bytearg.mod); a VAR one only an array of BYTE: its
    bytes would have to be written back into the variable."""
    status, _, err = april("check", BYTES_PROGRAM % body, tmp_path)
    assert status == 1
    assert err.startswith(f"{tmp_path / 't.mod'}:{message}"), err


def test_a_string_longer_than_a_fixed_array_formal_is_a_positioned_error(tmp_path):
    """gm2 12 accepts P('abcdefg') for a value ARRAY [0..2] OF CHAR formal; APRIL, as PIM's
    assignment of a string to an array, takes only a string that fits (P('ab') here)."""
    source = (
        "MODULE t;\nTYPE Short = ARRAY [0..2] OF CHAR;\nPROCEDURE P(s: Short);\nBEGIN\nEND P;\n"
        "BEGIN\n  P('ab');\n  P('abcdefg')\nEND t.\n"
    )
    status, _, err = april("check", source, tmp_path)
    assert status == 1
    message = "error: type mismatch: argument 1 of P expects Short, found string of length 7"
    assert err.startswith(f"{tmp_path / 't.mod'}:8:5: {message}"), err


def test_a_var_address_formal_stores_back_only_a_pointer_of_the_variables_type(tmp_path):
    """A VAR ADDRESS formal takes a variable of every pointer type (tests/conformance/varaddr.mod);
    an ADDRESS of a value of another type stored through it is the runtime error of any ADDRESS
    made a pointer of another type (gm2 stores the address as it is)."""
    source = (
        "MODULE t;\nFROM SYSTEM IMPORT ADDRESS;\nFROM Storage IMPORT ALLOCATE;\n"
        "FROM InOut IMPORT WriteString;\n"
        "TYPE PI = POINTER TO INTEGER; PC = POINTER TO CHAR;\nVAR i: PI; c: PC;\n"
        "PROCEDURE Put(VAR a: ADDRESS; b: ADDRESS);\nBEGIN\n  a := b\nEND Put;\n"
        'BEGIN\n  NEW(c); Put(i, c); WriteString("no")\nEND t.\n'
    )
    status, out, err = april("run", source, tmp_path)
    assert (status, out) == (3, ""), err
    assert err.startswith(f"{tmp_path / 't.mod'}:9:3: {OTHER_TYPE}"), err


MUTUAL_LOCAL = """MODULE t;
MODULE b;
  FROM a IMPORT x;
  EXPORT y;
  VAR y: INTEGER;
END b;
MODULE a;
  FROM b IMPORT y;
  EXPORT x;
  VAR x: INTEGER;
END a;
BEGIN
END t.
"""


def test_local_modules_importing_from_each_other_are_a_positioned_error(tmp_path):
    # gm2 12 accepts them; APRIL checks a local module before the one that imports from it
    status, _, err = april("check", MUTUAL_LOCAL, tmp_path)
    assert status == 1
    first = f"{tmp_path / 't.mod'}:8:8: error: local modules b and a import from each other"
    assert err.startswith(first), err
    assert "Traceback" not in err
