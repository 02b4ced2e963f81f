"""The default law's landing: free space fast, the last millimetres slow.

Out of contact the paper's law gives the approach ż = k·Fd by itself; on a rigid contact the
gain that keeps the loop stable is small (0.23 (mm/s)/N at 28 ms), so a tool started 15 mm
above a surface took 13 s to touch it. That speed is what the contact can take at the touch
(a faster landing overshoots: the loop sees the force a period late), not what free space
needs. The workcell says where the surface is: the signed distance from the tool's end to the
cell's nearest solid (approach.Solids: the user's workcell, the backend's scene) is a lower
bound on the gap along any direction. The tool's end is its tip and the solids of the held tool
that the backend's scene puts on the flange, each as a ball it lies within (tool_end): a
round-ended peg's ball reaches a block's edge off its axis, where the tip point alone still
saw 2 mm of gap while the ball pressed the edge (past the end of the contour's block the
landing drove the ball into that edge at 11 mm/s: 30 N, OverForce). The landing adds to the
law's approach, along the push,

    w = min(v_cap, v_touch + max(gap − LANDING_MARGIN, 0) / τ) − v_touch      v_touch = k·|Fd|

so the tool runs fast in free space, brakes as the gap closes (exponentially, with time
constant τ) and covers the last LANDING_MARGIN at the law's own approach speed. τ is
LAG_FACTOR times the delay the command meets (one period, the twist filter and the servo):
with less, the braking loop, which sees the gap that late, would overshoot.

v_cap is the impact speed of approach.py (the arm's effective mass along the push on the
stiffest contact, the impact peaking at IMPACT_SHARE of the sensor's rating): a workcell wrong
by more than the margin makes a hard landing, never one past the rating. A backend without a
scene, or without the arm's inertia, gets no landing (the law's approach alone, as before).
A program's own K gets the landing too (force_loop.py: it shapes the nominal motion of every
force motion's contact axes), from that K's own approach k·|Fd|: the law, K·(Fd − Fc), stays
the program's exactly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from april_lang.runtime import approach, frames

if TYPE_CHECKING:
    from april_lang.runtime.controller import Controller
    from sim.backend import RobotBackend

LANDING_MARGIN = 0.5  # mm: the last of the gap run at the law's approach speed
LAG_FACTOR = 3.0  # τ over the command's delay (a loop ẋ = −x(t − δ)/τ rings once δ/τ > 1/e)
SERVO_LAG = 0.005  # s: the joint servo's lag behind its set-point (g = 0.2 per 1 ms tick)
FLANGE = 6  # a scene shape's parent: DH frame 6, the flange (sim/backend.py's Shape)


@dataclass
class Landing:
    """The landing of one force motion: the solids, the tip in the flange and the speeds."""

    solids: approach.Solids
    tip: np.ndarray  # homogeneous, in the flange, m
    time_constant: float  # s: τ
    cap: float  # mm/s: v_cap
    # the tool's end as balls (tool_end): centres (k, 4) homogeneous in the flange, m, and radii
    # (k,), m; None: the tip alone
    end: tuple[np.ndarray, np.ndarray] | None = None

    def gap(self, flange: np.ndarray) -> float:
        """mm: the least gap between the tool's end and the solids, with the flange at `flange`."""
        if self.end is None:
            tip = (flange @ self.tip)[:3]
            return float(self.solids.distance(tip[None])[0]) / frames.MM
        centres, radii = self.end
        return float((self.solids.distance((centres @ flange.T)[:, :3]) - radii).min()) / frames.MM

    def extra_speed(self, flange: np.ndarray, touch_speed: float) -> float:
        """mm/s along the push, on top of the law's approach touch_speed, with the flange at
        `flange` (4×4, m, world)."""
        gap = self.gap(flange)
        allowed = min(self.cap, touch_speed + max(gap - LANDING_MARGIN, 0.0) / self.time_constant)
        return max(allowed - touch_speed, 0.0)


def plan(robot: Controller, push_world: np.ndarray, period: float, filter_time: float) -> Landing | None:
    """The landing of a force motion pushing along push_world (unit, world) from where the arm
    is now; None where the backend cannot say where the solids are or what the arm weighs."""
    solids = robot.approach.solids
    if solids is None:
        return None
    backend = robot.backend
    mass = backend.effective_mass(backend.joint_positions(), push_world)
    if mass is None:
        return None
    planner = robot.approach
    cap = approach.impact_speed(planner.stiffness, float(mass), planner.rating) / frames.MM
    tool = backend.equipped()
    tip = np.asarray(tool.tip)[:, 3]
    return Landing(solids, tip, time_constant(period, filter_time), cap, tool_end(backend, tool.name, tip))


def tool_end(backend: RobotBackend, name: str, tip: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The held tool's end as balls that hold it: the tip (a ball of no size), each sphere of the
    tool's solids on the flange in the backend's scene, and each of its cylinders' end discs
    (the disc's centre, its radius). Centres (k, 4) homogeneous in the flange (m) and radii (k,)
    (m); None without a scene."""
    scene = backend.scene()
    if scene is None:
        return None
    centres, radii = [tip], [0.0]
    for shape in scene.shapes:
        if shape.parent != FLANGE or shape.name != name:
            continue
        pose = np.asarray(shape.pose)
        if shape.kind == "sphere":
            centres.append(pose[:, 3])
            radii.append(shape.size[0])
        elif shape.kind == "cylinder":
            r, length = shape.size
            for side in (-0.5, 0.5):
                centres.append(pose @ np.array([0.0, 0.0, side * length, 1.0]))
                radii.append(r)
    return np.array(centres), np.array(radii)


def time_constant(period: float, filter_time: float) -> float:
    """s: τ, LAG_FACTOR times the delay a command meets (the period, the twist filter, the servo)."""
    return LAG_FACTOR * (period + filter_time + SERVO_LAG)
