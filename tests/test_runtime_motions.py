"""Motions and CompMove in closed loop on the real pybullet cell (sim/simcell.py).

One SimCell per module; each test starts from the same arm state (the cell's reset).
Behaviour is measured from the trace CSV, as a user would."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from april_lang.runtime import frames
from april_lang.runtime.errors import SafetyStop
from april_lang.runtime.robot import Robot
from april_lang.runtime.values import (
    UND,
    After,
    Distances,
    Either,
    Force,
    ForceAbove,
    Reached,
    Sensor,
    Status,
)

simcell = pytest.importorskip("sim.simcell")

DOWN = (0.0, 180.0, 0.0)  # rx, ry, rz: tool +Z down, tool +Y along the world's +Y
X, Y, Z = 0, 1, 2


@pytest.fixture(scope="module")
def cell():
    c = simcell.SimCell(seed=0)
    yield c
    c.close() if hasattr(c, "close") else None


def fresh_robot(cell, tmp_path, period_ms: int, **kw) -> Robot:
    cell.reset_joints(cell.arm_model().ready)
    cell.equip("peg")
    cell.step(0.05)
    return Robot(cell, period_ms=period_ms, trace_path=str(tmp_path / "trace.csv"), **kw)


def read_trace(path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name: str) -> np.ndarray:
    return np.array([float(r[name]) if r[name] != "" else math.nan for r in rows])


def contour_point(robot: Robot, y_mm: float, height_mm: float) -> np.ndarray:
    """A pose with the tool pointing down, y_mm along the contour's profile, height_mm above its origin."""
    c = robot.obj("contour")
    p = c[:3, 3] + c[:3, :3] @ np.array([0.0, y_mm, height_mm])
    return frames.trans(*p, *DOWN)


def over_the_contour_start(robot: Robot, height_mm: float) -> None:
    robot.tool(robot.peg_tip())
    robot.move(contour_point(robot, 10.0, height_mm))


# ---------------------------------------------------------------- position motions


def test_move_reaches_the_pose_and_traces_every_period(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 28)
    goal = frames.trans(550, -100, 800, *DOWN)  # the flange: the peg tip 225 mm lower
    assert robot.move(goal) == Status.Ok
    assert frames.distance(robot.here(), goal) < 0.5
    assert robot.moves(frames.shift(goal, 0, 100, -50)) == Status.Ok
    assert frames.distance(robot.here(), frames.shift(goal, 0, 100, -50)) < 0.5
    robot.close()
    rows = read_trace(tmp_path / "trace.csv")
    t = column(rows, "t")
    assert np.allclose(np.diff(t), 0.028, atol=1e-6)
    assert {r["motion"] for r in rows} == {"Move", "MoveS"}


def test_moves_keeps_a_straight_line(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 4)
    start = frames.trans(500, -200, 750, *DOWN)
    robot.move(start)
    robot.speed(100)
    end = frames.shift(start, 0, 300, 0)
    robot.moves(end)
    robot.close()
    rows = [r for r in read_trace(tmp_path / "trace.csv") if r["motion"] == "MoveS"]
    x, z = column(rows, "x"), column(rows, "z")
    assert np.max(np.abs(x - 500)) < 1.0 and np.max(np.abs(z - 750)) < 1.0


def test_out_of_reach_is_reported_before_moving(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 28)
    q0 = cell.joint_positions().copy()
    with pytest.raises(SafetyStop) as err:
        robot.move(frames.trans(2500, 0, 500, *DOWN))
    assert err.value.status == "OutOfReach"
    robot.tolerate(True)
    assert robot.moves(frames.trans(2500, 0, 500, *DOWN)) == Status.OutOfReach
    assert (
        robot.compmove(
            Sensor.ForceSensor, frames.null(), frames.trans(0, 0, 3000), Force((0, 0, 5, 0, 0, 0)), Reached(Y)
        )
        == Status.OutOfReach
    )
    assert np.allclose(cell.joint_positions(), q0, atol=1e-6)
    assert robot.control.steps == 0
    robot.close()


def test_movej_past_a_joint_limit_is_refused(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 28)
    robot.tolerate(True)
    assert robot.movej(0, 90, -90, 0, 120, 0) == Status.JointLimit
    assert robot.control.steps == 0


# ---------------------------------------------------------------- guarded and compliant motions


def test_guarded_approach_ends_on_force_above(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 4)
    over_the_contour_start(robot, 20.0)
    robot.force_ref(robot.peg_tip())
    tip = robot.peg_tip()
    target = contour_point(robot, 10.0, -30.0)  # below the surface: the force ends it first
    status = robot.compmove(Sensor.ForceSensor, tip, target, Force((0, 0, 5, 0, 0, 0)), ForceAbove(Z, 3.0))
    assert status == Status.EndForce
    fz = robot.read_force().values[2]
    assert 2.0 < fz < 6.0
    robot.close()


def contour_follow(cell, tmp_path, period_ms: int) -> list[dict[str, str]]:
    """Table 1(a): ForceRef(PegTip); Speed(10); Fd = (0,0,5,0,0,0); CompMove(..., Reached(Y))."""
    robot = fresh_robot(cell, tmp_path, period_ms)
    over_the_contour_start(robot, 15.0)
    tip = robot.peg_tip()
    robot.force_ref(tip)
    robot.speed(10.0)
    target = contour_point(robot, 310.0, 0.0)
    status = robot.compmove(Sensor.ForceSensor, tip, target, Force((0, 0, 5.0, 0, 0, 0)), Reached(Y))
    assert status == Status.EndReached
    robot.close()
    return [r for r in read_trace(tmp_path / "trace.csv") if r["motion"] == "CompMove"]


def split_by_profile(robot_rows, contour_y0_mm: float):
    from sim.cell import PROFILE_Y

    corners = np.array(PROFILE_Y[1:5]) * 1000.0
    y = column(robot_rows, "y") - contour_y0_mm
    near_corner = np.min(np.abs(y[:, None] - corners[None, :]), axis=1) < 5.0
    on_slope = ((y > corners[0]) & (y < corners[1])) | ((y > corners[2]) & (y < corners[3]))
    return y, ~on_slope & ~near_corner, on_slope | near_corner


@pytest.mark.parametrize("period_ms", [4, 28])
def test_contour_following_keeps_the_force(cell, tmp_path, period_ms):
    rows = contour_follow(cell, tmp_path, period_ms)
    fz = column(rows, "fz")
    first = int(np.argmax(fz > 2.5))
    assert fz[first] > 2.5, "never touched"
    after = rows[first:]
    y0 = frames.from_si(cell.objects()["contour"])[1, 3]
    y, flat, slope = split_by_profile(after, y0)
    err = fz[first:] - 5.0
    rms_flat = math.sqrt(np.mean(err[flat] ** 2))
    rms_slope = math.sqrt(np.mean(err[slope] ** 2))
    assert rms_flat < 0.5, rms_flat
    assert rms_slope < 1.5, rms_slope
    assert np.min(fz[first:]) > 0.5, "contact lost"
    assert y[-1] == pytest.approx(310.0, abs=0.6)
    # Fig. 4b: only z is compliant, so the orientation stays that of the start
    start = frames.trans(0, 0, 0, *(float(rows[0][a]) for a in ("rx", "ry", "rz")))
    worst = 0.0
    for r in rows[:: max(1, len(rows) // 200)]:
        now = frames.trans(0, 0, 0, float(r["rx"]), float(r["ry"]), float(r["rz"]))
        turn = np.degrees(np.linalg.norm(frames.rotation_vector(start[:3, :3].T @ now[:3, :3])))
        worst = max(worst, turn)
    assert worst < 1.0, worst


@pytest.mark.parametrize("period_ms", [4, 28])
def test_proximity_following_keeps_the_distance_without_touching(cell, tmp_path, period_ms):
    """Table 1(b): ProxDef(ToolRef); Speed(10); Dd = (d, d, Und...); CompMove(ProxSensor, ..., Reached(Y))."""
    robot = fresh_robot(cell, tmp_path, period_ms)
    robot.equip("none")
    ref = robot.tool_ref()
    robot.tool(ref)
    robot.move(contour_point(robot, 10.0, 25.0))
    robot.prox_def(ref)
    robot.speed(10.0)
    d = 10.0
    target = contour_point(robot, 300.0, d)
    status = robot.compmove(Sensor.ProxSensor, ref, target, Distances((d, d, UND, UND, UND, UND)), Reached(Y))
    assert status == Status.EndReached
    robot.close()
    rows = [r for r in read_trace(tmp_path / "trace.csv") if r["motion"] == "CompMove"]
    rf, lf = column(rows, "d_RF"), column(rows, "d_LF")
    settled = int(np.argmax((np.abs(rf - d) < 1.0) & (np.abs(lf - d) < 1.0)))
    e = np.concatenate([rf[settled:] - d, lf[settled:] - d])
    assert math.sqrt(np.nanmean(e**2)) < 1.0
    assert np.nanmin(np.concatenate([rf, lf])) > 2.0
    # never touched: no contact force (after the start, whose acceleration the sensor reads as ~1.5 N)
    t = column(rows, "t")
    assert np.max(np.abs(column(rows, "fz")[t > t[0] + 0.1])) < 1.0


def test_over_force_stops_the_arm_within_one_period(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 28)
    over_the_contour_start(robot, 15.0)
    tip = robot.peg_tip()
    robot.force_ref(tip)
    robot.speed(10.0)
    target = contour_point(robot, 310.0, 0.0)
    with pytest.raises(SafetyStop) as err:
        robot.compmove(Sensor.ForceSensor, tip, target, Force((0, 0, 80.0, 0, 0, 0)), Reached(Y))
    assert err.value.status == "OverForce"
    assert np.max(np.abs(cell.joint_velocities())) < math.radians(0.05)
    robot.close()
    rows = read_trace(tmp_path / "trace.csv")
    fz = column(rows, "fz")
    assert fz.max() > 40.0
    assert fz.max() <= 58.8 * 1.10
    assert rows[-1]["status"] == "OverForce"


def test_tolerated_stop_and_end_conditions(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 28)
    over_the_contour_start(robot, 3.0)  # the default law approaches a rigid surface at ~2 mm/s
    robot.tolerate(True)
    tip = robot.peg_tip()
    robot.force_limit(Force((UND, UND, 4.0, UND, UND, UND)))
    target = contour_point(robot, 10.0, -30.0)
    status = robot.compmove(Sensor.ForceSensor, tip, target, Force((0, 0, 10, 0, 0, 0)), After(5.0))
    assert status == Status.OverForce and robot.status() == Status.OverForce
    robot.force_limit(Force((UND,) * 6))
    robot.depart(40.0)  # clear of the rigid surface for the half second at the default 50 mm/s
    status = robot.compmove(
        Sensor.ForceSensor, tip, target, Force((0, 0, 0, 0, 0, 0)), Either(After(0.5), ForceAbove(Z, 50))
    )
    assert status == Status.EndTime
    robot.close()


def test_max_steps_stops_with_a_runtime_error(cell, tmp_path):
    from april_lang.runtime.errors import RuntimeFault

    robot = fresh_robot(cell, tmp_path, 28, max_steps=10)
    with pytest.raises(RuntimeFault) as err:
        robot.move(frames.trans(550, -100, 700, *DOWN))
    assert "max-steps" in err.value.message
    assert np.max(np.abs(cell.joint_velocities())) < math.radians(0.05)
    robot.close()
    assert len(read_trace(tmp_path / "trace.csv")) >= 10


def test_contact_lost_past_the_end_of_the_block(cell, tmp_path):
    robot = fresh_robot(cell, tmp_path, 28)
    robot.tool(robot.peg_tip())
    robot.move(contour_point(robot, 280.0, 3.0))
    robot.tolerate(True)
    tip = robot.peg_tip()
    robot.force_ref(tip)
    robot.speed(10.0)
    # beyond y = 320 mm the block ends and the table is 40 mm lower
    target = contour_point(robot, 400.0, 0.0)
    status = robot.compmove(Sensor.ForceSensor, tip, target, Force((0, 0, 5.0, 0, 0, 0)), Reached(Y))
    assert status == Status.ContactLost
    assert np.max(np.abs(cell.joint_velocities())) < math.radians(0.05)
    robot.close()
    rows = [r for r in read_trace(tmp_path / "trace.csv") if r["motion"] == "CompMove"]
    y = column(rows, "y") - robot.obj("contour")[1, 3]
    assert 320.0 < y[-1] < 360.0


def test_same_seed_same_trace(tmp_path):
    def run(i: int) -> bytes:
        c = simcell.SimCell(seed=3)
        robot = Robot(c, period_ms=28, trace_path=str(tmp_path / f"t{i}.csv"))
        over_the_contour_start(robot, 10.0)
        tip = robot.peg_tip()
        robot.compmove(
            Sensor.ForceSensor, tip, contour_point(robot, 40.0, 0.0), Force((0, 0, 5.0, 0, 0, 0)), Reached(Y)
        )
        robot.close()
        c.close()
        return (tmp_path / f"t{i}.csv").read_bytes()

    assert run(1) == run(2)


def test_gravity_compensation_in_several_orientations(cell, tmp_path):
    """Tared at READY, the tool's weight stays removed whichever way the tool points."""
    robot = fresh_robot(cell, tmp_path, 28)
    raw_fz = []
    for q in (
        (0, 90, -90, 0, 0, 0),
        (0, 45, -180, 0, 45, 0),
        (20, 60, -150, 30, -60, 40),
        (0, 80, -100, 90, 90, 0),
    ):
        robot.movej(*q)
        robot.delay(0.3)
        f = np.mean([robot.read_force().values for _ in range(20)], axis=0)
        assert np.all(np.abs(f[:3]) < 0.3), (q, f)
        assert np.all(np.abs(f[3:]) < 0.03), (q, f)
        raw_fz.append(cell.read_force()[2])
    assert np.ptp(raw_fz) > 5.0  # the raw reading did change with the orientation
    robot.close()


def test_joint_limit_is_caught_when_a_joint_runs_into_it(cell, tmp_path):
    from april_lang.runtime.compmove import CompMove

    robot = fresh_robot(cell, tmp_path, 28)
    move = CompMove(
        robot.control, Sensor.ForceSensor, frames.null(), robot.here(), Force((0, 0, 0, 0, 0, 0)), After(1.0)
    )
    q = robot.control.upper.copy() - np.radians(0.5)
    q[:4] = 0.0
    toward, away = np.array([0, 0, 0, 0, 0.1, 0]), np.array([0, 0, 0, 0, -0.1, 0])
    status, message = move.safety([0.0] * 6, q, toward)
    assert status == Status.JointLimit and "joint 5" in message
    assert move.safety([0.0] * 6, q, away) is None
    robot.close()


def test_the_folded_period_is_the_law_step_by_step(cell, tmp_path):
    """CompMove's period, folded into one matrix and plain floats, against the law worked step by
    step (docs/control.md): Fs, Fc = cMs·(Fs − inertial), cMs·Fs, K·(Fd − Fc) with Und left out, the
    target error, rQc and the move to the flange origin; a tilted compliance frame that is not
    the ForceRef, a full K and a gravity load away from the sensor axes."""
    from april_lang.runtime.compmove import CompMove, flange_twist
    from april_lang.runtime.values import Gain

    robot = fresh_robot(cell, tmp_path, 28)
    robot.movej(10, 60, -150, 20, -50, 30)
    rng = np.random.default_rng(7)
    ref = frames.trans(5, -10, 180, 8, -6, 20)
    robot.force_ref(frames.trans(0, 3, 150, 0, 4, 0))
    robot.gain(Gain.from_matrix(np.diag([0.5, 0.5, 4.0, 20.0, 0.3, 0.3]) + 0.05 * rng.normal(size=(6, 6))))
    robot.control.force_reader.bias = rng.normal(size=6) * 0.1
    setpoint = Force((0.0, UND, 5.0, 0.1, 0.0, UND))
    target = robot.here() @ frames.trans(30, 40, -20, 5, -8, 12)
    move = CompMove(robot.control, Sensor.ForceSensor, ref, target, setpoint, After(1.0))
    robot.control.motion = robot.control.context("CompMove", ref, False)
    move.accel = (rng.normal(size=6) * [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]).tolist()
    flange_m, raw = cell.flange_pose(), cell.read_force()
    rows = flange_m.tolist()
    out = move.period_matrix() @ np.array(raw.tolist() + move.period_inputs(rows))

    fs = robot.control.force_reader.compensated(raw, flange_m)
    rot_f, a, alpha = flange_m[:3, :3], np.array(move.accel[:3]), np.array(move.accel[3:])
    a_com = a + np.cross(alpha, rot_f @ move.com_in_flange)  # the load as a point mass
    f = move.load_mass * (move.sensor_rot_t @ rot_f.T @ a_com)
    inertial = np.concatenate([f, np.cross(move.load_com, f)])
    fc = robot.control.motion.cms @ (fs - inertial)
    assert np.allclose(out[:6], robot.control.force_cms @ fs, atol=1e-9)
    assert np.allclose(out[6:12], fc, atol=1e-9)
    assert np.allclose(out[12:18], robot.control.motion.cms @ fs, atol=1e-9)  # measured, the inertia and all
    # the law on that Fc, as the force loop applies it in contact (out of it, the approach is bounded)
    law = np.asarray(move.matrix) @ np.where(np.isnan(setpoint.array()), 0.0, setpoint.array() - fc)
    bound = move.force.approach_cap  # the force one period may add to the contact
    move.force.approach_cap = math.inf
    assert np.allclose(move.force.correction(out[6:12].tolist()), law, atol=1e-9)
    move.force.approach_cap = bound
    bounded = move.force.correction(out[6:12].tolist())
    assert np.linalg.norm(bounded[:3]) <= bound + 1e-9 and np.allclose(bounded[3:], law[3:], atol=1e-9)

    pose = frames.from_si(flange_m) @ ref
    rel = frames.inverse(pose) @ target
    error = np.concatenate([rel[:3, 3], np.degrees(frames.rotation_vector(rel[:3, :3]))])
    assert np.allclose(move.target_error(rows), error, atol=1e-9)

    xc = rng.normal(size=6) * 10.0
    to_flange = frames.twist_rotation(ref[:3, :3]) @ move.to_flange
    got = move.to_world(rows, (to_flange @ xc).tolist())
    assert np.allclose(got, flange_twist(pose, ref, xc), atol=1e-12)
    robot.close()


def test_the_trace_does_not_change_the_motion_and_a_seed_repeats_it(tmp_path):
    """A CompMove with the trace on moves the arm exactly as with it off; the same seed gives a
    byte-identical trace."""

    def follow(trace: str | None) -> np.ndarray:
        c = simcell.SimCell(seed=3)
        robot = Robot(c, period_ms=1, trace_path=trace)
        over_the_contour_start(robot, 5.0)
        tip = robot.peg_tip()
        robot.force_ref(tip)
        robot.speed(10.0)
        robot.compmove(
            Sensor.ForceSensor, tip, contour_point(robot, 40.0, 0.0), Force((0, 0, 5.0, 0, 0, 0)), After(0.6)
        )
        q = c.joint_positions()
        robot.close()
        c.close()
        return q

    q_traced = follow(str(tmp_path / "a.csv"))
    assert np.array_equal(follow(None), q_traced)
    follow(str(tmp_path / "b.csv"))
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
