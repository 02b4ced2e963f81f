"""The default proximity law's bounds: how fast C·(Dd − D) may change.

The proximity loop's correction turns the gripper with c'·(RF − LF). Where the face under a
beam changes (Table 1(b)'s corners) a beam's reading jumps by millimetres within a period:
its rays meet the edge's rounding far off its normal, and the new face at another incidence
(aluminium's sheen reads a face 20° off the beam 2–3 mm farther at 10 mm). The paper's law turns
the gripper at once by c'·Δd (10 (deg/s)/mm: at the 30°/s bound), and through the twist
filter's 20 ms that is an angular acceleration of 1,500°/s² (26 rad/s²): the empty gripper's
inertia (0.7 kg, its centre of mass 91 mm from ToolRef, about which it turns) read as up to
2.7 N on the wrist sensor at 1 and 4 ms (issue 23). This part bounds the change per
second of the correction the default C sends:

    |Δv| ≤ MAX_ACCEL · T        |Δω| ≤ MAX_TURN_ACCEL · T        (T the period)

on the translational and the rotational part, so that what the inertia puts on the sensor is
a few tenths of a newton: 0.7 kg × 0.8 m/s² = 0.56 N, 0.7 kg × 7 rad/s² × 91 mm = 0.45 N.
On a face the loop asks less of itself: its correction decays at 2c = 7 /s (z) and
k_θ = 2·b·c'·π/180 = 4.4 /s (θx), so its change per second is at most 7 × 50 = 350 mm/s² and
4.4 × 30 = 130°/s² at the correction's bounds (damping.MAX_CORR_V, MAX_CORR_W): the bounds act
on the jumps, and on the start from rest, where the paper's law steps to 50 mm/s in one period.

A program's own C is the paper's law exactly: CompMove uses this part only for the default C.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

MAX_ACCEL = 800.0  # mm/s²: the translational correction's change per second
MAX_TURN_ACCEL = 400.0  # deg/s²: the rotational correction's (7 rad/s²)


@dataclass
class CorrectionBounds:
    """The proximity correction of each period (mm/s, deg/s, compliance frame), its change
    from the last one bounded by MAX_ACCEL and MAX_TURN_ACCEL; from rest."""

    period: float  # s
    last: list[float] = field(default_factory=lambda: [0.0] * 6)

    def bound(self, dx: list[float]) -> list[float]:
        out = step_bounded(self.last[:3], dx[:3], MAX_ACCEL * self.period) + step_bounded(
            self.last[3:], dx[3:], MAX_TURN_ACCEL * self.period
        )
        self.last = out
        return out


def step_bounded(last: list[float], goal: list[float], most: float) -> list[float]:
    """goal, or the point `most` from last toward it when it is farther (three floats)."""
    s0, s1, s2 = goal[0] - last[0], goal[1] - last[1], goal[2] - last[2]
    size = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    if size <= most:
        return list(goal)
    k = most / size
    return [last[0] + s0 * k, last[1] + s1 * k, last[2] + s2 * k]
