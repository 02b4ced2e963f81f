"""Example programs: every programs/NAME.april that has a golden output NAME.expected is run with
`april run` and its standard output compared byte for byte.

Beside a program, optional files say how to run it (see docs/testing.md):
    NAME.args    extra `april run` options on one line, e.g. `--seed 1 --period 4`
    NAME.status  the expected exit status (default 0)
    NAME.stdin   standard input
Programs with options run as a subprocess through the real command line; the others in-process.
"""

from __future__ import annotations

import shlex
from pathlib import Path

import pytest

from tests.conformance.runner import read_optional, run_april

PROGRAMS_DIR = Path(__file__).resolve().parents[1] / "programs"
PROGRAMS = sorted(p for p in PROGRAMS_DIR.glob("*.april") if p.with_suffix(".expected").exists())


def test_hello_exists():
    """README's first command runs programs/hello.april."""
    assert (PROGRAMS_DIR / "hello.april").exists()
    assert (PROGRAMS_DIR / "hello.expected").exists()


@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.stem)
def test_program_golden_output(path: Path):
    args = shlex.split(read_optional(path.with_suffix(".args")))
    status = int(read_optional(path.with_suffix(".status"), "0").strip())
    outcome = run_april(path, stdin=read_optional(path.with_suffix(".stdin")), args=args)
    assert "Traceback" not in outcome.stderr, outcome.stderr
    assert outcome.stdout == path.with_suffix(".expected").read_text()
    assert outcome.status == status, outcome.stderr
