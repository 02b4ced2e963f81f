"""The default law's corner preview: slow down before a change of face, and through it.

In contact the tangent feed-forward (damping.tangent_feedforward) keeps the nominal motion on
the face the force says the tool is on. At a change of face it is wrong until the surface
tracker has the new face (contact_estimate.SurfaceTracker: 0.3 s and 1 mm of steady sliding),
and meanwhile feedback alone follows the new face, with a force error of

    ΔF = v·sin θ / k        (v the speed along the surface, θ the change of face, k the gain)

which on the rigid contour at 28 ms (k = 0.23) is 15 N at 10 mm/s over a 20° corner: the peaks at
the concave corners and the lift-offs at the convex ones. Speed is a bound, not a promise: the
preview looks ahead along the tool's path on the workcell's solids (approach.Solids, the cell's
scene) and bounds the speed along the surface near a change of face to

    v_corner = k · CORNER_FORCE · |Fd| / sin θ

rising from there at 1/τ per mm of clear path ahead (τ: landing.py's, three times the command's
delay), so that the motion brakes to it before the corner and keeps it until the tracker has
taken up the new face (then the path ahead runs along the face again).

How it sees a corner: probes along the tangent of the face the tool is on (the tracked normal;
before it is known, the push), raised PROBE_HEIGHT off it, every PROBE_STEP. On the face each
probe's distance to the solids is the one here (PROBE_HEIGHT, and on a tilted face a little
more: the peg's ball touches it off its axis); a face ahead that rises into the path (a
concave corner) brings it nearer, one that falls away (convex) takes it farther. The first probe
off by DEVIATION is where the face changes; the deviation's growth beyond it is sin θ (the probe
line runs at θ to the new face), read over the probes 1–3 mm past the change, and taken as
sin 45° (the steepest slope the feed-forward follows) when they do not reach so far.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from april_lang.runtime import approach, frames

CORNER_FORCE = 0.5  # of |Fd|: the force error feedback alone may carry through a change of face
# mm off the face, two lines of probes: the low one sees a face falling away (convex) within
# a millimetre of its edge; the high one a face rising into the path where a tool end of that
# radius (the peg's ball) meets it, before the corner
PROBE_HEIGHTS = (1.0, 5.0)
PROBE_STEP = 0.5  # mm between probes
DEVIATION = 0.2  # mm: a probe this far off the one here sees another face
CLEAR_AHEAD = 4.0  # mm looked ahead beyond the braking distance
SLOPE_SPAN = (1.0, 3.0)  # mm past the change over which the deviation's growth gives sin θ
STEEPEST = math.sin(math.radians(45.0))  # sin θ assumed when the probes do not reach past the change
GRADIENT_STEP = 0.05  # mm: the central differences of the face's normal
LOCAL_ROOM = 60.0  # mm: the boxes kept near the tool are those within this
MARGIN = 2.5  # mm before the change the speed is down to v_corner (the peg's ball meets a rising face early)


@dataclass
class CornerPreview:
    solids: approach.Solids
    tip: np.ndarray  # homogeneous, in the flange, m
    time_constant: float  # s: τ
    # the boxes near the tool (the look ahead reaches a few centimetres: the cell's other boxes
    # are left out of each period's distances), and where the tip was when they were picked
    local: approach.Solids | None = None
    picked_at: np.ndarray | None = None

    def speed_limit(
        self,
        flange: np.ndarray,
        tracked: list[float],
        direction: list[float],
        speed: float,
        approach_rate: float,
    ) -> float:
        """mm/s: the speed along the surface allowed now, with the flange at `flange` (4×4, m),
        the tracker's normal `tracked` (unit, world, into the surface), the path's `direction`
        (world) at `speed` mm/s, and approach_rate = k·|Fd| (the corner speed is
        CORNER_FORCE·approach_rate / sin θ)."""
        tip = (flange @ self.tip)[:3] / frames.MM  # mm
        reach = speed * self.time_constant + CLEAR_AHEAD
        solids = self.around(tip, reach)
        t = np.array(tracked)
        n = face_normal(solids, tip - PROBE_HEIGHTS[0] * t)
        if n is None:
            return speed
        d = np.array(direction)
        d = d - (d @ n) * n
        size = float(np.linalg.norm(d))
        if size < 1e-9:
            return speed
        d /= size
        # the tracker's face against the workcell's: the feed-forward is off by the angle between
        (a0, a1, a2), (b0, b1, b2) = n.tolist(), tracked
        c0, c1, c2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0  # n × tracked
        mismatch = (c0 * c0 + c1 * c1 + c2 * c2) ** 0.5
        limit = CORNER_FORCE * approach_rate / max(mismatch, 1e-6)
        s = np.arange(0.0, reach + PROBE_STEP, PROBE_STEP)  # mm along the path
        line = tip[None, :] + s[:, None] * d[None, :]
        probes = np.vstack([line - h * n for h in PROBE_HEIGHTS])
        gap = (solids.distance(probes * frames.MM) / frames.MM).reshape(len(PROBE_HEIGHTS), len(s))
        # from the probe here (a tilted face holds the ball's tip off it); the line that sees first
        deviation = np.abs(gap - gap[:, :1]).max(axis=0)
        off = np.nonzero(deviation > DEVIATION)[0]
        if len(off) == 0:
            return min(speed, limit)
        first = int(off[0])
        past = s - s[first]
        span = (past >= SLOPE_SPAN[0]) & (past <= SLOPE_SPAN[1])
        sin_theta = STEEPEST
        if span.sum() >= 2:  # the least-squares slope of the deviation over the span
            x, y = past[span], deviation[span]
            x0 = x - x.mean()
            sin_theta = float(np.clip((x0 @ y) / (x0 @ x0), 0.1, 1.0))
        corner = CORNER_FORCE * approach_rate / sin_theta
        return min(speed, limit, corner + max(s[first] - MARGIN, 0.0) / self.time_constant)

    def around(self, tip: np.ndarray, reach: float) -> approach.Solids:
        """The boxes within reach of the tip (mm), picked again once it has moved LOCAL_ROOM/2."""
        moved = self.picked_at is None or float(np.linalg.norm(tip - self.picked_at)) > LOCAL_ROOM / 2
        if self.local is None or moved or reach + PROBE_HEIGHTS[-1] > LOCAL_ROOM / 2:
            radius = max(LOCAL_ROOM, 2.0 * (reach + PROBE_HEIGHTS[-1]))
            self.local = self.solids.near(tip * frames.MM, radius * frames.MM)
            self.picked_at = tip
        return self.local


def face_normal(solids: approach.Solids, point: np.ndarray) -> np.ndarray | None:
    """The workcell's face nearest to `point` (mm, world): its normal into the solid (unit,
    world), from the signed distance's gradient; None off every solid's reach."""
    if len(solids.centres) == 0:
        return None
    offsets = np.vstack([np.eye(3), -np.eye(3)]) * GRADIENT_STEP
    d = solids.distance((point[None, :] + offsets) * frames.MM) / frames.MM
    return gradient_normal(d[:3], d[3:])


def gradient_normal(plus: np.ndarray, minus: np.ndarray) -> np.ndarray | None:
    """The normal into the solid (unit) from the signed distances (mm) GRADIENT_STEP along +x,
    +y, +z and along −x, −y, −z of a point; None where the gradient is too weak to be a face's."""
    g = (plus - minus) / (2.0 * GRADIENT_STEP)
    size = float(np.linalg.norm(g))
    return None if size < 0.5 else -g / size


def plan(solids: approach.Solids | None, tip: np.ndarray, time_constant: float) -> CornerPreview | None:
    return None if solids is None else CornerPreview(solids, tip, time_constant)
