"""Safety (issue 10): what the wrist sensor really bears stays within its rating, stops relieve the
load, a motion may leave a load it relieves, bad arguments never reach the arm, and SIGTERM/SIGHUP
end a motion as Ctrl-C does.

The load is read from the simulator's public interface: SimCell.true_wrench(), the wrench the
sensor bears (beside read_force(), what it reads, clipped at its rating), sampled every servo
tick by a recorder around the real cell. One SimCell for the module."""

from __future__ import annotations

import csv
import io
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from april_lang import cli
from april_lang.runtime import approach, frames, motions
from april_lang.runtime.errors import RuntimeFault, SafetyStop
from april_lang.runtime.over_force import RATED
from april_lang.runtime.robot import Robot
from april_lang.runtime.values import UND, Force, Reached, Sensor, Status

simcell = pytest.importorskip("sim.simcell")

DOWN = (0.0, 180.0, 0.0)  # the tool's +Z down


class LoadRecorder:
    """The real cell, with the true wrench on the sensor recorded after every servo tick."""

    def __init__(self, cell):
        self.cell = cell
        self.loads: list[np.ndarray] = []

    def __getattr__(self, name):
        return getattr(self.cell, name)

    def step(self, dt: float) -> None:
        for _ in range(max(int(round(dt / self.cell.tick)), 0)):
            self.cell.step(self.cell.tick)
            self.loads.append(self.cell.true_wrench())


@pytest.fixture(scope="module")
def cell():
    c = simcell.SimCell(seed=0)
    yield c
    c.close()


def fresh(cell, period_ms: int = 28) -> tuple[Robot, LoadRecorder]:
    cell.reset_joints(cell.arm_model().ready)
    cell.equip("peg")
    cell.step(0.05)
    rec = LoadRecorder(cell)
    robot = Robot(rec, period_ms=period_ms)
    robot.tool(robot.peg_tip())
    return robot, rec


def above(robot: Robot, name: str, y_mm: float, height_mm: float) -> np.ndarray:
    """The tool pointing down over a point of a named object, height_mm above its frame."""
    c = robot.obj(name)
    p = c[:3, 3] + c[:3, :3] @ np.array([0.0, y_mm, height_mm])
    return frames.trans(*p, *DOWN)


def assert_within_rating(loads: list[np.ndarray], period_ticks: int) -> None:
    """No component of the true load passes the rating by more than one period's growth of it
    (the most it grew over any one control period of the motion)."""
    load = np.abs(np.array(loads))
    growth = np.max(load[period_ticks:] - load[:-period_ticks], axis=0)
    peak = load.max(axis=0)
    assert np.all(peak <= RATED + np.maximum(growth, 0.0)), (peak / RATED, growth)


START_Y = {"contour": 10.0, "plate": 40.0}  # on the contour's flat start; on the plate, off the hole


# At the paper's 28 ms period and at 1 ms, where one period's growth is least: there a rigid
# (steel) contact met at 500 mm/s would load the sensor to 3.5x its rating before any stop
# could act (the arm's momentum on the contact's spring); the motion arrives at the impact speed
# instead (april_lang/runtime/approach.py), and the bound holds.
@pytest.mark.parametrize("speed, period_ms", [(10.0, 28), (100.0, 28), (500.0, 28), (100.0, 1), (500.0, 1)])
@pytest.mark.parametrize("target", ["contour", "plate"])
@pytest.mark.parametrize("motion", ["MoveS", "Move", "CompMove"])
def test_the_true_load_stays_within_the_rating_into_a_surface(cell, motion, target, speed, period_ms):
    robot, rec = fresh(cell, period_ms)
    y = START_Y[target]
    robot.move(above(robot, target, y, 30.0))
    robot.tolerate(True)
    robot.speed(speed)
    rec.loads.clear()
    goal = above(robot, target, y, -30.0)  # 30 mm into the surface
    if motion == "MoveS":
        status = robot.moves(goal)
    elif motion == "Move":
        status = robot.move(goal)
    else:  # a guarded motion: no force setpoint, the nominal velocity at Speed into the surface
        tip = robot.peg_tip()
        robot.force_ref(tip)
        status = robot.compmove(Sensor.ForceSensor, tip, goal, Force((UND,) * 6), Reached(2))
    assert status == Status.OverForce
    assert_within_rating(rec.loads, period_ms)
    # the stop relieved the load: backed off until the measured wrench is under half the limit
    assert np.all(np.abs(robot.read_force().array()) < 0.5 * RATED + 1.0)
    # and a motion away is allowed out
    assert robot.depart(20.0) == Status.Ok


class TipRecorder(LoadRecorder):
    """The true load, the tool tip's position (world, m) and whether the tool touches anything,
    after every servo tick."""

    def __init__(self, cell):
        super().__init__(cell)
        self.tips: list[np.ndarray] = []
        self.touched: list[bool] = []  # not "touching": that is a backend method

    def step(self, dt: float) -> None:
        tip = np.asarray(self.cell.equipped().tip)
        for _ in range(max(int(round(dt / self.cell.tick)), 0)):
            self.cell.step(self.cell.tick)
            self.loads.append(self.cell.true_wrench())
            self.tips.append((self.cell.flange_pose() @ tip)[:3, 3])
            self.touched.append(self.cell.contact() is not None)


def test_a_fast_motion_into_a_solid_meets_it_at_the_impact_speed(cell):
    """MoveS at 500 mm/s from 30 mm above to 30 mm into the contour: the tip's speed at the first
    touch is the impact speed worked from the cell's own figures (contact stiffness, the arm's
    inertia along the approach), and the motion braked to it from a higher speed."""
    robot, _ = fresh(cell, 1)
    robot.move(above(robot, "contour", 10.0, 30.0))
    rec = TipRecorder(cell)
    robot.control.backend = rec
    robot.tolerate(True)
    robot.speed(500.0)
    assert robot.moves(above(robot, "contour", 10.0, -30.0)) == Status.OverForce
    touch = rec.touched.index(True)
    speeds = np.linalg.norm(np.diff(np.array(rec.tips), axis=0), axis=1) / cell.tick
    mass = cell.effective_mass(cell.joint_positions(), np.array([0.0, 0.0, -1.0]))
    v_impact = approach.impact_speed(cell.max_contact_stiffness(), mass, RATED[2])
    assert 0.02 < v_impact < 0.1  # m/s: a figure of the cell, not of the test
    assert speeds[touch - 5 : touch].max() < 1.15 * v_impact
    assert speeds[:touch].max() > 4.0 * v_impact  # it ran faster before braking to it


def test_a_motion_that_stays_clear_is_not_slowed(cell):
    """A motion 40 mm over the table and clear of every solid: no cap, its profile as planned."""
    robot, _ = fresh(cell)
    robot.move(above(robot, "plate", 40.0, 60.0))
    robot.speed(500.0)
    plan = motions.plan_line(robot.control, above(robot, "plate", -40.0, 60.0))
    assert plan is not None
    assert robot.control.approach.plan(plan.q_at, plan.profile.top_rate()) is None


def test_the_cap_brakes_at_the_stated_deceleration():
    """speed_cap on a straight path that enters a solid 50 mm along: v_impact from the entry on,
    and before it the braking curve v² = v_impact² + 2·a·(distance to the entry)."""
    tips = np.column_stack([np.zeros(101), np.zeros(101), np.linspace(0.1, 0.0, 101)])  # 1 mm steps down
    distance = tips[:, 2] - 0.05  # the solid's top at z = 50 mm
    cap = approach.speed_cap(tips, distance, 0.04)
    entry = int(np.argmax(distance < approach.CLEARANCE))
    assert np.allclose(cap.cap[entry:], 0.04)
    before = np.sqrt(0.04**2 + 2.0 * approach.APPROACH_DECEL * (entry - np.arange(entry)) * 1e-3)
    assert np.allclose(cap.cap[:entry], before)
    leaving = approach.speed_cap(tips[::-1], distance[::-1], 0.04)  # the same path, leaving
    assert np.all(np.isinf(leaving.cap))


def test_the_rating_is_checked_in_the_sensor_frame(cell):
    """ForceRef at the peg tip: a sideways push on the tip is a small moment there but a large one
    at the sensor, 0.2 m up (mx = 0.2·fy). A period whose force-frame wrench is well within
    ForceLimit but whose raw reading has the sensor's mx at its rating (clipped) stops."""
    robot, _ = fresh(cell)
    robot.force_ref(robot.peg_tip())
    robot.tolerate(True)
    robot.control.motion = robot.control.context("CompMove", robot.settings.force_ref_mm, False)
    within = [0.0, 15.0, 0.0, 0.1, 0.0, 0.0]  # at the tip: fy 15 N, almost no moment
    assert robot.control.check_force(within, np.array([0.0, 15.0, -5.0, 2.0, 0.0, 0.0])) is None
    at_rating = np.array([0.0, 19.0, -5.0, 3.92, 0.0, 0.0])  # the sensor's mx clipped at 3.92
    assert robot.control.check_force(within, at_rating) == Status.OverForce
    assert (
        robot.control.over_rating(at_rating.tolist()) is None
    )  # (a shrinking or steady first period passes)


def test_a_collision_names_the_object_the_frame_and_the_line(cell):
    robot, _ = fresh(cell)
    robot.move(above(robot, "contour", 10.0, 30.0))
    robot.speed(100.0)
    robot.source_line = 12
    with pytest.raises(SafetyStop) as err:
        robot.moves(above(robot, "contour", 10.0, -30.0))
    message = str(err.value)
    assert message.startswith("OverForce: the tool hit 'contour' during MoveS (line 12): ")
    assert "in the sensor frame" in message
    # past the limit, or by how much it grew when the one-period prediction stopped it (issue 26, 8)
    assert message.endswith("at or past the limit 58.80 N") or "in the last period: one more such" in message
    assert abs(robot.read_force().values[2]) < 0.5 * RATED[2]  # relieved, still and held


def test_force_limit_above_the_rating_is_refused(cell):
    robot, _ = fresh(cell)
    with pytest.raises(RuntimeFault, match="above the sensor's rating of 58.8 N"):
        robot.force_limit(Force((UND, UND, 100.0, UND, UND, UND)))
    with pytest.raises(RuntimeFault, match="mx = inf"):
        robot.force_limit(Force((UND, UND, UND, math.inf, UND, UND)))
    robot.force_limit(Force((UND, UND, 40.0, UND, UND, UND)))  # within: taken
    assert robot.settings.limit_list[2] == 40.0


# ---------------------------------------------------------------- through the command line


def run_cli(tmp_path: Path, body: str, imports: str = "") -> tuple[int, str]:
    """`april run` in this process (cli.main) on a program whose body is ``body``."""
    src = (
        "MODULE P;\n"
        "FROM Frames IMPORT FRAME, Trans, Compose;\n"
        "FROM Robot IMPORT Speed, Move, MoveS, MoveJ, Depart, Delay, ForceDef, GainDef, SetGain,\n"
        "  ForceAbove, After, DistBelow, DistanceDef, ForceLimit, Gain, FORCE, GAIN, ENDCOND, AXIS;\n"
        "FROM MathLib0 IMPORT sin, cos;\n"
        f"{imports}"
        "VAR f: FRAME; F: FORCE; g: GAIN; e: ENDCOND; x, nan, inf: REAL;\n"
        "BEGIN\n"
        "  inf := 1.0E308 * 10.0; nan := inf - inf;\n"
        f"  {body}\n"
        "END P.\n"
    )
    path = tmp_path / "p.april"
    path.write_text(src)
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(["run", str(path)], out, err, io.StringIO())
    return status, err.getvalue()


BAD_ARGUMENTS = [
    ("MoveJ(nan, 0.0, 0.0, 0.0, 0.0, 0.0)", "MoveJ: q1 must be"),
    ("Speed(inf)", "Speed: v must be above 0"),
    ("Speed(-5.0)", "Speed: v must be above 0"),
    ("Delay(nan)", "Delay: t must be 0 .. 3600 s"),
    ("Delay(-1.0)", "Delay: t must be 0 .. 3600 s"),
    ("Depart(nan)", "Depart: d must be"),
    ("e := After(nan)", "After: t must be 0 .. 3600 s, not nan"),
    ("e := After(-1.0)", "After: t must be 0 .. 3600 s, not -1"),
    ("e := ForceAbove(Z, nan)", "ForceAbove: f must be"),
    ("e := DistBelow(RF, -1.0)", "DistBelow: d must be"),
    ("F := ForceDef(0.0, 0.0, inf, 0.0, 0.0, 0.0)", "ForceDef: fz must be"),
    ("g := GainDef(inf, 0.0, 0.0, 0.0, 0.0, 0.0)", "GainDef: k1 must be"),
    ("g := GainDef(1.0, 0.0, 0.0, 0.0, 0.0, 0.0); SetGain(g, X, Z, inf)", "SetGain: k must be"),
    ("f := Trans(inf, 0.0, 0.0, 0.0, 0.0, 0.0)", "Trans: x must be"),
    ("f := Trans(0.0, 0.0, 0.0, nan, 0.0, 0.0)", "Trans: rx must be"),
    ("f := Trans(0.0, 0.0, 900.0, 0.0, 180.0, 0.0); MoveS(Compose(f, f))", None),  # fine: reachable or not
    ("x := sin(inf)", "sin of an infinite number"),
    ("x := cos(-inf)", "cos of an infinite number"),
    ("Move(f)", "argument 1 of Move has no value"),
    ("ForceLimit(ForceDef(0.0, 0.0, 100.0, 0.0, 0.0, 0.0))", "above the sensor's rating"),
]


@pytest.mark.parametrize("body, message", BAD_ARGUMENTS, ids=[b for b, _ in BAD_ARGUMENTS])
def test_bad_arguments_are_positioned_runtime_errors(tmp_path, body, message):
    status, err = run_cli(tmp_path, body, "FROM Robot IMPORT X, Z, RF;\n")
    assert "internal error" not in err and "Traceback" not in err, err
    if message is None:
        assert status in (0, 4), err
        return
    assert status == 3, err
    first = err.splitlines()[0]
    assert "p.april:10:" in first and "runtime error: " in first and message in first, err


def test_comparing_frames_with_equals_is_a_compile_error(tmp_path):
    status, err = run_cli(tmp_path, "f := Trans(0.0, 0.0, 0.0, 0.0, 0.0, 0.0); IF f = f THEN END")
    assert status == 1 and "= cannot compare values of type FRAME" in err, err


@pytest.mark.parametrize("name", ["SIGTERM", "SIGHUP"])
def test_a_terminating_signal_stops_the_motion_like_ctrl_c(tmp_path, name):
    src = (
        "MODULE L;\nFROM InOut IMPORT WriteString, WriteLn;\nFROM Robot IMPORT Delay;\nBEGIN\n"
        '  Delay(0.1); WriteString("moving"); WriteLn;\n  Delay(3000.0)\nEND L.\n'
    )  # "moving" comes once the cell is up and a motion has run: the next one starts at once
    path, trace = tmp_path / "l.april", tmp_path / "l.csv"
    path.write_text(src)
    proc = subprocess.Popen(
        [sys.executable, "-m", "april_lang", "run", str(path), "--trace", str(trace)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline() == "moving\n"
        time.sleep(0.2)  # into the second Delay's periods
        proc.send_signal(getattr(signal, name))
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 3, err
    assert f"{path}:6:3: runtime error: terminated by {name}" in err
    with open(trace, newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows[-1]["status"] == "Interrupted" and rows[-1]["motion"] == "Delay"
