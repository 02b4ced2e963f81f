"""Issue 23, Fig. 4a while sliding: the default law's orientation follow
(runtime/orientation_follow.py) and its rotational advice (runtime/rotational_advice.py).

One cell at 28 ms, shared by this module: Fig. 4a's motion with k33 and k44 Und along the
aluminium contour (bench/corners.py --fig4a runs it at 1, 4 and 28 ms and seeds 1-3), then the
peg pressing in place with k44 far past the advice, which the guard stops naming K(RX,RX) and
StableGain(RX). The rest works on the parts' own geometry and on the loop model, stepping
nothing."""

from __future__ import annotations

import math
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest

from april_lang.runtime import orientation_follow, rotational_advice, stability
from april_lang.runtime.contact_estimate import NormalFilter
from april_lang.runtime.robot import Robot
from april_lang.runtime.values import UND, After, Force, Gain, Sensor, Status
from bench.corners import fig4a_figures, fig4a_motion, read_compmove
from sim.simcell import SimCell

PERIOD = 28
PRESS = Force((0, 0, 10.0, 0, 0, 0))


@pytest.fixture(scope="module")
def cell():
    """The module's one cell (the tests after the run read its model only, stepping nothing)."""
    made = SimCell(seed=1)
    yield made
    made.close()


@pytest.fixture(scope="module")
def fig4a(cell) -> dict:
    """Fig. 4a sliding with k44 Und, then k44 = 5000 pressing in place: the figures, the
    statuses, the Unstable stop's message and StableGain(RX) after it."""
    with tempfile.TemporaryDirectory() as folder:
        trace = Path(folder) / "t.csv"
        robot = Robot(cell, period_ms=PERIOD, seed=1, trace_path=str(trace))
        warnings: list[str] = []
        robot.control.warning_sink = warnings.append
        sliding = fig4a_motion(robot)
        slid_until = cell.time()
        advised = robot.stable_gain(3)
        robot.gain(Gain.diagonal([0.01, 0.01, UND, 5000.0, 0.01, 0.01]))
        ringing = robot.compmove(Sensor.ForceSensor, robot.peg_tip(), robot.here(), PRESS, After(3.0))
        after = robot.stable_gain(3)
        y0 = robot.obj("contour")[1, 3]
        robot.close()
        rows = read_compmove(trace)
    slid = [r for r in rows if float(r["t"]) <= slid_until + 1e-9]
    stops = [r["stop"] for r in rows if r["stop"]]
    return {
        "sliding": Status(sliding),
        "figures": fig4a_figures(slid, y0),
        "ringing": Status(ringing),
        "stop": stops[0] if stops else "",
        "advised": advised,
        "after": after,
        "warnings": warnings,
    }


def test_fig4a_with_k44_und_keeps_the_peg_within_1_deg_of_the_face_while_sliding(fig4a):
    # 63 % before the follow: the peg kept its orientation, 20 deg off on the slopes
    assert fig4a["sliding"] == Status.EndReached
    got = fig4a["figures"]
    assert got["within"] >= 0.9
    assert got["least"] >= 0.5 and got["peak"] <= 2 * 10.0  # in contact, no corner's spike


def test_a_rotational_ringing_is_stopped_naming_the_rotational_gain_and_its_advice(fig4a):
    # before: fz rang with mx and the guard named K(Z,Z); the torque floor was 0.28 N·m
    assert fig4a["ringing"] == Status.Unstable
    stop = fig4a["stop"]
    assert stop.startswith("Unstable: mx oscillates") and "K(RX;RX) = 5000" in stop
    named = re.search(r"use ([0-9.e+]+) \(StableGain\(RX\)\)", stop)
    assert named is not None
    assert float(named.group(1)) == pytest.approx(fig4a["after"], rel=5e-3)


def test_a_rotational_gain_past_the_limit_is_warned_of_at_the_touch(fig4a):
    # the sliding run (k44 Und: the follow's) is warned of nothing; k44 = 5000 is past the limit
    (warning,) = fig4a["warnings"]
    assert warning.startswith("K(RX,RX) = 5000 (deg/s)/(N·m) is past the stable limit")
    assert warning.endswith("(StableGain(RX))")


def test_stable_gain_on_a_rotational_axis_is_the_loop_model_s_advice(fig4a):
    # the program's own k44 = 500 of programs/fig4a.april is near it; 5000 is past the critical
    assert 200.0 < fig4a["advised"] < 700.0
    assert fig4a["after"] == pytest.approx(fig4a["advised"], rel=0.05)


@pytest.mark.parametrize("period", [1, 4, 28])
def test_the_advice_is_a_third_of_the_critical_gain_or_less(fig4a, cell, period):
    robot = Robot(cell, period_ms=period, seed=1)
    tip = robot.peg_tip()
    for axis in (3, 4):
        k = rotational_advice.advised_gain(robot.control, tip, axis, 135.0)
        critical = rotational_advice.critical_gain(robot.control, tip, axis, 135.0)
        assert 0.0 < k <= critical / stability.GAIN_MARGIN * 1.001
    lp = rotational_advice.parameters(robot.control, tip, 3)
    inertia = lp.load_mass * 1e-3 / math.radians(1.0)
    assert 0.004 < inertia < 0.012  # about the peg's tip: the load's 0.7 kg some 0.1 m away


# ---------------------------------------------------------------- the parts, stepping nothing


def test_only_a_program_s_und_rotational_entry_with_no_torque_across_the_push_is_followed():
    und = np.diag([0.01, 0.01, UND, UND, 0.01, 0.01])
    zero = np.array([0, 0, 10.0, 0, 0, 0])
    push = [0.0, 0.0, 1.0]
    assert orientation_follow.followed_axes(und, zero, push) == [3]
    assert orientation_follow.followed_axes(np.diag([0.01, 0.01, UND, UND, UND, UND]), zero, push) == [3, 4]
    assert orientation_follow.followed_axes(None, zero, push) == []  # no K: the target's orientation
    assert orientation_follow.followed_axes(np.diag([0.01, 0.01, UND, 500, 0.01, 0.01]), zero, push) == []
    torque = np.array([0, 0, 10.0, 0.1, 0, 0])
    assert orientation_follow.followed_axes(und, torque, push) == []
    assert orientation_follow.followed_axes(und, zero, None) == []


def blind_follow(period: float = 0.004, gain: float = 20.0) -> orientation_follow.OrientationFollow:
    """A follow of rx about a ball centre 5 mm behind the tip, with no workcell."""
    return orientation_follow.OrientationFollow(
        axes=[3],
        push=np.array([0.0, 0.0, 1.0]),
        pivot=np.array([0.0, 0.0, -5.0]),
        pivot_flange=np.array([0.0, 0.0, 0.220, 1.0]),
        radius=5.0,
        sharp=False,
        gain=gain,
        max_rate=13.0,
        solids=None,
        period=period,
        normal_filter=NormalFilter(0.02, period),
    )


def test_the_follow_turns_about_the_ball_s_centre_toward_the_normal_less_friction():
    """The face tilted 0.5 deg about x, the tool sliding along +y on it with μ = 0.47: the force
    leans 25 deg toward the motion; the follow turns to the face, not to the force."""
    follow = blind_follow()
    tilt = math.radians(0.5)
    normal = np.array([0.0, -math.sin(tilt), math.cos(tilt)])  # into the face
    along = np.array([0.0, math.cos(tilt), math.sin(tilt)])  # the sliding direction on it
    force = 10.0 * normal + 4.7 * along
    twist = [0.0] * 6
    for k in range(40):
        flange = np.eye(4)
        flange[:3, 3] = along * 0.04e-3 * k  # 10 mm/s at 4 ms
        twist = follow.rate(flange, np.eye(3), force.tolist(), True)
    assert follow.normal is not None
    assert math.degrees(math.acos(min(1.0, float(follow.normal @ normal)))) < 0.05  # friction taken out
    # ω along z × n, toward the normal: +x here, the gain times 0.5 deg
    assert twist[3] == pytest.approx(20.0 * 0.5, rel=0.05)
    assert twist[4] == twist[5] == 0.0
    # the tip's velocity when the tool turns about the ball's centre: ω × (tip − centre), along y
    assert twist[1] == pytest.approx(-math.radians(twist[3]) * 5.0, rel=1e-9)
    assert twist[0] == twist[2] == 0.0


def test_the_follow_is_bounded_and_stops_out_of_contact():
    follow = blind_follow()
    tilt = math.radians(20.0)
    force = [0.0, -10.0 * math.sin(tilt), 10.0 * math.cos(tilt)]
    twist = follow.rate(np.eye(4), np.eye(3), force, True)
    assert abs(twist[3]) == pytest.approx(13.0)  # 20 deg × 20 (deg/s)/deg, bounded
    assert follow.rate(np.eye(4), np.eye(3), force, False) == [0.0] * 6
    wall = [10.0, 0.0, 0.0]  # 90 deg off the push: not the face slid on
    assert follow.rate(np.eye(4), np.eye(3), wall, True) == [0.0] * 6


@pytest.mark.parametrize("period", [0.001, 0.004, 0.028])
def test_the_follow_gain_overshoots_a_step_by_at_most_5_percent_within_the_margin(period):
    lp = stability.LoopParameters(period=period, load_mass=0.7, inertia_window=8)
    k = stability.follow_gain(lp)
    pose = stability.LoopParameters(period=period, inertia_window=8)
    assert k <= stability.critical_gain(pose, 1.0) / stability.GAIN_MARGIN * 1.001
    assert stability.step_peak(pose, 1.0, k) <= 1.0 + stability.FOLLOW_OVERSHOOT
    assert stability.spectral_radius(pose, 1.0, k) < 1.0
    assert stability.step_peak(pose, 1.0, 3.0 * k) > 1.0 + stability.FOLLOW_OVERSHOOT  # it binds


def test_off_the_workcell_s_faces_the_face_is_the_force_s(fig4a, cell):
    """Pressing on something the workcell does not hold (the ball 50 mm above the contour's
    solid), the follow takes the face from the force, as without a scene."""
    robot = Robot(cell, period_ms=PERIOD, seed=1)
    follow = blind_follow()
    follow.solids = robot.control.approach.solids
    assert follow.solids is not None
    above = robot.obj("contour")[:3, 3] + np.array([0.0, 30.0, 50.0])  # mm
    flange = np.eye(4)
    flange[:3, 3] = above * 1e-3 - follow.pivot_flange[:3]
    force = [0.0, -math.sin(math.radians(0.5)) * 10.0, math.cos(math.radians(0.5)) * 10.0]
    twist = follow.rate(flange, np.eye(3), force, True)
    assert follow.normal is not None and twist[3] == pytest.approx(10.0, rel=1e-6)


def test_the_pivot_is_the_centre_of_the_ball_at_the_tool_s_end(fig4a, cell):
    robot = Robot(cell, period_ms=28, seed=1)
    pivot, radius = orientation_follow.pivot_in_flange(robot.control)
    tip = np.asarray(cell.equipped().tip)[:3, 3]
    assert radius == pytest.approx(5.0)
    assert np.allclose(tip - pivot[:3], [0.0, 0.0, 0.005])
    robot.equip("sharp_peg")
    try:
        pivot, radius = orientation_follow.pivot_in_flange(robot.control)
        tip = np.asarray(cell.equipped().tip)[:3, 3]  # the point: a ball of 0.5 mm at it in the scene
        assert radius <= 1.0 and float(np.linalg.norm(tip - pivot[:3])) <= 1e-3
    finally:
        robot.equip("peg")
