"""The over-force test: a wrench's components against their limits, with one period of
prediction, and the words that say which component passed which limit (docs/safety.md).

Pure functions on floats: the control periods (controller.py) call them on every period with the
force-frame wrench against ForceLimit and with the raw reading against the sensor's rating.
"""

from __future__ import annotations

import numpy as np

RATED_LIMIT = (58.8, 58.8, 58.8, 3.92, 3.92, 1.96)  # N, N·m: the sensor's range (docs/contract.md)
RATED = np.array(RATED_LIMIT)
AXIS_NAMES = ("fx", "fy", "fz", "mx", "my", "mz")
# The over-force checks (Controller.check_force): the raw reading against the sensor's rating, per
# axis of the sensor's own frame, and the compensated wrench against ForceLimit in the force frame.
# A raw component at this fraction of its rating is taken as clipped: the sensor saturates at
# its rating (sim/sensors/force.py), so a reading there says "at least this much".
SATURATED = 0.999
# The rating check's one-period prediction counts from this fraction of the rating on: below it a
# growing raw component is a transient (a corner of the contour, the load's own inertia), not a
# load about to pass the rating (on the rigid contour Table 1(a) at 20 mm/s has the sensor's mx
# jump toward 3.9 N·m in one period while its true peak is 0.79 of it).
PREDICT_FROM = 0.9


def over_limit(
    now: list[float], before: list[float] | None, limits, saturating: bool, predict_from: float = 0.0
) -> int | None:
    """The first component over its limit now, or that will be after one more period growing as
    it grew in the last one; None when none is. ``before`` None: the first period of a motion,
    which has no trend yet and is not stopped for a load it starts with. A component that is
    shrinking is not stopped either, over or not: a motion that relieves the load may go on (a
    Depart after a tolerated stop). ``saturating``: a component at SATURATED of its limit reads
    clipped and counts as over while it is not shrinking; ``predict_from``: the prediction counts
    only for a component at that fraction of its limit or more."""
    f0, f1, f2, f3, f4, f5 = now
    p0, p1, p2, p3, p4, p5 = now if before is None else before  # no growth yet
    l0, l1, l2, l3, l4, l5 = limits
    # all twelve bounds at once first, unrolled: this runs every period, mostly far below
    if (
        abs(f0) < l0 * SATURATED
        and abs(f1) < l1 * SATURATED
        and abs(f2) < l2 * SATURATED
        and abs(f3) < l3 * SATURATED
        and abs(f4) < l4 * SATURATED
        and abs(f5) < l5 * SATURATED
        and abs(2.0 * f0 - p0) <= l0
        and abs(2.0 * f1 - p1) <= l1
        and abs(2.0 * f2 - p2) <= l2
        and abs(2.0 * f3 - p3) <= l3
        and abs(2.0 * f4 - p4) <= l4
        and abs(2.0 * f5 - p5) <= l5
    ):
        return None
    if before is None:
        return None
    for i, (f, p, limit) in enumerate(zip(now, before, limits, strict=True)):
        if abs(f) < abs(p):
            continue  # shrinking
        over = abs(f) >= limit * SATURATED if saturating else abs(f) > limit
        if over or (abs(2.0 * f - p) > limit and abs(f) >= predict_from * limit):
            return i
    return None


def component_message(i: int, value: float, before: float, frame: str, name: str, limit: float) -> str:
    """Component i in the frame named, and whether it is past the limit or only would be after one
    more period growing as it grew in the last (over_limit's prediction)."""
    unit = "N" if i < 3 else "N·m"
    what = f"{AXIS_NAMES[i]} = {value:.2f} {unit} in the {frame}"
    if abs(value) >= limit * SATURATED:
        return what + f" at or past {name} {limit:.2f} {unit}"
    growth = abs(value) - abs(before)
    return (
        what
        + f", up {growth:.2f} {unit} in the last period: one more such would pass {name} {limit:.2f} {unit}"
    )
