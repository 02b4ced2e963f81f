"""The default law's orientation follow: the tool turned to the face it slides on.

A program that leaves a rotational entry of its K Und, with a torque setpoint of 0, about an
axis across the push (Fig. 4a: k44 Und, the push along z), asks the default law for that axis.
The paper's law there would turn the tool until the torque about the compliance frame vanishes,
and while the tool slides that is not where the face's normal is: the moment vanishes with the
tool along the contact force, which friction tilts toward the motion by up to atan μ (25° on dry
aluminium). The default law turns the tool toward the face's normal instead, as a loop on the
arm's own pose:

    ω = k_f · θ · (a × n)/|a × n|       a the push axis, n the face's normal, θ the angle between

on the followed axes only (the others keep the law and the nominal motion), k_f from the loop
model with the angle as its reading (stability.follow_gain: the critical gain over the margin,
at most the gain whose step overshoots by 5 %), bounded to MAX_RATE. The turn is about the
centre of the tool end's ball (landing.tool_end: the round peg's hemisphere), not about the
tip: a ball turned about its centre stays where it is on the face, where one turned about its
lowest point sinks into it by R·(1 − cos θ) (0.3 mm at 20° with the 5 mm ball: 40 N on the
rigid contour). A sharp end turns about its tip.

The face's normal n: the workcell's, where the backend has a scene and the ball touches one of
its faces (the signed distance's gradient at the ball's centre: for a ball that is the contact's
normal, the face's on a face and rounding over an edge as the ball rolls over it); else (no
scene, or something the workcell does not hold under the tool) the measured force's direction with
friction taken out: friction acts along the sliding velocity, so the force's component along the
path of the last SLIDE_TIME is removed before the direction is taken (NormalFilter smooths it).
The follow acts in contact only; a normal more than MAX_ANGLE off the push (a wall ahead) is
not followed.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from april_lang.runtime import approach, corner_preview, damping, frames, landing, stability
from april_lang.runtime.contact_estimate import NormalFilter

if TYPE_CHECKING:
    from april_lang.runtime.controller import Controller

MAX_RATE = damping.MAX_NOMINAL_W  # deg/s: the turn no faster than a nominal rotation, and ...
# ... its flange no faster than a correction's bound (mm/s): a turn about the tool's end at ω moves
# the flange at ω·L (L = 220 mm with the peg), and the arm's servo follows a faster flange with an
# error at the tool's end that the rigid contact reads as newtons (at 30°/s, 115 mm/s at the
# flange, Fig. 4a's force swung 0-10 N at each corner at 28 ms; at 15°/s it held)
MAX_FLANGE_SPEED = damping.MAX_CORR_V
MAX_ANGLE = math.radians(45.0)  # a normal farther off the push is a wall, not the face slid on
PERPENDICULAR = 0.5  # a rotational axis is followed when |axis · push| is below this
SLIDE_TIME = 0.1  # s: the sliding direction from the pivot's path over this
MIN_SLIDE = 0.05  # mm the pivot must have moved over SLIDE_TIME for its direction to count
SHARP_PROBE = 1.0  # mm: a sharp end looks for the face this far back from its tip
LOCAL_ROOM = 60.0  # mm: the boxes within this of the pivot are kept, picked again at half of it
ALONG = 0.5  # mm: a tool end's ball holds the tip when its surface passes this close to it
# mm: the workcell's face is the one slid on when the ball's surface is this close to it; farther,
# the tool presses on something the workcell does not hold, and the force says where its face is
ON_FACE = 1.0
# the point itself and the central differences of corner_preview.face_normal about it, one call
PROBES = np.vstack([np.zeros(3), np.eye(3), -np.eye(3)]) * corner_preview.GRADIENT_STEP


def followed_axes(user: np.ndarray | None, setpoint: np.ndarray, push: list[float] | None) -> list[int]:
    """The rotational axes (3..5) the follow takes: a program's own K (`user`, None for none)
    leaves the entry Und, the torque setpoint is 0, and the axis lies across the push (unit,
    compliance frame). With no K at all the default law keeps the target's orientation."""
    if user is None or push is None:
        return []
    return [
        i
        for i in range(3, 6)
        if math.isnan(user[i, i]) and setpoint[i] == 0.0 and abs(push[i - 3]) < PERPENDICULAR
    ]


def pivot_in_flange(robot: Controller) -> tuple[np.ndarray, float]:
    """(the point the tool turns about, homogeneous in the flange, m; the radius of the ball it is
    the centre of, mm): the tool end's largest ball that holds the tip (landing.tool_end), else
    the tip itself (radius 0)."""
    backend = robot.backend
    tool = backend.equipped()
    tip = np.asarray(tool.tip)[:, 3]
    end = landing.tool_end(backend, tool.name, tip)
    if end is None:
        return tip, 0.0
    centres, radii = end
    holds = np.abs(np.linalg.norm(centres[:, :3] - tip[:3], axis=1) - radii) <= ALONG * frames.MM
    if not holds.any():
        return tip, 0.0
    best = int(np.argmax(np.where(holds, radii, -1.0)))
    return centres[best], float(radii[best]) / frames.MM


@dataclass
class OrientationFollow:
    axes: list[int]  # the followed rotational axes, 3..5
    push: np.ndarray  # the push, unit, compliance frame
    pivot: np.ndarray  # the point turned about, compliance frame, mm
    pivot_flange: np.ndarray  # the same, homogeneous in the flange, m
    radius: float  # mm, the ball's (SHARP_PROBE for a sharp end: where its face is looked for)
    sharp: bool  # no ball at the end: the face is looked for SHARP_PROBE back from the tip
    gain: float  # (deg/s)/deg
    max_rate: float  # deg/s: MAX_RATE, or less where the flange would pass MAX_FLANGE_SPEED
    solids: approach.Solids | None
    period: float  # s
    normal_filter: NormalFilter
    path: deque[np.ndarray] = field(default_factory=deque)  # the pivot's positions, world, mm
    local: approach.Solids | None = None
    picked_at: np.ndarray | None = None
    normal: np.ndarray | None = None  # the face's normal last followed, world (for the tests)

    def __post_init__(self) -> None:
        self.pivot_list = [float(v) for v in self.pivot]

    def rate(
        self, flange: np.ndarray, rotation: np.ndarray, force: list[float], touching: bool
    ) -> list[float]:
        """The follow's twist of the compliance frame (mm/s, deg/s, its axes) this period, with
        the flange at `flange` (4×4, m), the compliance frame turned `rotation` in the world, and
        the wrench's force `force` (N, compliance frame); zeros out of contact."""
        pivot = (flange @ self.pivot_flange)[:3] / frames.MM
        self.path.append(pivot)
        while len(self.path) > max(2, int(round(SLIDE_TIME / self.period)) + 1):
            self.path.popleft()
        if not touching:
            self.normal_filter.update(None)
            self.normal = None
            return [0.0] * 6
        push = rotation @ self.push
        n = self.face(pivot, push, rotation @ np.array(force))
        self.normal = n
        if n is None:
            return [0.0] * 6
        (a0, a1, a2), (n0, n1, n2) = push.tolist(), n.tolist()  # plain floats: numpy's cross costs
        c0, c1, c2 = a1 * n2 - a2 * n1, a2 * n0 - a0 * n2, a0 * n1 - a1 * n0  # a × n
        s = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
        theta = math.atan2(s, a0 * n0 + a1 * n1 + a2 * n2)
        if theta > MAX_ANGLE or s < 1e-12:
            return [0.0] * 6
        scale = math.degrees(theta) * self.gain / s
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rotation.tolist()
        turn = (  # deg/s, compliance axes: rotationᵀ · (a × n) · scale
            (r00 * c0 + r10 * c1 + r20 * c2) * scale,
            (r01 * c0 + r11 * c1 + r21 * c2) * scale,
            (r02 * c0 + r12 * c1 + r22 * c2) * scale,
        )
        w = [turn[i - 3] if i in self.axes else 0.0 for i in (3, 4, 5)]
        size = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
        if size > self.max_rate:
            w = [v * self.max_rate / size for v in w]
        # the origin's velocity when the tool turns about the pivot: ω × (origin − pivot)
        w0, w1, w2 = (math.radians(v) for v in w)
        q0, q1, q2 = (-v for v in self.pivot_list)
        return [w1 * q2 - w2 * q1, w2 * q0 - w0 * q2, w0 * q1 - w1 * q0, w[0], w[1], w[2]]

    def face(self, pivot: np.ndarray, push: np.ndarray, force: np.ndarray) -> np.ndarray | None:
        """The normal of the face slid on (unit, world, into it): the workcell's where the tool's
        end is on one of its faces (within ON_FACE), else the force's direction less its
        component along the sliding path."""
        if self.solids is not None:
            point = pivot + SHARP_PROBE * (-push) if self.sharp else pivot
            local = self.around(point)
            if len(local.centres):
                d = local.distance((point[None, :] + PROBES) * frames.MM) / frames.MM
                if abs(float(d[0]) - self.radius) <= ON_FACE:  # the ball on one of the workcell's faces
                    self.normal_filter.update(None)
                    return corner_preview.gradient_normal(d[1:4], d[4:])
        slide = self.path[-1] - self.path[0]
        size = float(np.linalg.norm(slide))
        f = force
        if size >= MIN_SLIDE:
            t = slide / size
            f = force - (force @ t) * t
        seen = self.normal_filter.update(_unit(f))
        return None if seen is None else np.array(seen)

    def around(self, point: np.ndarray) -> approach.Solids:
        """The boxes within LOCAL_ROOM of `point` (mm), picked again once it has moved half of it."""
        assert self.solids is not None
        far = self.picked_at is None or float(np.linalg.norm(point - self.picked_at)) > LOCAL_ROOM / 2
        if self.local is None or far:
            self.local = self.solids.near(point * frames.MM, LOCAL_ROOM * frames.MM)
            self.picked_at = point
        return self.local


def _unit(v: np.ndarray) -> list[float] | None:
    n = float(np.linalg.norm(v))
    return None if n < 1e-9 else (v / n).tolist()


def plan(
    robot: Controller,
    axes: list[int],
    push: list[float],
    ref: np.ndarray,
    loop: stability.LoopParameters,
    smoothing: float,
) -> OrientationFollow | None:
    """The follow of a force motion with compliance frame `ref` (relative to the flange, mm)
    pushing along `push` (unit, compliance frame) on `axes`, `loop` its force loop; None when
    there are none. `smoothing`: s, the time constant of the force normal's filter."""
    if not axes:
        return None
    pivot_flange, radius = pivot_in_flange(robot)
    in_ref = frames.inverse(ref)
    p = pivot_flange[:3] / frames.MM
    pivot = in_ref[:3, :3] @ p + in_ref[:3, 3]
    return OrientationFollow(
        axes=axes,
        push=np.array(push),
        pivot=pivot,
        pivot_flange=pivot_flange,
        radius=SHARP_PROBE if radius == 0.0 else radius,
        sharp=radius == 0.0,
        gain=stability.follow_gain(loop),
        max_rate=min(MAX_RATE, math.degrees(MAX_FLANGE_SPEED / max(float(np.linalg.norm(p)), 1e-9))),
        solids=robot.approach.solids,
        period=robot.period_s,
        normal_filter=NormalFilter(smoothing, robot.period_s),
    )
