"""The VM: runtime checks (each a runtime error with the position of the faulting code and the
APRIL call chain), the semantics the conformance programs lean on, and the internal-error guard."""

from __future__ import annotations

import io

import pytest

from april_lang.driver import Output, compile_source, make_context, run_source
from april_lang.stdlib import registry
from april_lang.stdlib.native import NativeModule
from april_lang.vm import MAX_DEPTH, Machine

HEAD = "MODULE T;\nFROM InOut IMPORT WriteInt, WriteLn, WriteString;\n"


def run(decls: str, body: str, **kw):
    return run_source(f"{HEAD}{decls}\nBEGIN\n{body}\nEND T.\n", "t.mod", **kw)


def runtime_error(decls: str, body: str):
    r = run(decls, body)
    assert r.status == 3, r.stderr
    assert "Traceback" not in r.stderr
    return r, r.error


@pytest.mark.parametrize(
    "decls, body, line, col, words",
    [
        ("VAR a: ARRAY [1..5] OF INTEGER; i: INTEGER;", "i := 6;\na[i] := 1", 6, 3, "index 6"),
        ("VAR s: [1..5]; i: INTEGER;", "i := 9;\ns := i", 6, 1, "out of range"),
        ("VAR i: INTEGER;", "i := 3;\nCASE i OF 1: | 2: END", 6, 1, "CASE"),
        ("VAR i, j: INTEGER;", "j := 0;\ni := 7 DIV j", 6, 6, "division by zero"),
        ("VAR i, j: INTEGER;", "j := 0;\ni := 7 MOD j", 6, 6, "division by zero"),
        ("VAR r, z: REAL;", "z := 0.0;\nr := 1.0 / z", 6, 6, "division by zero"),
        ("TYPE P = POINTER TO RECORD v: INTEGER END; VAR p: P;", "p := NIL;\np^.v := 1", 6, 1, "NIL"),
        ("VAR i: INTEGER;", "i := MAX(INTEGER);\ni := i + 1", 6, 6, "overflow"),
        ("VAR i: INTEGER;", "i := MIN(INTEGER);\ni := i - 1", 6, 6, "overflow"),
        ("VAR i: INTEGER;", "i := 65536;\ni := i * i", 6, 6, "overflow"),
        ("VAR c: CARDINAL;", "c := 0;\nc := c - 1", 6, 6, "overflow"),
        ("VAR c: CARDINAL;", "c := 0;\nDEC(c)", 6, 1, "overflow"),
        ("VAR i: INTEGER;", "i := MAX(INTEGER);\nINC(i)", 6, 1, "overflow"),
        ("VAR c: CARDINAL; i: INTEGER;", "i := -1;\nc := i", 6, 1, "out of range"),
        ("VAR ch: CHAR; i: INTEGER;", "i := 300;\nch := CHR(i)", 6, 7, "out of range"),
        (
            "PROCEDURE F(x: INTEGER): INTEGER; BEGIN IF x > 0 THEN RETURN 1 END END F;",
            "WriteInt(F(0), 0)",
            3,
            72,
            "without RETURN",
        ),
    ],
)
def test_runtime_checks(decls, body, line, col, words):
    r, err = runtime_error(decls, body)
    assert (err.pos.line, err.pos.col) == (line, col), r.stderr
    assert words.lower() in err.message.lower()
    first = r.stderr.splitlines()[0]
    assert first.startswith(f"t.mod:{line}:{col}: runtime error: ")


def test_call_chain_innermost_first_and_output_kept():
    decls = (
        "VAR a: ARRAY [0..2] OF INTEGER;\n"
        "PROCEDURE Inner(i: INTEGER); BEGIN a[i] := 1 END Inner;\n"
        "PROCEDURE Outer(i: INTEGER); BEGIN Inner(i + 1) END Outer;"
    )
    r, err = runtime_error(decls, 'WriteString("before"); WriteLn;\nOuter(2)')
    assert r.stdout == "before\n"
    assert [site.proc for site in err.chain] == ["Inner", "Outer", "T (module body)"]
    assert (err.chain[1].pos.line, err.chain[2].pos.line) == (5, 8)
    assert "  in Outer at t.mod:5:" in r.stderr


def test_deep_recursion_is_a_clean_runtime_error():
    decls = "PROCEDURE R(n: INTEGER): INTEGER; BEGIN IF n = 0 THEN RETURN 0 END; RETURN R(n - 1) + 1 END R;"
    r = run(
        decls,
        "WriteInt(R(MAX_OK), 0); WriteLn; WriteInt(R(100000), 0)".replace("MAX_OK", str(MAX_DEPTH - 10)),
    )
    assert r.status == 3
    assert r.stdout == f"{MAX_DEPTH - 10}\n"
    assert "recursion too deep" in r.error.message
    assert len(r.error.chain) < 20  # the chain is abbreviated


def test_internal_error_path():
    """A Python exception escaping a library procedure is an internal error, exit 3, no traceback."""

    def broken(ctx):
        raise KeyError("oops")

    mods = dict(registry())
    mods["Broken"] = NativeModule(
        "Broken", "DEFINITION MODULE Broken; PROCEDURE Go; END Broken.", {"Go": broken}
    )
    src = "MODULE T;\nIMPORT Broken;\nBEGIN\n  Broken.Go\nEND T.\n"
    r = run_source(src, "t.mod", natives=mods)
    assert r.status == 3
    assert "internal error" in r.stderr and "Traceback" not in r.stderr
    assert r.stderr.startswith("t.mod:4:3: runtime error: internal error")


def test_native_faults_get_the_call_position():
    r = run("", "WriteLn;\nWriteInt(TRUNC(sqrt(-1.0)), 0)".replace("WriteInt", "WriteInt"))
    assert r.status == 1  # sqrt is not imported: a compile error
    src = "MODULE T;\nFROM MathLib0 IMPORT sqrt;\nVAR r: REAL;\nBEGIN\n  r := -1.0;\n  r := sqrt(r)\nEND T.\n"
    r = run_source(src, "t.mod")
    assert r.status == 3 and (r.error.pos.line, r.error.pos.col) == (6, 8)
    assert "sqrt" in r.error.message


def test_semantics_nested_var_open_arrays_sets_with_procvars():
    decls = """
TYPE Rec = RECORD a, b: INTEGER END; Fn = PROCEDURE (INTEGER): INTEGER;
VAR r: Rec; v: ARRAY [1..3] OF INTEGER; s: BITSET; f: Fn; i: INTEGER;
PROCEDURE Twice(x: INTEGER): INTEGER; BEGIN RETURN 2 * x END Twice;
PROCEDURE Sum(a: ARRAY OF INTEGER): INTEGER;
  VAR k, t: INTEGER;
BEGIN t := 0; FOR k := 0 TO HIGH(a) DO t := t + a[k] END; RETURN t END Sum;
PROCEDURE Outer(VAR x: INTEGER);
  VAR n: INTEGER;
  PROCEDURE Inner; BEGIN n := n + 10; x := x + n END Inner;
BEGIN n := 1; Inner; Inner END Outer;
PROCEDURE Swap(VAR a, b: INTEGER); VAR t: INTEGER; BEGIN t := a; a := b; b := t END Swap;
"""
    body = """
WITH r DO a := 1; b := 2 END; WriteInt(r.a + r.b, 0); WriteLn;
v[1] := 1; v[2] := 2; v[3] := 3; WriteInt(Sum(v), 0); WriteLn;
Swap(v[1], v[3]); WriteInt(v[1], 0); WriteInt(v[3], 2); WriteLn;
s := {1, 3..5}; INCL(s, 9); EXCL(s, 4); i := 0;
FOR i := 0 TO 10 DO IF i IN s THEN WriteInt(i, 3) END END; WriteLn;
f := Twice; WriteInt(f(21), 0); WriteLn;
i := 0; Outer(i); WriteInt(i, 0); WriteLn
"""
    r = run(decls, body)
    assert r.status == 0, r.stderr
    assert r.stdout == "3\n6\n3 1\n  1  3  5  9\n42\n32\n"


def test_record_and_array_assignment_copies():
    decls = "TYPE A = ARRAY [0..1] OF ARRAY [0..1] OF INTEGER; VAR x, y: A;"
    r = run(decls, "x[0][1] := 5; y := x; x[0][1] := 7; WriteInt(y[0][1], 0); WriteInt(x[0, 1], 2)")
    assert r.stdout == "5 7"


def test_div_mod_follow_gm2():
    r = run(
        "VAR a, b: INTEGER;",
        "a := -7; b := 2; WriteInt(a DIV b, 0); WriteInt(a MOD b, 3);"
        "a := 7; b := -2; WriteInt(a DIV b, 3); WriteInt(a MOD b, 3)",
    )
    assert r.stdout == "-4  1 -3  1"


def test_translation_keeps_bytecode_positions():
    """Every generated line maps back to an APRIL position (what error reports rely on)."""
    src = f"{HEAD}VAR i: INTEGER;\nBEGIN\n  FOR i := 1 TO 3 DO WriteInt(i, 2) END\nEND T.\n"
    prog = compile_source(src, "t.mod")
    m = Machine(prog, make_context(Output(io.StringIO()), io.StringIO()))
    assert "for g0 in range(" in m.sources[0]  # a FOR loop of step 1: the host's for
    lines = {pos.line for pos in prog.codes[0].positions}
    assert lines == {5, 6}


def test_safety_stop_is_exit_4_with_chain():
    from april_lang.runtime.errors import SafetyStop

    def stop(ctx):
        assert (ctx.line, ctx.col) == (3, 29)  # the VM tells the library where the call is
        raise SafetyStop("over force on z: 70.0 N", "OverForce")

    mods = dict(registry())
    mods["Arm"] = NativeModule("Arm", "DEFINITION MODULE Arm; PROCEDURE Push; END Arm.", {"Push": stop})
    src = (
        "MODULE T;\nIMPORT Arm; FROM InOut IMPORT WriteLn;\nPROCEDURE P; BEGIN WriteLn; Arm.Push END P;\n"
        "BEGIN\n  P\nEND T.\n"
    )
    r = run_source(src, "t.mod", natives=mods)
    assert r.status == 4 and r.stdout == "\n"
    assert r.stderr.startswith("t.mod:3:29: runtime error: over force on z: 70.0 N")
    assert [s.proc for s in r.error.chain] == ["P", "T (module body)"]


def test_var_parameters_of_natives_and_opaque_values():
    src = (
        "MODULE T;\nFROM InOut IMPORT WriteInt, WriteLn, ReadInt, Read, Write, ReadString, WriteString;\n"
        "VAR a: ARRAY [0..3] OF INTEGER; c: CHAR; s: ARRAY [0..9] OF CHAR;\n"
        "BEGIN\n  ReadInt(a[2]); Read(c); Read(c); ReadString(s);\n"
        "  WriteInt(a[2] + 1, 0); Write(c); WriteString(s); WriteLn\nEND T.\n"
    )
    r = run_source(src, "t.mod", stdin="41 xword rest\n")
    assert (r.status, r.stdout) == (0, "42word\n")  # ReadInt eats the blank after 41
