"""The stall bound of a CompMove: a motion whose end condition cannot come ends, with STATUS Stalled.

A CompMove runs until its end condition holds. Pressing with 4 N until ForceAbove(Z, 30), or
blocked short of a Reached target, it would run forever. The watch counts a period as progress
when the tool moves (STALL_MOVE_MM or STALL_TURN_DEG from where it was at the last progress) or
when the end condition comes measurably closer: the mean over CHECK_EVERY of how far each of its
conditions is from holding (|error| to the target for Reached, the force still missing for
ForceAbove, the distance still to go for DistBelow) drops by a step below the best mean seen so
far. Means, not single readings: the sensors' noise alone would otherwise set new records now
and then. STALL_TIME of simulated time without progress is a stall: the arm is stopped as by a
safety stop, Status() is Stalled, and with Tolerate(FALSE) the program halts (exit status 4).

An end condition that contains After never stalls: it ends by itself.
"""

from __future__ import annotations

import math

from april_lang.runtime.values import (
    AXES,
    IR_SENSORS,
    NO_ECHO,
    After,
    DistBelow,
    Either,
    EndCond,
    ForceAbove,
    Reached,
)

STALL_TIME = 5.0  # s of simulated time without progress toward the end condition
CHECK_EVERY = 0.25  # s: the means are taken over this long
STALL_MOVE_MM = 0.5  # mm the tool moves ...
STALL_TURN_DEG = 0.5  # ... or degrees it turns: progress
REACHED_STEP = (0.5, 0.5)  # mm, degrees: Reached comes closer by this much: progress
FORCE_STEP = (0.25, 0.025)  # N, N·m: ForceAbove's force missing shrinks by this much ...
FORCE_STEP_FRACTION = 0.02  # ... or by this fraction of its threshold, whichever is larger
DISTANCE_STEP = 0.5  # mm: DistBelow's distance still to go
FAR_MM = 100.0  # an IR sensor that sees nothing counts as this far (NoEcho would swamp the mean)


def ends_by_itself(end: EndCond) -> bool:
    if isinstance(end, After):
        return True
    if isinstance(end, Either):
        return ends_by_itself(end.first) or ends_by_itself(end.second)
    return False


def conditions_of(end: EndCond) -> list[EndCond]:
    """The Reached, ForceAbove and DistBelow conditions of an end condition, Either unfolded."""
    if isinstance(end, Either):
        return conditions_of(end.first) + conditions_of(end.second)
    return [end]


def watch(end: EndCond) -> StallWatch | None:
    """The watch of a CompMove with this end condition, None when it ends by itself."""
    return None if ends_by_itself(end) else StallWatch(conditions_of(end))


def missing(cond: EndCond, error: list[float], fc: list[float], ir) -> float:
    """How far cond is from holding this period (mm, degrees, N or N·m)."""
    if isinstance(cond, Reached):
        return abs(error[cond.axis])
    if isinstance(cond, ForceAbove):
        return max(0.0, cond.force - abs(fc[cond.axis]))
    if isinstance(cond, DistBelow):
        d = ir[cond.sensor] if ir is not None else NO_ECHO
        return max(0.0, min(float(d), FAR_MM) - cond.distance)
    raise TypeError(f"not an end condition: {cond!r}")


def step_of(cond: EndCond) -> float:
    if isinstance(cond, Reached):
        return REACHED_STEP[cond.axis >= 3]
    if isinstance(cond, ForceAbove):
        return max(FORCE_STEP[cond.axis >= 3], FORCE_STEP_FRACTION * cond.force)
    return DISTANCE_STEP


def describe(cond: EndCond, mean: float) -> str:
    """The condition and where it stands, for the Stalled message."""
    if isinstance(cond, Reached):
        unit = "mm" if cond.axis < 3 else "degrees"
        return f"Reached({AXES[cond.axis]}) with {AXES[cond.axis]} still {mean:.1f} {unit} from the target"
    if isinstance(cond, ForceAbove):
        unit = "N" if cond.axis < 3 else "N·m"
        name = ("fx", "fy", "fz", "mx", "my", "mz")[cond.axis]
        return (
            f"ForceAbove({AXES[cond.axis]}, {cond.force:g}) with |{name}| staying near "
            f"{cond.force - mean:.2f} {unit}"
        )
    assert isinstance(cond, DistBelow)
    seen = "nothing" if mean + cond.distance >= FAR_MM else f"{mean + cond.distance:.1f} mm"
    sensor = IR_SENSORS[cond.sensor]
    return f"DistBelow({sensor}, {cond.distance:g}) with {sensor} reading {seen}"


class StallWatch:
    def __init__(self, conditions: list[EndCond], stall_time: float = STALL_TIME):
        self.conditions = conditions
        self.steps = [step_of(c) for c in conditions]
        self.stall_time = stall_time
        self.sums = [0.0] * len(conditions)
        self.count = 0
        self.best = [math.inf] * len(conditions)
        self.means = [math.inf] * len(conditions)
        self.last_progress = 0.0  # s of the motion
        self.next_check = CHECK_EVERY
        self.anchor: list[list[float]] | None = None  # the flange pose's rows (m) at the last progress

    def period(
        self, elapsed: float, rows: list[list[float]], error: list[float], fc: list[float], ir
    ) -> str | None:
        """Called each period the motion goes on (elapsed: its time so far, s; rows: the flange
        pose's, m). The Stalled message once STALL_TIME has passed without progress, else None."""
        sums = self.sums
        for i, cond in enumerate(self.conditions):
            sums[i] += missing(cond, error, fc, ir)
        self.count += 1
        if elapsed + 1e-9 < self.next_check:
            return None
        self.next_check = elapsed + CHECK_EVERY
        means = [s / self.count for s in sums]
        self.sums, self.count, self.means = [0.0] * len(sums), 0, means
        closer = False
        for i, mean in enumerate(means):
            if mean <= self.best[i] - self.steps[i] or (self.best[i] == math.inf):
                self.best[i] = mean
                closer = True
        if closer or self.moved(rows):
            self.anchor = [list(r) for r in rows[:3]]
            self.last_progress = elapsed
            return None
        if elapsed - self.last_progress < self.stall_time - 1e-9:
            return None
        what = " or ".join(describe(c, m) for c, m in zip(self.conditions, means, strict=True))
        return (
            f"CompMove made no progress for {self.stall_time:g} s toward its end condition {what}, "
            f"and the tool has not moved {STALL_MOVE_MM:g} mm or turned {STALL_TURN_DEG:g} degrees: "
            "the end condition cannot come (add After(t) to the end condition with Either to bound "
            "a motion by time)"
        )

    def moved(self, rows: list[list[float]]) -> bool:
        """Whether the flange is STALL_MOVE_MM or STALL_TURN_DEG from the anchor pose."""
        a = self.anchor
        if a is None:
            return True
        dx, dy, dz = rows[0][3] - a[0][3], rows[1][3] - a[1][3], rows[2][3] - a[2][3]
        if (dx * dx + dy * dy + dz * dz) * 1e6 >= STALL_MOVE_MM**2:
            return True
        # the angle between the two rotations: trace(Raᵀ·R) = 1 + 2 cos θ
        trace = sum(a[i][j] * rows[i][j] for i in range(3) for j in range(3))
        cos_turn = max(-1.0, min(1.0, (trace - 1.0) / 2.0))
        return math.degrees(math.acos(cos_turn)) >= STALL_TURN_DEG
