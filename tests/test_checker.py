"""The checker: each class of compile error is reported with its position, several per file,
without cascades; and valid programs pass (the conformance suite covers more of those)."""

from __future__ import annotations

import pytest

from april_lang.driver import check_source
from april_lang.errors import CompileErrors


def errors_of(body: str, decls: str = "", imports: str = "FROM InOut IMPORT WriteInt, WriteLn;") -> list:
    src = f"MODULE T;\n{imports}\n{decls}\nBEGIN\n{body}\nEND T.\n"
    with pytest.raises(CompileErrors) as info:
        check_source(src, "t.mod")
    return [(d.pos.line, d.pos.col, d.message) for d in info.value.diagnostics]


def ok(body: str, decls: str = "", imports: str = "FROM InOut IMPORT WriteInt, WriteLn;") -> None:
    check_source(f"MODULE T;\n{imports}\n{decls}\nBEGIN\n{body}\nEND T.\n", "t.mod")


def test_undeclared_identifier_with_position():
    [(line, col, msg)] = errors_of("  x := 1")
    assert (line, col) == (5, 3)
    assert "undeclared" in msg and "x" in msg


def test_type_mismatch_names_both_types():
    [(line, col, msg)] = errors_of("  b := 1", "VAR b: BOOLEAN;")
    assert line == 5 and "BOOLEAN" in msg and "integer" in msg.lower()


def test_integer_cardinal_mixing_is_an_error_but_constants_mix():
    [(_, _, msg)] = errors_of("  i := i + c", "VAR i: INTEGER; c: CARDINAL;")
    assert "INTEGER" in msg and "CARDINAL" in msg
    ok("  i := i + 1; c := c + 1; i := c; c := i", "VAR i: INTEGER; c: CARDINAL;")


def test_integer_constant_where_real_expected_but_not_variable():
    ok("  r := 2; r := r * 3", "VAR r: REAL;")
    [(_, _, msg)] = errors_of("  r := i", "VAR r: REAL; i: INTEGER;")
    assert "REAL" in msg and "INTEGER" in msg


def test_wrong_argument_count():
    [(line, col, msg)] = errors_of("  WriteInt(1)")
    assert (line, col) == (5, 3) and "2 arguments" in msg and "found 1" in msg


def test_assignment_to_constant():
    [(_, _, msg)] = errors_of("  N := 3", "CONST N = 2;")
    assert "constant" in msg and "N" in msg


def test_var_argument_must_be_a_variable():
    [(line, col, msg)] = errors_of("  P(1 + 2)", "PROCEDURE P(VAR x: INTEGER); BEGIN x := 0 END P;")
    assert (line, col) == (5, 5) and "variable" in msg


def test_unknown_module_and_unknown_name():
    errs = errors_of("", imports="FROM Nowhere IMPORT X; FROM InOut IMPORT Nothing;")
    msgs = [m for _, _, m in errs]
    assert any("unknown module Nowhere" in m for m in msgs)
    assert any("does not export Nothing" in m for m in msgs)


def test_return_misuse():
    errs = errors_of("", "PROCEDURE F(): INTEGER; BEGIN RETURN END F;\nPROCEDURE P; BEGIN RETURN 1 END P;")
    msgs = [m for _, _, m in errs]
    assert any("must return a value" in m for m in msgs)
    assert any("not a function" in m for m in msgs)


def test_exit_outside_loop():
    [(line, col, msg)] = errors_of("  EXIT")
    assert (line, col) == (5, 3) and "EXIT" in msg


def test_several_errors_without_cascade():
    errs = errors_of("  x := 1;\n  y := z + 1;\n  b := 3", "VAR b: BOOLEAN;")
    # x, y and z are undeclared; the bad z + 1 and the bad y := ... report nothing more
    assert [line for line, _, _ in errs] == [5, 6, 6, 7]
    assert len([m for _, _, m in errs if "undeclared" in m]) == 3


def test_function_result_unused_and_proper_procedure_in_expression():
    errs = errors_of("  F; i := WriteLn()", "VAR i: INTEGER;\nPROCEDURE F(): INTEGER; BEGIN RETURN 1 END F;")
    msgs = [m for _, _, m in errs]
    assert any("result of function F" in m for m in msgs)
    assert any("returns no value" in m for m in msgs)


def test_new_needs_allocate_from_storage():
    decls = "TYPE P = POINTER TO INTEGER; VAR p: P;"
    [(_, _, msg)] = errors_of("  NEW(p)", decls)
    assert "ALLOCATE" in msg
    ok("  NEW(p); p^ := 1; DISPOSE(p)", decls, imports="FROM Storage IMPORT ALLOCATE, DEALLOCATE;")


def test_string_assignment_fits_or_not():
    ok('  s := "abcd"; c := "x"', "VAR s: ARRAY [0..3] OF CHAR; c: CHAR;")
    [(_, _, msg)] = errors_of('  s := "abcde"', "VAR s: ARRAY [0..3] OF CHAR;")
    assert "string of length 5" in msg


def test_constant_index_and_subrange_out_of_range():
    errs = errors_of("  a[10] := 1; s := 7", "VAR a: ARRAY [0..9] OF INTEGER; s: [1..5];")
    msgs = [m for _, _, m in errs]
    assert any("index 10" in m for m in msgs)
    assert any("out of the range" in m for m in msgs)


def test_constant_folding_and_case_labels():
    ok("  CASE i OF N: | N + 1 .. 2 * N: ELSE END", "CONST N = 3; VAR i: INTEGER;")
    [(_, _, msg)] = errors_of("  CASE i OF 1: | 1: END", "VAR i: INTEGER;")
    assert "twice" in msg


def test_for_and_conditions():
    [(_, _, msg)] = errors_of("  IF i THEN END", "VAR i: INTEGER;")
    assert "BOOLEAN" in msg
    [(_, _, msg)] = errors_of("  FOR r := 1 TO 2 DO END", "VAR r: REAL;")
    assert "ordinal" in msg


def test_pointer_forward_reference_and_records():
    decls = "TYPE L = POINTER TO N; N = RECORD v: INTEGER; next: L END; VAR l: L;"
    ok("  IF l # NIL THEN l^.v := 1; l := l^.next END", decls)
    [(_, _, msg)] = errors_of("  l^.w := 1", decls)
    assert "no field w" in msg


def test_local_procedure_cannot_be_assigned():
    decls = (
        "TYPE F = PROCEDURE (INTEGER); VAR f: F;\nPROCEDURE Outer; PROCEDURE In(x: INTEGER); BEGIN END In;\n"
        "BEGIN f := In END Outer;"
    )
    [(_, _, msg)] = errors_of("", decls)
    assert "local procedure" in msg


def test_native_module_checks_and_unions():
    imports = (
        "FROM Robot IMPORT CompMove, ForceSensor, ProxSensor, ForceDef, DistanceDef, After;\n"
        "FROM Frames IMPORT Null;"
    )
    ok("  CompMove(ForceSensor, Null(), Null(), ForceDef(0, 0, 5, 0, 0, 0), After(1.0))", imports=imports)
    [(line, col, msg)] = errors_of(
        "  CompMove(ProxSensor, Null(), Null(), ForceDef(0, 0, 5, 0, 0, 0), After(1.0))", imports=imports
    )
    assert (line, col) == (6, 40) and "DISTANCES" in msg
    [(_, _, msg)] = errors_of("  CompMove(ForceSensor, Null(), Null(), 5, After(1.0))", imports=imports)
    assert "SETPOINT" in msg


def test_read_only_native_variable():
    [(_, _, msg)] = errors_of("  Done := TRUE", imports="FROM InOut IMPORT Done;")
    assert "read-only" in msg
