"""The force loop on the rigid contact (docs/control.md): the loop model, the default law on
the aluminium contour, the stability guard, StableGain and the warning. One simulated cell
per test where a fresh start matters; the runs are at 28 ms (the paper's period) unless a
test says otherwise, and the figures are read from traces."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np
import pytest

from april_lang import cli
from april_lang.runtime import stability
from april_lang.runtime.robot import Robot
from april_lang.runtime.values import After, Force, Gain, Reached, Sensor, Status
from bench.corners import FD, PROFILE, on_contour
from sim.contact import Surface
from sim.simcell import ROBOT_COMPLIANCE, SimCell


def compmove_rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return [r for r in csv.DictReader(f) if r["motion"] == "CompMove"]


def table1a(tmp_path: Path, period: int, speed: float = 10.0, surface: Surface | None = None):
    """Table 1(a) with the default law: 15 mm above the flat start, along the contour to y = 310
    mm. (status, t, y along the contour, fz) of the CompMove's periods."""
    cell = SimCell(seed=1)
    if surface is not None:
        cell.set_surfaces(surface, series_compliance=0.0)
    trace = tmp_path / f"t{period}_{speed:g}.csv"
    try:
        robot = Robot(cell, period_ms=period, trace_path=str(trace))
        tip = robot.peg_tip()
        robot.tool(tip)
        robot.force_ref(tip)
        robot.speed(speed)
        robot.move(on_contour(robot, 10.0, 15.0))
        robot.tolerate(True)
        status = robot.compmove(
            Sensor.ForceSensor, tip, on_contour(robot, 310.0, 0.0), Force((0, 0, FD, 0, 0, 0)), Reached(1)
        )
        y0 = robot.obj("contour")[1, 3]
        robot.close()
    finally:
        cell.close()
    rows = compmove_rows(trace)
    t, y, fz = (np.array([float(r[k]) for r in rows]) for k in ("t", "y", "fz"))
    return status, t, y - y0, fz


def figures(t: np.ndarray, y: np.ndarray, fz: np.ndarray) -> dict[str, float]:
    """The issue's figures: the landing peak, the least force after the first touch, and the
    RMS of fz − Fd on the flats and on the slopes, 5 mm clear of the corners, from 1 s after
    the landing."""
    touch = int(np.argmax(fz > FD / 2))
    settled = t >= t[touch] + 1.0

    def rms(spans):
        inside = np.zeros(len(t), dtype=bool)
        for a, b in spans:
            inside |= (y > a + 5.0) & (y < b - 5.0)
        inside &= settled
        return float(np.sqrt(np.mean((fz[inside] - FD) ** 2)))

    p = PROFILE
    return {
        "landing": float(fz[touch:][t[touch:] < t[touch] + 1.0].max()),
        "least": float(fz[touch:].min()),
        "flats": rms([(p[0], p[1]), (p[2], p[3]), (p[4], 315.0)]),
        "slopes": rms([(p[1], p[2]), (p[3], p[4])]),
    }


# ---------------------------------------------------------------- the loop model


def test_the_model_s_critical_gain_is_where_the_loop_turns_unstable():
    lp = stability.LoopParameters(0.028, load_mass=0.73, inertia_window=8)
    k = stability.critical_gain(lp, 135.0)
    assert (
        stability.spectral_radius(lp, 135.0, 0.99 * k) < 1.0 < stability.spectral_radius(lp, 135.0, 1.01 * k)
    )
    # a loop through a stiffer contact, or a slower one, allows less
    assert stability.critical_gain(lp, 20.0) > k
    assert (
        stability.critical_gain(stability.LoopParameters(0.004, load_mass=0.73, inertia_window=8), 135.0) > k
    )


@pytest.mark.parametrize("period", [0.001, 0.004, 0.028])
@pytest.mark.parametrize("stiffness", [3.0, 135.0])
def test_the_advised_gain_keeps_its_margin_and_lands_softly(period, stiffness):
    lp = stability.LoopParameters(period, load_mass=0.73, inertia_window=8)
    k = stability.advised_gain(lp, stiffness)
    assert k <= stability.critical_gain(lp, stiffness) / stability.GAIN_MARGIN * 1.0001
    assert stability.landing_peak(lp, stiffness, k) <= stability.LANDING_PEAK + 1e-9


def test_the_model_matches_the_measured_onset_in_the_cell(tmp_path):
    """bench/stability.py's measurement at one point: 100 N/mm at 28 ms, a gain 25 % under the
    model's critical one holds quietly, 25 % over it oscillates (the bench bisects the rest).
    As in the bench, a hold that a safety stop ends counts as unstable: over the critical gain
    the ringing grows, and the stability guard stops it (Unstable) once it swings ±0.28 N,
    before the std of a second of it passes 0.25 N."""

    def hold_std(gain: float) -> float:
        cell = SimCell(seed=1)
        cell.set_surfaces(Surface(100e3, 0.0, 0.4), series_compliance=0.0)
        trace = tmp_path / f"hold{gain:.3f}.csv"
        try:
            robot = Robot(cell, period_ms=28, trace_path=str(trace))
            tip = robot.peg_tip()
            robot.tool(tip)
            robot.force_ref(tip)
            robot.move(on_contour(robot, 30.0, 0.05 - FD / 100.0))
            robot.tolerate(True)
            here, press = on_contour(robot, 30.0, 0.0), Force((0, 0, FD, 0, 0, 0))
            robot.gain(Gain.diagonal([0, 0, 0.1, 0, 0, 0]))
            robot.compmove(Sensor.ForceSensor, tip, here, press, After(1.0))
            robot.gain(Gain.diagonal([0, 0, gain, 0, 0, 0]))
            status = robot.compmove(Sensor.ForceSensor, tip, here, press, After(2.0))
            robot.close()
        finally:
            cell.close()
        if status != Status.EndTime:
            assert status == Status.Unstable, status
            return math.inf
        rows = compmove_rows(trace)
        t, fz = (np.array([float(r[k]) for r in rows]) for k in ("t", "fz"))
        return float(fz[t > t[-1] - 1.0].std())

    cell = SimCell()
    k = stability.critical_gain(stability.loop_parameters(Robot(cell, period_ms=28).control), 100.0)
    cell.close()
    assert hold_std(0.75 * k) < 0.25 < hold_std(1.25 * k)


# ---------------------------------------------------------------- the default law on the contour


@pytest.mark.parametrize("period", [4, 28])
def test_table1a_on_the_rigid_contour_with_the_default_law(tmp_path, period):
    status, t, y, fz = table1a(tmp_path, period)
    assert status == Status.EndReached
    got = figures(t, y, fz)
    assert got["landing"] <= 2 * FD
    assert got["least"] >= 0.5
    assert got["flats"] <= 0.2
    assert got["slopes"] <= 0.5


def test_table1a_at_speed_20_keeps_the_slopes_within_a_newton(tmp_path):
    status, t, y, fz = table1a(tmp_path, 28, speed=20.0)
    assert status == Status.EndReached
    assert figures(t, y, fz)["slopes"] <= 1.0


def test_table1a_on_a_soft_pad_at_28_ms(tmp_path):
    """The whole contour as soft as the foam pad (3 N/mm): the gain follows it up."""
    status, t, y, fz = table1a(tmp_path, 28, surface=Surface(3e3, 4.0, 0.3))
    assert status == Status.EndReached
    got = figures(t, y, fz)
    assert got["landing"] <= 2 * FD and got["least"] >= 0.5
    assert got["flats"] <= 0.2 and got["slopes"] <= 0.5


def test_pressing_harder_on_the_contour_hardly_sinks_the_tip(tmp_path):
    """5 N then 10 N on the first flat: the tip goes down by less than 0.1 mm (≥ 50 N/mm)."""
    cell = SimCell(seed=2)
    trace = tmp_path / "press.csv"
    try:
        robot = Robot(cell, period_ms=28, trace_path=str(trace))
        tip = robot.peg_tip()
        robot.tool(tip)
        robot.force_ref(tip)
        robot.move(on_contour(robot, 30.0, 2.0))
        here = on_contour(robot, 30.0, 0.0)
        heights = []
        for press in (5.0, 10.0):
            robot.compmove(Sensor.ForceSensor, tip, here, Force((0, 0, press, 0, 0, 0)), After(3.0))
            heights.append(robot.here()[2, 3])
        robot.close()
    finally:
        cell.close()
    rows = compmove_rows(trace)
    assert float(rows[-1]["fz"]) == pytest.approx(10.0, abs=0.3)
    assert 0.0 < heights[0] - heights[1] <= 0.1
    assert 1.0 / ROBOT_COMPLIANCE / 1e3 >= 50.0


# ---------------------------------------------------------------- the guard, the advice


def run_cli(tmp_path: Path, source: str, *args: str) -> tuple[int, str, str]:
    program = tmp_path / "prog.april"
    program.write_text(source)
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(["run", str(program), *args], out=out, err=err, stdin=io.StringIO(""))
    return status, out.getvalue(), err.getvalue()


PRESS = """MODULE Press;
  FROM InOut IMPORT WriteString, WriteLn;
  FROM RealInOut IMPORT WriteReal;
  FROM Frames IMPORT FRAME, Compose, Trans;
  FROM Robot IMPORT AXIS, Speed, Move, Tool, ForceRef, ForceDef, Gain, GainDef, CompMove, ForceSensor,
    Reached, StableGain;
  FROM World IMPORT Obj, PegTip;
  VAR c: FRAME;
BEGIN
  c := Obj("contour");
  Tool(PegTip); ForceRef(PegTip); Speed(10.0);
  Move(Compose(c, Trans(0.0, 10.0, 3.0, 0.0, 180.0, 0.0)));
  WriteString("advised before a touch: "); WriteReal(StableGain(Z), 8); WriteLn;
  GAIN
  CompMove(ForceSensor, PegTip, Compose(c, Trans(0.0, 50.0, 0.0, 0.0, 180.0, 0.0)),
           ForceDef(0.0, 0.0, 5.0, 0.0, 0.0, 0.0), Reached(Y));
  WriteString("advised after: "); WriteReal(StableGain(Z), 8); WriteLn
END Press.
"""


def test_a_gain_far_past_the_limit_is_stopped_and_named(tmp_path):
    """K(Z,Z) = 400 at 28 ms on the rigid contour: stopped within 2 s of the first touch, exit 4,
    the force within the sensor's rating + 10 %, the message naming the gain and the value to use."""
    source = PRESS.replace("GAIN", "Gain(GainDef(0.0, 0.0, 400.0, 0.0, 0.0, 0.0));")
    trace = tmp_path / "k400.csv"
    status, out, err = run_cli(tmp_path, source, "--period", "28", "--seed", "1", "--trace", str(trace))
    assert status == 4, err
    assert "K(Z,Z) = 400" in err and "StableGain(Z)" in err
    assert "Unstable" in err or "OverForce" in err
    rows = compmove_rows(trace)
    t, fz = (np.array([float(r[k]) for r in rows]) for k in ("t", "fz"))
    touch = t[int(np.argmax(fz > 2.5))]
    assert t[-1] - touch <= 2.0
    assert np.abs(fz).max() <= 58.8 * 1.1
    assert "advised before a touch" in out  # what was printed before the stop stays


@pytest.mark.parametrize("period", [4, 28])
@pytest.mark.parametrize("stiffness", [3.0, 135.0])
def test_an_oscillation_past_the_limit_is_stopped_within_a_second(period, stiffness):
    """Pressing in place, the gain switched to twice the model's limit: Unstable within 1 s."""
    cell = SimCell(seed=1)
    cell.set_surfaces(Surface(stiffness * 1e3, 0.0, 0.4), series_compliance=0.0)
    try:
        robot = Robot(cell, period_ms=period)
        limit = stability.critical_gain(stability.loop_parameters(robot.control), stiffness)
        tip = robot.peg_tip()
        robot.tool(tip)
        robot.force_ref(tip)
        robot.move(on_contour(robot, 30.0, 0.05 - FD / stiffness))
        robot.tolerate(True)
        here, press = on_contour(robot, 30.0, 0.0), Force((0, 0, FD, 0, 0, 0))
        robot.gain(Gain.diagonal([0, 0, limit / 5, 0, 0, 0]))
        assert robot.compmove(Sensor.ForceSensor, tip, here, press, After(1.0)) == Status.EndTime
        robot.gain(Gain.diagonal([0, 0, 2 * limit, 0, 0, 0]))
        started = cell.time()
        assert robot.compmove(Sensor.ForceSensor, tip, here, press, After(3.0)) == Status.Unstable
        assert cell.time() - started <= 1.0
        robot.close()
    finally:
        cell.close()


def test_stable_gain_advises_from_the_contact_met_and_a_past_limit_gain_is_warned(tmp_path):
    status, out, err = run_cli(tmp_path, PRESS.replace("GAIN", ""), "--period", "28", "--seed", "1")
    assert status == 0, err
    before, after = (float(line.split(":")[1]) for line in out.splitlines())
    cell = SimCell()
    lp = stability.loop_parameters(Robot(cell, period_ms=28).control)
    cell.close()
    assert before == pytest.approx(stability.advised_gain(lp, 1.0 / ROBOT_COMPLIANCE / 1e3), rel=1e-3)
    assert after == pytest.approx(before, rel=0.1)  # aluminium: all but the arm's own stiffness
    # the same program with a gain past the limit, but not so far that it stops: warned at the touch
    limit = stability.critical_gain(lp, 135.0)
    source = PRESS.replace("GAIN", f"Gain(GainDef(0.0, 0.0, {1.3 * limit:.4f}, 0.0, 0.0, 0.0));")
    status, out, err = run_cli(tmp_path, source, "--period", "28", "--seed", "1")
    assert "prog.april:" in err and ": warning: K(Z,Z) = " in err and "past the stable limit" in err
    assert not math.isnan(after)


def test_the_default_law_gains_the_setpoint_axes_and_und_entries_take_it():
    from april_lang.runtime.damping import K_TORQUE
    from april_lang.runtime.force_loop import ForceLoop
    from april_lang.runtime.values import UND

    cell = SimCell()
    try:
        robot = Robot(cell, period_ms=28)
        k = stability.advised_gain(
            stability.loop_parameters(robot.control), robot.control.max_contact_stiffness
        )
        setpoint = np.array([0.0, UND, 5.0, 0.0, 0.0, 0.3])
        default = ForceLoop(robot.control, setpoint, np.eye(4), None)
        assert np.allclose(default.matrix, np.diag([0, 0, k, 0, 0, K_TORQUE]))
        assert default.auto == [2]
        mixed = ForceLoop(
            robot.control, setpoint, np.eye(4), np.diag([0.01, 0.01, np.nan, 500.0, 0.01, 0.01])
        )
        assert np.allclose(mixed.matrix, np.diag([0.01, 0.01, k, 500.0, 0.01, 0.01]))
        exact = ForceLoop(robot.control, setpoint, np.eye(4), np.diag([0.0, 0.0, 4.0, 0.0, 0.0, 0.0]))
        assert exact.auto == [] and exact.matrix[2, 2] == 4.0  # a program's own K, as given
    finally:
        cell.close()
