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
    assert "f_overflow('I'" in out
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
