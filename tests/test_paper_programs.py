"""The paper's programs (programs/table1a.april, fig4a.april, ...) run through `april run --trace`
as a user would, at control periods of 4 ms and 28 ms (Table 1(a) also at 1 ms); behaviour is
measured from the trace CSV (docs/contract.md), the golden output and status from the files beside each
program (docs/testing.md), plus NAME.stderr, the expected standard error, which
tests/test_programs.py does not read.

Every (program, period) runs once per module: the fixture starts all runs at once on a pool of
two workers (the CI machine has two cores) and each test waits for the runs it reads.
See docs/paper_examples.md for what each program does and the figures measured.
"""

from __future__ import annotations

import csv
import io
import math
import os
import shlex
import subprocess
import sys
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

cell = pytest.importorskip("sim.cell")

REPO = Path(__file__).resolve().parents[1]
PROGRAMS = REPO / "programs"
PERIODS = (4, 28)
# Table 1(a) also at 1 ms, the fastest period (issue 4: the default gains are stable from 1 to
# 28 ms; bench/control.py times this run)
TABLE1A_PERIODS = (1, *PERIODS)
TIMEOUT_S = 300

# the contour and the hole in the world, mm (docs/workcell.md; sim/cell.py)
CONTOUR_Y0 = cell.CONTOUR_ORIGIN[1] * 1000.0
CONTOUR_Z0 = (cell.TABLE_TOP + cell.CONTOUR_BASE) * 1000.0
CORNERS = np.array(cell.PROFILE_Y[1:5]) * 1000.0  # y along the profile where a slope starts or ends
SLOPE = cell.CONTOUR_SLOPE_DEG
HOLE = (
    np.array(
        [
            cell.PLATE_CENTER[0] + cell.HOLE_OFFSET[0],
            cell.PLATE_CENTER[1] + cell.HOLE_OFFSET[1],
            cell.TABLE_TOP + cell.PLATE_SIZE[2],
        ]
    )
    * 1000.0
)
PLATE_THICKNESS = cell.PLATE_SIZE[2] * 1000.0

SPEC_COLUMNS = [
    "t",
    "x",
    "y",
    "z",
    "rx",
    "ry",
    "rz",
    "fx",
    "fy",
    "fz",
    "mx",
    "my",
    "mz",
    "d_RF",
    "d_LF",
    "d_RC",
    "d_LC",
    "d_RE",
    "d_LE",
    "us",
    "motion",
    "line",
]

# what runs, and at which periods (the golden output is checked at the period of NAME.args)
RUNS = {
    "table1a": TABLE1A_PERIODS,
    "table1b": PERIODS,
    "fig4a": PERIODS,
    "fig4b": PERIODS,
    "fig4c": (28,),
    "fig4d": (28,),
    "peg_in_hole": PERIODS,
    "guarded_approach": (28,),
    "overforce": PERIODS,
    "out_of_reach": (28,),
}
REPEATED = "peg_in_hole"  # run a second time at 28 ms for the determinism test


@dataclass
class Run:
    status: int
    stdout: str
    stderr: str
    trace: bytes  # the CSV file's bytes (b"" when none was written)

    def rows(self, motion: str | None = None) -> list[dict[str, str]]:
        rows = list(csv.DictReader(io.StringIO(self.trace.decode())))
        return [r for r in rows if motion is None or r["motion"] == motion]


def run_program(name: str, period: int, trace: Path) -> Run:
    """`april run` with the program's NAME.args, the period replaced, and --trace."""
    options = PROGRAMS / f"{name}.args"
    args = shlex.split(options.read_text()) if options.exists() else []
    if "--period" in args:
        i = args.index("--period")
        del args[i : i + 2]
    cmd = [
        sys.executable,
        "-m",
        "april_lang",
        "run",
        *args,
        "--period",
        str(period),
        "--trace",
        str(trace),
        f"{name}.april",
    ]
    env = dict(os.environ, PYTHONHASHSEED="0")
    # from the program's folder, as `april test` runs it: messages name the file NAME.april
    done = subprocess.run(cmd, cwd=PROGRAMS, capture_output=True, text=True, timeout=TIMEOUT_S, env=env)
    return Run(done.returncode, done.stdout, done.stderr, trace.read_bytes() if trace.exists() else b"")


class Runs:
    """All runs of the module, started at once on two workers; get() waits for one."""

    def __init__(self, tmp: Path):
        self.pool = ThreadPoolExecutor(max_workers=2)
        self.futures: dict[tuple[str, int, int], Future[Run]] = {}
        # the longest first, so the two workers finish together
        jobs = [(n, p, 0) for n, ps in RUNS.items() for p in ps] + [(REPEATED, 28, 1)]
        for name, period, copy in sorted(jobs, key=lambda j: j[0] not in ("fig4a", "table1a", "table1b")):
            trace = tmp / f"{name}_{period}_{copy}.csv"
            self.futures[(name, period, copy)] = self.pool.submit(run_program, name, period, trace)

    def get(self, name: str, period: int, copy: int = 0) -> Run:
        return self.futures[(name, period, copy)].result()

    def close(self) -> None:
        self.pool.shutdown(cancel_futures=True)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    r = Runs(tmp_path_factory.mktemp("paper_traces"))
    yield r
    r.close()


# ---------------------------------------------------------------- reading the trace


def column(rows: list[dict[str, str]], name: str) -> np.ndarray:
    return np.array([float(r[name]) if r[name] != "" else math.nan for r in rows])


def rotations(rows: list[dict[str, str]]) -> np.ndarray:
    """(n, 3, 3): the frame's rotation per row, R = Rz(rz)·Ry(ry)·Rx(rx) (docs/contract.md)."""
    a, b, c = (np.radians(column(rows, k)) for k in ("rx", "ry", "rz"))
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    return np.stack(
        [
            np.stack([cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa], axis=-1),
            np.stack([sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa], axis=-1),
            np.stack([-sb, cb * sa, cb * ca], axis=-1),
        ],
        axis=-2,
    )


def along_contour(rows: list[dict[str, str]]) -> np.ndarray:
    return column(rows, "y") - CONTOUR_Y0


def slope_at(y: np.ndarray) -> np.ndarray:
    """The surface's angle (deg, rising along +Y positive) at profile coordinate y (mm)."""
    up = (y > CORNERS[0]) & (y < CORNERS[1])
    down = (y > CORNERS[2]) & (y < CORNERS[3])
    return np.where(up, SLOPE, np.where(down, -SLOPE, 0.0))


def tilt_from_normal(rows: list[dict[str, str]], normal_deg: np.ndarray) -> np.ndarray:
    """Angle (deg) between the tool's +Z and the inward normal of a surface turned normal_deg about x."""
    z_axis = rotations(rows)[:, :, 2]
    a = np.radians(normal_deg)
    inward = np.stack([np.zeros_like(a), np.sin(a), -np.cos(a)], axis=-1)
    return np.degrees(np.arccos(np.clip(np.sum(z_axis * inward, axis=1), -1.0, 1.0)))


def line_of(name: str, text: str) -> int:
    """The source line of the program that contains text (exactly one)."""
    lines = [i for i, s in enumerate((PROGRAMS / f"{name}.april").read_text().splitlines(), 1) if text in s]
    assert len(lines) == 1, (name, text, lines)
    return lines[0]


def segments(rows: list[dict[str, str]], line: int) -> list[list[dict[str, str]]]:
    """The consecutive runs of rows traced on the given source line: one per call of that statement."""
    out: list[list[dict[str, str]]] = []
    previous = None
    for r in rows:
        here = int(r["line"]) == line
        if here and previous is not True:
            out.append([])
        if here:
            out[-1].append(r)
        previous = here
    return out


def rms(x: np.ndarray) -> float:
    return float(math.sqrt(np.mean(x**2)))


# ---------------------------------------------------------------- golden output, status, stderr


@pytest.mark.parametrize("name", sorted(RUNS))
def test_golden_output_at_the_args_period(runs, name):
    run = runs.get(name, 28)
    assert "Traceback" not in run.stderr, run.stderr
    assert run.stdout == (PROGRAMS / f"{name}.expected").read_text()
    status = PROGRAMS / f"{name}.status"
    assert run.status == (int(status.read_text()) if status.exists() else 0), run.stderr
    stderr = PROGRAMS / f"{name}.stderr"
    assert run.stderr == (stderr.read_text() if stderr.exists() else "")
    header = run.trace.decode().splitlines()[0].split(",")
    assert header[: len(SPEC_COLUMNS)] == SPEC_COLUMNS


TABLE_1 = {
    "table1a": [
        "ForceRef (PegTip);",
        "Speed (10.0);",
        "Fd:= ForceDef (0,0,fzd,0,0,0);",
        "CompMove(ForceSensor,PegTip,Target,Fd,Reached(Y));",
    ],
    "table1b": [
        "ProxDef (ToolRef);",
        "Speed (10.0);",
        "Dd:=DistanceDef (d,d,Und,Und,Und,Und);",
        "CompMove (ProxSensor,ToolRef,Target,Dd,Reached(Y));",
    ],
}


@pytest.mark.parametrize("name", sorted(TABLE_1))
def test_table_1_is_in_the_program_as_printed(name):
    """The paper's lines, consecutive and verbatim (the ';' after ForceDef put back)."""
    lines = [s.strip() for s in (PROGRAMS / f"{name}.april").read_text().splitlines()]
    first = lines.index(TABLE_1[name][0])
    assert lines[first : first + 4] == TABLE_1[name]


def test_the_misprint_of_table_1a_is_a_missing_semicolon():
    """As printed, Table 1(a) lacks the ';' after ForceDef(...): a compile error (exit 1), reported,
    as gm2 does, at the token where the ';' was due: the start of the CompMove line after it."""
    name = "table1a_misprint"
    done = subprocess.run(
        [sys.executable, "-m", "april_lang", "run", f"{name}.april"],
        cwd=PROGRAMS,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 1 == int((PROGRAMS / f"{name}.status").read_text())
    assert done.stdout == ""
    forcedef = line_of(name, "Fd:= ForceDef (0,0,fzd,0,0,0)")
    assert not (PROGRAMS / f"{name}.april").read_text().splitlines()[forcedef - 1].rstrip().endswith(";")
    first = done.stderr.splitlines()[0]
    assert first.startswith(f"{name}.april:{forcedef + 1}:3: error: ")
    assert "missing ';'" in first
    assert done.stderr == (PROGRAMS / f"{name}.stderr").read_text()
    assert "Traceback" not in done.stderr


def test_the_same_program_and_seed_give_the_same_output_and_trace(runs):
    first, second = runs.get(REPEATED, 28, 0), runs.get(REPEATED, 28, 1)
    assert first.stdout == second.stdout
    assert first.trace == second.trace and len(first.trace) > 10_000


# ---------------------------------------------------------------- Table 1(a): contact following


@pytest.mark.parametrize("period", TABLE1A_PERIODS)
def test_table1a_keeps_5_newtons_over_the_whole_profile(runs, period):
    run = runs.get("table1a", period)
    assert run.status == 0, run.stderr
    rows = runs.get("table1a", period).rows("CompMove")
    fz = column(rows, "fz")
    first = int(np.argmax(fz > 2.5))
    assert fz[first] > 2.5, "never touched"
    after = rows[first:]
    y = along_contour(after)
    near_corner = np.min(np.abs(y[:, None] - CORNERS[None, :]), axis=1) < 5.0
    on_slope = (slope_at(y) != 0.0) | near_corner
    err = fz[first:] - 5.0
    assert on_slope.sum() > 100 and (~on_slope).sum() > 100
    assert rms(err[~on_slope]) < 0.5, rms(err[~on_slope])
    assert rms(err[on_slope]) < 1.5, rms(err[on_slope])
    assert np.min(fz[first:]) > 1.0, "contact lost"
    assert y[0] < CORNERS[0] and y[-1] == pytest.approx(310.0, abs=0.6)
    assert rows[-1]["status"] == "EndReached"
    t = column(rows, "t")
    assert t[-1] - t[0] > 0.95 * 300.0 / 10.0  # the paper's Speed(10) over 300 mm of profile


# ---------------------------------------------------------------- Table 1(b): proximity following


@pytest.mark.parametrize("period", PERIODS)
def test_table1b_keeps_10_mm_without_touching(runs, period):
    run = runs.get("table1b", period)
    assert run.status == 0, run.stderr
    rows = run.rows("CompMove")
    d = 10.0
    rf, lf = column(rows, "d_RF"), column(rows, "d_LF")
    settled = int(np.argmax((np.abs(rf - d) < 1.0) & (np.abs(lf - d) < 1.0)))
    assert settled > 0 and along_contour(rows[settled : settled + 1])[0] < CORNERS[0]
    e = np.concatenate([rf[settled:] - d, lf[settled:] - d])
    assert not np.isnan(e).any(), "lost the echo"
    assert rms(e) < 1.0, rms(e)
    assert np.nanmin(np.concatenate([rf, lf])) > 3.0
    # never touched, and the empty gripper's inertia under 1 N all along (Table 1(b)'s goal):
    # the default C's change per second is bounded (runtime/proximity_bounds.py); before, the
    # turn at a corner's reading jump and the start read up to 2.2 N at 1 and 4 ms
    force = np.linalg.norm(np.stack([column(rows, k) for k in ("fx", "fy", "fz")], axis=1), axis=1)
    assert np.max(force) < 1.0, np.max(force)
    assert along_contour(rows[-1:])[0] == pytest.approx(300.0, abs=0.6)
    assert rows[-1]["status"] == "EndReached"


# ---------------------------------------------------------------- Fig. 4a, 4b, 4c, 4d


@pytest.mark.parametrize("period", PERIODS)
def test_fig4a_ends_each_settled_segment_normal_to_the_surface(runs, period):
    run = runs.get("fig4a", period)
    assert run.status == 0, run.stderr
    rows = run.rows("CompMove")
    settles = segments(rows, line_of("fig4a", "After(Settle)"))
    assert len(settles) == 5
    normals = []
    for seg in settles:
        last = [r for r in seg if float(r["t"]) >= float(seg[-1]["t"]) - 0.5]  # the last 0.5 s
        y = along_contour(last)
        tilt = tilt_from_normal(last, slope_at(y))
        assert np.mean(tilt) < 5.0, (period, float(np.mean(y)), float(np.mean(tilt)))
        normals.append(float(slope_at(y[-1:])[0]))
    assert normals == [0.0, SLOPE, 0.0, -SLOPE, 0.0]  # a segment ends on every face
    assert np.min(column(rows, "fz")[column(rows, "t") > float(settles[0][0]["t"])]) > 2.0  # contact kept


@pytest.mark.parametrize("period", PERIODS)
def test_fig4b_keeps_contact_and_its_orientation(runs, period):
    run = runs.get("fig4b", period)
    assert run.status == 0, run.stderr
    rows = run.rows("CompMove")
    rot = rotations(rows)
    turn = np.einsum("ij,nik->njk", rot[0], rot)  # R0ᵀ·R
    angle = np.degrees(np.arccos(np.clip((np.trace(turn, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)))
    assert np.max(angle) < 1.0, np.max(angle)
    fz = column(rows, "fz")
    first = int(np.argmax(fz > 2.5))
    assert np.min(fz[first:]) > 1.0, "contact lost"
    y = along_contour(rows)
    assert y[-1] == pytest.approx(310.0, abs=0.6) and y[first] < CORNERS[0]


def test_fig4c_turns_the_sharp_peg_normal_to_the_surface(runs):
    run = runs.get("fig4c", 28)
    assert run.status == 0, run.stderr
    rows = run.rows("CompMove")
    settles = segments(rows, line_of("fig4c", "After(Settle)"))
    assert len(settles) == 2  # flat start and up-slope (not over the top: docs/paper_examples.md)
    for seg in settles:
        last = [r for r in seg if float(r["t"]) >= float(seg[-1]["t"]) - 0.5]
        tilt = tilt_from_normal(last, slope_at(along_contour(last)))
        assert np.mean(tilt) < 5.0, float(np.mean(tilt))
    assert float(slope_at(along_contour(settles[1][-1:]))[0]) == SLOPE


def test_fig4d_follows_with_rf_and_lf_and_turns_with_the_slopes(runs):
    run = runs.get("fig4d", 28)
    assert run.status == 0, run.stderr
    rows = run.rows("CompMove")
    rf, lf = column(rows, "d_RF"), column(rows, "d_LF")
    y = along_contour(rows)
    later = y > 30.0  # once settled from the approach
    assert rms(np.concatenate([rf[later] - 15.0, lf[later] - 15.0])) < 1.5  # at Speed(20): twice 1(b)'s
    # on the middle of each slope the gripper stands normal to it
    mid = np.abs(y - 0.5 * (CORNERS[0] + CORNERS[1])) < 10.0
    mid_down = np.abs(y - 0.5 * (CORNERS[2] + CORNERS[3])) < 10.0
    for where, normal in ((mid, SLOPE), (mid_down, -SLOPE)):
        chosen = [r for r, m in zip(rows, where, strict=True) if m]
        assert np.mean(tilt_from_normal(chosen, np.full(len(chosen), normal))) < 3.0


# ---------------------------------------------------------------- guarded motions, insertion


@pytest.mark.parametrize("period", PERIODS)
def test_peg_in_hole_approaches_without_contact_and_reaches_the_bottom(runs, period):
    run = runs.get("peg_in_hole", period)
    assert run.status == 0, run.stderr
    rows = run.rows("CompMove")
    approach = segments(rows, line_of("peg_in_hole", "CompMove(ProxSensor"))
    insertion = segments(rows, line_of("peg_in_hole", "CompMove(ForceSensor"))
    assert len(approach) == 1 and len(insertion) == 1
    prox = approach[0]
    # the approach: no contact (past its start, whose acceleration the sensor reads as ~1.7 N);
    # it ends with the end of the gripper ~30 mm over the plate, the tip 5 mm over it
    t = column(prox, "t")
    assert np.max(np.abs(column(prox, "fz"))[t > t[0] + 0.2]) < 1.0
    assert np.min(column(prox, "z")) > HOLE[2] + 2.0
    assert abs(float(column(prox[-1:], "d_RF")[0]) - 30.0) < 2.0
    # the insertion: the tip (the trace's pose is PegTip's) goes down the hole's axis to the table
    ins = insertion[0]
    x, y, z = (column(ins, k) for k in ("x", "y", "z"))
    assert z[-1] <= HOLE[2] - PLATE_THICKNESS + 0.5, z[-1] - HOLE[2]
    assert np.max(np.hypot(x - HOLE[0], y - HOLE[1])[z < HOLE[2]]) < 0.4
    assert ins[-1]["status"] == "EndForce" and float(ins[-1]["fz"]) > 2.5


def test_guarded_approach_ends_on_force_above(runs):
    run = runs.get("guarded_approach", 28)
    rows = run.rows("CompMove")
    assert rows[-1]["status"] == "EndForce"
    fz = column(rows, "fz")
    assert 3.0 <= fz[-1] < 6.0
    assert np.all(np.abs(fz[:-3]) < 3.0)  # free space until the last periods
    # before contact the default law's landing (runtime/landing.py): fast through free space,
    # the last LANDING_MARGIN at k33·fzd, k33 the gain the loop model advises for the stiffest
    # contact the arm can meet (the default law's prior)
    from april_lang.runtime import landing, stability
    from sim.simcell import ROBOT_COMPLIANCE

    k = stability.advised_gain(
        stability.LoopParameters(0.028, load_mass=0.7328820031075731, inertia_window=8),
        1.0 / ROBOT_COMPLIANCE / 1000.0,
    )
    t, z = column(rows, "t"), column(rows, "z")
    fzd = float(rows[-1]["fz_d"]) if rows[-1].get("fz_d") else 5.0
    speed = -np.diff(z) / np.diff(t)
    free = (fz[1:] < 0.5) & (t[1:] > t[0] + 0.3)
    gap = z[1:] - z[-1]  # mm above where the motion ended (a few hundredths into the block)
    assert np.max(speed[free]) > 10 * k * fzd
    last = free & (gap < landing.LANDING_MARGIN - 0.1) & (gap > 0.1)
    assert np.median(speed[last]) == pytest.approx(k * fzd, rel=0.3)


# ---------------------------------------------------------------- safety stops


@pytest.mark.parametrize("period", PERIODS)
def test_80_newtons_stops_with_overforce(runs, period):
    run = runs.get("overforce", period)
    assert run.status == 4
    assert "OverForce" in run.stderr.splitlines()[0]
    rows = run.rows()
    fz = column(rows, "fz")
    assert fz.max() > 40.0
    assert np.max(np.abs(fz)) <= 58.8 * 1.10
    assert rows[-1]["status"] == "OverForce"
    assert run.stdout == (PROGRAMS / "overforce.expected").read_text()  # the last line never printed


def test_out_of_reach_fails_before_moving(runs):
    run = runs.get("out_of_reach", 28)
    assert run.status == 4
    line = line_of("out_of_reach", "Move(Trans(2500")
    where = f"out_of_reach.april:{line}:3"
    assert run.stderr.splitlines()[0].startswith(f"{where}: runtime error: OutOfReach")
    assert run.rows() == []  # not one control period: the arm never moved
    assert run.trace.decode().startswith("t,x,y,z")
