"""The skills library programs/Skills.def + Skills.mod, used by programs/contour_skill.april and
programs/assembly_skill.april: their golden output is checked by tests/test_programs.py; here what
the skills did is checked from the trace, so that the check holds when the control gains change
and the goldens are regenerated.

The trace's `line` column names the statement that started each motion; for the skills' motions
that is a line of Skills.mod (the module the motion is written in), written Skills.mod:LINE.
"""

from __future__ import annotations

import csv
import io
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from april_lang.golden import run_program
from april_lang.runtime.trace_line import source_line

PROGRAMS = Path(__file__).resolve().parents[1] / "programs"
SKILLS = (PROGRAMS / "Skills.mod").read_text().splitlines()


@pytest.fixture(scope="module")
def traces(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("skills")

    def run(name: str):
        trace = tmp / f"{name}.csv"
        args = [*(PROGRAMS / f"{name}.args").read_text().split(), "--trace", str(trace)]
        outcome = run_program(PROGRAMS / f"{name}.april", args, subprocess_=True)
        assert outcome.status == 0, outcome.stderr
        return list(csv.DictReader(io.StringIO(trace.read_text())))

    with ThreadPoolExecutor(2) as pool:
        futures = {n: pool.submit(run, n) for n in ("contour_skill", "assembly_skill")}
        return {n: f.result() for n, f in futures.items()}


def column(rows: list[dict[str, str]], name: str) -> np.ndarray:
    return np.array([float(r[name]) if r[name] else np.nan for r in rows])


def motion(rows: list[dict[str, str]], kind: str, fz_d: str) -> list[dict[str, str]]:
    return [r for r in rows if r["motion"] == kind and r["fz_d"] == fz_d]


def test_motions_are_traced_at_the_lines_of_the_skills_module(traces):
    for rows in traces.values():
        for r in rows:
            file, line = source_line(r["line"])
            assert file == "Skills.mod" and r["motion"] in SKILLS[line - 1], (r["motion"], r["line"])


MAIN = """MODULE Main;
FROM Frames IMPORT Shift;
FROM Robot IMPORT Here, MoveS;
IMPORT Step;
BEGIN
  MoveS(Shift(Here(), 0.0, 0.0, -5.0));
  Step.Down;
  MoveS(Shift(Here(), 0.0, 0.0, -5.0))
END Main.
"""
STEP_DEF = "DEFINITION MODULE Step;\nPROCEDURE Down;\nEND Step.\n"
STEP_MOD = """IMPLEMENTATION MODULE Step;
FROM Frames IMPORT Shift;
FROM Robot IMPORT Here, MoveS;
PROCEDURE Down;
BEGIN
  MoveS(Shift(Here(), 0.0, 0.0, -5.0))
END Down;
END Step.
"""


def test_the_line_names_the_module_only_where_the_motion_is_in_one(tmp_path):
    """The program's lines stay numbers (as before modules had files in the trace); a motion in
    Step.mod, called from the program, is Step.mod:6, and the program's next motion its own line."""
    (tmp_path / "main.april").write_text(MAIN)
    (tmp_path / "Step.def").write_text(STEP_DEF)
    (tmp_path / "Step.mod").write_text(STEP_MOD)
    outcome = run_program(tmp_path / "main.april", ["--trace", "t.csv"], subprocess_=True)
    assert outcome.status == 0, outcome.stderr
    rows = list(csv.DictReader(io.StringIO((tmp_path / "t.csv").read_text())))
    assert list(dict.fromkeys(r["line"] for r in rows)) == ["6", "Step.mod:6", "8"]


@pytest.mark.parametrize(("force", "travel"), [(5.0, 300.0), (10.0, 100.0)])
def test_follow_contour_presses_with_the_force_asked_and_gets_there(traces, force, travel):
    rows = motion(traces["contour_skill"], "CompMove", f"{force:.3f}")
    assert rows and rows[-1]["status"] == "EndReached"
    fz, y = column(rows, "fz"), column(rows, "y")
    touching = fz > 0.3 * force
    assert touching.mean() > 0.8, "in contact most of the way"
    assert abs(np.median(fz[touching]) - force) < 0.2 * force
    assert abs(np.ptp(y) - travel) < 5.0


def test_insert_peg_goes_down_the_hole_and_stops_on_the_bottom(traces):
    rows = traces["assembly_skill"]
    approach = [r for r in rows if r["motion"] == "CompMove" and r["fz_d"] == ""]
    insertion = motion(rows, "CompMove", "5.000")
    assert approach[-1]["status"] == "EndReached" and insertion[-1]["status"] == "EndForce"
    z = column(insertion, "z")
    assert z[0] - z[-1] > 20.0, "at least the plate's thickness down"
    x, y = column(insertion, "x"), column(insertion, "y")
    assert np.ptp(x[-10:]) < 0.5 and np.ptp(y[-10:]) < 0.5, "at rest on the axis at the end"
    assert column(insertion, "fz")[-1] > 3.0, "pressing on the bottom"
