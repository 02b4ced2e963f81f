"""The VM through the command line: `april disasm --python` (what each procedure is translated into)
and the resource bounds of a run (docs/contract.md, april run)."""

from __future__ import annotations

import io
import re
from pathlib import Path

from april_lang import cli

FIB = """MODULE F;
FROM InOut IMPORT WriteInt, WriteLn;
PROCEDURE Fib(n: INTEGER): INTEGER;
BEGIN
  IF n < 2 THEN RETURN n END;
  RETURN Fib(n - 1) + Fib(n - 2)
END Fib;
BEGIN
  WriteInt(Fib(10), 0); WriteLn
END F.
"""


def write(tmp_path: Path, text: str, name: str = "p.april") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def main(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(list(argv), out, err, io.StringIO(""))
    return status, out.getvalue(), err.getvalue()


def test_disasm_python_shows_the_translation_of_each_procedure(tmp_path):
    status, out, _ = main("disasm", "--python", write(tmp_path, FIB))
    assert status == 0
    assert out.startswith("== module body F (code 0")
    assert "== procedure Fib (code 1, level 1, 1 slots params=val) ==" in out
    assert "def P1(v0):" in out and "def P0():" in out
    assert "    6| RETURN Fib(n - 1) + Fib(n - 2)" in out
    # the overflow check of n - 1 stays in the translation, marked with its APRIL position
    assert "f_wide('I'" in out
    assert any(line.rstrip().endswith("# 6:10") for line in out.splitlines())


def test_disasm_python_is_valid_python_and_bytecode_listing_is_unchanged(tmp_path):
    path = write(tmp_path, FIB)
    _, listing, _ = main("disasm", path)
    assert "CALL            1 (Fib) argc=1" in listing and "def P1" not in listing
    _, python, _ = main("disasm", "--python", path)
    code = [
        re.sub(r"\s+# \d+:\d+$", "", line)
        for line in python.splitlines()
        if not line.startswith("==") and not re.match(r"^\s*\d+\| ", line)
    ]
    compile("\n".join(code), "<disasm --python>", "exec")


LOOPING = """MODULE L;
FROM InOut IMPORT WriteString, WriteLn;
VAR i: INTEGER;
BEGIN
  WriteString("start"); WriteLn;
  i := 0;
  LOOP i := (i + 1) MOD 100 END
END L.
"""


def test_max_instructions_stops_an_endless_loop_with_a_runtime_error(tmp_path):
    path = write(tmp_path, LOOPING)
    status, out, err = main("run", "--max-instructions", "100000", path)
    assert status == 3 and out == "start\n"
    assert err.startswith(
        f"{path}:7:3: runtime error: the run reached the --max-instructions limit of 100000"
    )
    assert "in L (module body)" in err and "Traceback" not in err


def test_max_instructions_bounds_recursion_and_lets_a_short_run_finish(tmp_path):
    path = write(tmp_path, FIB.replace("Fib(10)", "Fib(60)"))
    status, _, err = main("run", "--max-instructions", "50000", path)
    assert status == 3 and "runtime error: the run reached the --max-instructions limit of 50000" in err
    assert "in Fib at" in err
    status, out, err = main("run", "--max-instructions", "50000", write(tmp_path, FIB, "short.april"))
    assert (status, out, err) == (0, "55\n", "")


def test_max_instructions_must_be_positive(tmp_path):
    status, _, err = main("run", "--max-instructions", "0", write(tmp_path, FIB))
    assert status == 2 and "--max-instructions must be a positive number" in err


def long_program(statements: int, fault_at: int | None = None) -> str:
    """A body of many IF statements (and a procedure as long), past what one host function holds."""
    body = []
    for k in range(statements):
        body.append(f"  a := a + {k % 7}; IF a MOD 3 = 0 THEN b := b + 1 END;")
        if k == fault_at:
            body.append("  b := b DIV (a - a);")
    stmts = "\n".join(body)
    return (
        "MODULE Long;\nFROM InOut IMPORT WriteInt, WriteLn;\nVAR a, b: INTEGER;\n"
        f"PROCEDURE P(n: INTEGER): INTEGER;\nVAR a, b: INTEGER;\nBEGIN\n  a := n; b := 0;\n{stmts}\n"
        "  RETURN a + b\nEND P;\n"
        f"BEGIN\n  a := 0; b := 0;\n{stmts}\n"
        "  WriteInt(a, 0); WriteInt(b, 6); WriteInt(P(1), 8); WriteLn\nEND Long.\n"
    )


def expected_long(statements: int, a: int = 0) -> tuple[int, int]:
    b = 0
    for k in range(statements):
        a += k % 7
        if a % 3 == 0:
            b += 1
    return a, b


def test_a_long_body_is_cut_into_parts_and_runs_the_same(tmp_path):
    from april_lang.driver import Output, compile_source, make_context
    from april_lang.vm import Machine

    src = long_program(1500)
    prog = compile_source(src, "long.april")
    machine = Machine(prog, make_context(Output(io.StringIO()), io.StringIO()))
    assert machine.sources[0].count("\ndef P0_") >= 2 and machine.sources[1].count("\ndef P1_") >= 2
    status, out, err = main("run", write(tmp_path, src))
    a, b = expected_long(1500)
    pa, pb = expected_long(1500, 1)
    assert (status, err) == (0, "") and out == f"{a}{b:6d}{pa + pb:8d}\n"


def test_a_fault_in_a_later_part_has_its_position_and_one_call(tmp_path):
    src = long_program(1500, fault_at=1400)
    path = write(tmp_path, src)
    status, _, err = main("run", path)
    lines = src.splitlines()
    body = lines.index("BEGIN", lines.index("END P;"))
    line = lines.index("  b := b DIV (a - a);", body) + 1  # the body runs first: its copy faults
    assert status == 3 and err.startswith(f"{path}:{line}:8: runtime error: division by zero"), err
    chain = [text for text in err.splitlines() if text.startswith("  in ")]
    assert chain == [f"  in Long (module body) at {path}:{line}:8"], chain
