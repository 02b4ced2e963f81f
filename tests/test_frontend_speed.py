"""What makes the front end fast on large programs, held to what it must keep doing
(bench/frontend.py measures the speed): the garbage collector paused while the parser, checker
and compiler run and enabled again after, and the compiler's constant table found by a dict
giving the indices Program.constant's search gives."""

from __future__ import annotations

import gc
import random

import pytest

from april_lang.checker import Checker
from april_lang.chunk import Program
from april_lang.compiler import Compiler, compile_program
from april_lang.errors import CompileErrors
from april_lang.parser import parse_module

PROCEDURE = """PROCEDURE P{k}(a: INTEGER): INTEGER;
  VAR s: INTEGER; v: ARRAY [0..3] OF REAL;
BEGIN
  s := a MOD 7; v[1] := FLOAT(s) * 0.5;
  IF s > 3 THEN s := s + {k} ELSE s := 0 END;
  RETURN s
END P{k};
"""


def program(count: int) -> str:
    procedures = "".join(PROCEDURE.format(k=k) for k in range(count))
    return f"MODULE Many;\nVAR x: INTEGER;\n{procedures}BEGIN\n  x := P0(1)\nEND Many.\n"


@pytest.fixture
def collections():
    """The collections the garbage collector makes while a test runs, by generation."""
    made: list[int] = []

    def count(phase, info):
        if phase == "start":
            made.append(info["generation"])

    gc.callbacks.append(count)
    yield made
    gc.callbacks.remove(count)


def made_without_collection(collections: list[int], phase):
    """phase's result, after checking that no collection ran while it ran (though it makes
    thousands of objects) and that the collector runs again after it."""
    gc.collect()
    collections.clear()
    result = phase()
    assert collections == []
    assert gc.isenabled()
    return result


def test_the_collector_is_paused_in_each_phase_and_runs_again_after(collections):
    text = program(60)
    checker = Checker()
    tree = made_without_collection(collections, lambda: parse_module(text))
    info = made_without_collection(collections, lambda: checker.check_module(tree))
    made_without_collection(collections, lambda: compile_program(tree, info, "many.april", text))
    gc.collect()
    assert collections  # the counter sees collections when there are some


def test_the_collector_runs_again_after_errors_and_stays_paused_when_it_was(collections):
    with pytest.raises(CompileErrors):
        parse_module("MODULE Bad; BEGIN x := END Bad.")
    with pytest.raises(CompileErrors):
        Checker().check_module(parse_module("MODULE Bad; BEGIN x := 1 END Bad."))
    assert gc.isenabled()
    gc.disable()
    try:
        parse_module(program(2))
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_the_constant_index_gives_the_indices_of_program_constant():
    """The same values, in the same order, through Compiler.constant and Program.constant (a
    search of the constants): the same indices; constants appended directly (as shapes and CASE
    tables are) are found too."""
    rng = random.Random(17)
    nan = float("nan")  # one object, as a constant's folded value is (a search never shares it)
    kinds = [
        lambda: rng.randint(-3, 3),
        lambda: rng.choice([0.0, -0.0, 1.5, nan, float("inf")]),
        lambda: rng.choice(["", "a", "ab", "P1"]),
        lambda: rng.choice([True, False]),
        lambda: None,
        lambda: rng.choice([(1, 2), (1.0, 2), ("A", (1,)), ("A", [0, 0]), (nan, 1)]),
        lambda: [rng.randint(0, 1)],
    ]
    compiler = Compiler(Checker().check_module(parse_module("MODULE E; END E.")), "e.april", "")
    reference = Program("E", "e.april", "")
    for _ in range(3000):
        value = rng.choice(kinds)()
        if rng.random() < 0.05:  # appended directly
            compiler.prog.constants.append(value)
            reference.constants.append(value)
            continue
        assert compiler.constant(value) == reference.constant(value), value
    assert len(compiler.prog.constants) == len(reference.constants)
