"""Conformance: every tests/conformance/NAME.mod must print exactly what GNU Modula-2 printed for it
(NAME.expected, made by tests/conformance/regen.sh; see docs/testing.md)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conformance.runner import check_april, read_optional, run_april

HERE = Path(__file__).resolve().parent / "conformance"
PROGRAMS = sorted(HERE.glob("*.mod"))


def test_suite_is_complete():
    assert len(PROGRAMS) >= 45
    missing = [p.name for p in PROGRAMS if not p.with_suffix(".expected").exists()]
    assert not missing, f"no golden output for {missing}: run tests/conformance/regen.sh"


@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.stem)
def test_program_output_matches_gm2(path: Path):
    expected = path.with_suffix(".expected").read_text()
    outcome = run_april(path, stdin=read_optional(path.with_suffix(".stdin")))
    assert "Traceback" not in outcome.stderr, outcome.stderr
    assert outcome.stderr == "", f"unexpected diagnostics:\n{outcome.stderr}"
    assert outcome.stdout == expected
    assert outcome.status == 0


@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.stem)
def test_check_accepts_program(path: Path):
    """`april check` passes every conformance program without a word."""
    outcome = check_april(path)
    assert (outcome.status, outcome.stderr) == (0, ""), outcome.stderr
