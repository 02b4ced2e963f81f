"""Position-controlled motions: joint-interpolated (Move, MoveJ, Ready, Appro) and
straight-line (MoveS, Depart), and Delay.

Every motion is planned whole before the arm moves (so an unreachable pose or a
joint limit is reported first), then streamed to the backend as one joint
set-point per control period. Profiles are trapezoidal in a path parameter s ∈ [0, 1]:
for joint motions every joint follows the same s(t), timed by the joint that needs
longest under its velocity and acceleration limits; for straight lines s(t) is timed
by Speed (mm/s) and the rotation's angular-speed limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from april_lang.runtime import frames
from april_lang.runtime.values import Status

if TYPE_CHECKING:
    from april_lang.runtime.controller import Controller

JOINT_SPEED_FRACTION = 0.5  # of the backend's joint-speed limits
JOINT_ACCEL_TIME = 0.3  # s to reach a joint motion's top speed
LINE_ACCEL_TIME = 0.2  # s to reach Speed on a straight line
LINE_MAX_W = 45.0  # deg/s: orientation change on a straight line
LINE_KNOT_MM = 5.0  # straight lines are solved by IK every 5 mm or 2°, joints interpolated between
LINE_KNOT_DEG = 2.0
SETTLE_TOL = math.radians(0.01)  # a motion ends when the joints are this close to the goal ...
SETTLE_QD = math.radians(0.05)  # ... and this slow
SETTLE_MAX = 1.0  # s: waiting longer than this for settling is not an error, the motion just ends


@dataclass(frozen=True)
class Trapezoid:
    """A normalized trapezoidal profile: s from 0 to 1 in `duration` seconds."""

    duration: float
    accel_time: float

    @staticmethod
    def timed(length: float, vmax: float, accel_time: float) -> Trapezoid:
        """For a path of `length` at top speed vmax reached in accel_time."""
        if length <= 0.0 or vmax <= 0.0:
            return Trapezoid(0.0, 0.0)
        amax = vmax / accel_time
        if length >= vmax * accel_time:
            return Trapezoid(length / vmax + accel_time, accel_time)
        ta = math.sqrt(length / amax)
        return Trapezoid(2.0 * ta, ta)

    def top_rate(self) -> float:
        """The profile's top ds/dt (1/s)."""
        return 0.0 if self.duration <= 0.0 else 1.0 / (self.duration - self.accel_time)

    def at(self, t: float) -> tuple[float, float]:
        """(s, ds/dt) at time t."""
        total, ta = self.duration, self.accel_time
        if total <= 0.0 or t >= total:
            return 1.0, 0.0
        if t <= 0.0:
            return 0.0, 0.0
        vp = 1.0 / (total - ta)
        if t < ta:
            return 0.5 * vp / ta * t * t, vp * t / ta
        if t <= total - ta:
            return vp * (t - 0.5 * ta), vp
        rest = total - t
        return 1.0 - 0.5 * vp / ta * rest * rest, vp * rest / ta


def joint_motion(control: Controller, q_goal: np.ndarray, name: str) -> Status:
    """Move every joint to q_goal (rad) on one synchronized trapezoid."""
    q0 = control.q_set.copy()
    delta = q_goal - q0
    vmax = control.backend.velocity_limits() * JOINT_SPEED_FRACTION
    profile = max(
        (Trapezoid.timed(abs(d), v, JOINT_ACCEL_TIME) for d, v in zip(delta, vmax, strict=True)),
        key=lambda p: p.duration,
    )
    return _stream(control, name, profile, lambda s: q0 + s * delta, lambda s, ds: ds * delta, q_goal)


@dataclass(frozen=True)
class LinePlan:
    """A straight line solved by IK at knots evenly spaced in s; joints interpolated between."""

    path: np.ndarray  # (n, 6) rad
    profile: Trapezoid

    def q_at(self, s: float) -> np.ndarray:
        n = len(self.path)
        i = min(int(s * (n - 1)), n - 2)
        u = s * (n - 1) - i
        return self.path[i] + u * (self.path[i + 1] - self.path[i])

    def qd_at(self, s: float, ds: float) -> np.ndarray:
        n = len(self.path)
        i = min(int(s * (n - 1)), n - 2)
        return ds * (n - 1) * (self.path[i + 1] - self.path[i])


def plan_line(control: Controller, goal_tool_mm: np.ndarray) -> LinePlan | None:
    """Plan a straight line of the tool to goal (mm), orientation about a fixed axis, at Speed;
    None (control.refused_status says why) when a knot is out of reach or past a limit."""
    start_tool = control.here()
    tool_inv = frames.inverse(control.tool_mm)
    length = frames.distance(start_tool, goal_tool_mm)
    turn = math.degrees(
        float(np.linalg.norm(frames.rotation_vector(start_tool[:3, :3].T @ goal_tool_mm[:3, :3])))
    )
    knots_n = max(2, int(math.ceil(max(length / LINE_KNOT_MM, turn / LINE_KNOT_DEG))) + 1)
    knots = [control.q_set.copy()]
    for s in np.linspace(0.0, 1.0, knots_n)[1:]:
        pose = frames.interpolate(start_tool, goal_tool_mm, float(s)) @ tool_inv
        sol = control.solve_ik(pose, knots[-1])
        if sol is None:
            return None
        knots.append(sol)
    if length / control.speed_mm_s >= turn / LINE_MAX_W:
        profile = Trapezoid.timed(length, control.speed_mm_s, LINE_ACCEL_TIME)
    else:
        profile = Trapezoid.timed(turn, LINE_MAX_W, LINE_ACCEL_TIME)
    return LinePlan(np.array(knots), profile)


def line_motion(control: Controller, plan: LinePlan, name: str) -> Status:
    return _stream(control, name, plan.profile, plan.q_at, plan.qd_at, plan.path[-1])


def _stream(
    control: Controller, name: str, profile: Trapezoid, q_of_s, qd_of_s, q_goal: np.ndarray
) -> Status:
    """Stream the profile (set-points interpolated at every servo tick), then settle."""
    period = control.period_s
    t = 0.0
    # None unless the tool runs into a solid faster than it may (approach.py)
    cap = control.approach.plan(q_of_s, profile.top_rate())
    clock = 1.0  # the motion's clock against the real one: below 1 while the cap slows it

    def command_at(time: float) -> None:
        s, ds = profile.at(min(time, profile.duration))
        control.command_joints(q_of_s(s), qd_of_s(s, ds * clock))

    def command_slowed(time: float) -> None:
        command_at(t + (time - t) * clock)

    while t < profile.duration:
        sample = control.begin_period(name)
        if sample.stop is not None:
            return sample.stop
        clock = 1.0 if cap is None else cap.clock(*profile.at(t))
        control.end_period_interpolated(command_at if clock == 1.0 else command_slowed, t)
        t += period * clock
    control.command_joints(q_goal, np.zeros(6))
    waited = 0.0
    while waited < SETTLE_MAX:
        sample = control.begin_period(name)
        if sample.stop is not None:
            return sample.stop
        control.end_period()
        waited += period
        assert sample.qd is not None  # begin_period samples the joint speeds
        if np.max(np.abs(sample.q - q_goal)) < SETTLE_TOL and np.max(np.abs(sample.qd)) < SETTLE_QD:
            break
    return Status.Ok


def delay(control: Controller, seconds: float) -> Status:
    """Hold the last set-point for `seconds` of simulated time."""
    periods = int(round(seconds / control.period_s))
    for _ in range(periods):
        sample = control.begin_period("Delay")
        if sample.stop is not None:
            return sample.stop
        control.end_period()
    return Status.Ok


def joint_goal_for_tool(control: Controller, tool_pose_mm: np.ndarray) -> np.ndarray | None:
    """IK for a tool pose (mm) from the present set-point; None (and refused_status set) when impossible."""
    flange = tool_pose_mm @ frames.inverse(control.tool_mm)
    return control.solve_ik(flange, control.q_set)
