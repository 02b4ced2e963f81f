"""Argument checks of the library procedures: every REAL a robot procedure takes is finite and
in its range before anything moves, else a runtime error at the call (exit 3) that names the
procedure, the parameter, its unit and the range.

The bounds are generous: they keep what cannot be meant (a NaN joint angle, an infinite speed, a
negative time) and what would overflow the arithmetic downstream (a gain of 1e300) away from the
arm, not a judgement of what is wise.
"""

from __future__ import annotations

import math

from april_lang.runtime.errors import RuntimeFault
from april_lang.stdlib.lazy import LazyModule

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    import numpy as np

    from april_lang.stdlib.native import NativeContext
else:
    np = LazyModule("numpy")  # (by the first check of a frame: stdlib/lazy.py)

MAX_SPEED = 1000.0  # mm/s: Speed (the PUMA 560's tool tops out near 1 m/s)
MAX_TIME = 3600.0  # s: Delay, After
MAX_LENGTH = 1.0e6  # mm: a coordinate or distance (1 km; the cell is 2 m across)
MAX_ANGLE = 1.0e6  # deg
MAX_FORCE = 1.0e6  # N, N·m: a setpoint or threshold component
MAX_GAIN = 1.0e6  # a K or C entry
MAX_DISTANCE = 1.0e6  # mm: an IR distance (NoEcho is 1e6)


def number(value: float) -> str:
    return f"{value:g}"


def real(proc: str, name: str, value: float, unit: str, low: float, high: float, und: bool = False) -> float:
    """value when it is finite and within low .. high (Und too when ``und``), else a RuntimeFault."""
    if und and math.isnan(value):
        return value
    if math.isfinite(value) and low <= value <= high:
        return value
    allowed = f"{number(low)} .. {number(high)}{' ' + unit if unit else ''}"
    if und:
        allowed += " or Und"
    return fault(f"{proc}: {name} must be {allowed}, not {number(value)}")


def positive(proc: str, name: str, value: float, unit: str, high: float) -> float:
    """value when it is finite, above 0 and at most high."""
    if math.isfinite(value) and 0.0 < value <= high:
        return value
    return fault(f"{proc}: {name} must be above 0 and at most {number(high)} {unit}, not {number(value)}")


def reals(proc: str, names: str, values, unit: str, limit: float, und: bool = False) -> tuple[float, ...]:
    """Each of values within ±limit (Und too when ``und``); names: one letter or word per value."""
    labels = names.split()
    return tuple(real(proc, labels[i], v, unit, -limit, limit, und) for i, v in enumerate(values))


def frame(proc: str, name: str, f: np.ndarray) -> np.ndarray:
    """A FRAME whose entries are all finite (Compose of huge frames can overflow)."""
    if not np.all(np.isfinite(f)):
        fault(f"{proc}: {name} is not a finite frame (a coordinate overflowed or is NaN)")
    return f


def result_frame(proc: str, f: np.ndarray) -> np.ndarray:
    """A FRAME a procedure made, which must be finite too."""
    if not np.all(np.isfinite(f)):
        fault(f"{proc}: the result overflows (a coordinate is not finite)")
    return f


def fault(message: str):
    raise RuntimeFault(message)


# ---------------------------------------------------------------- plausibility warnings
# A value that is legal but looks like it was written in another unit (Speed in m/s, an angle
# in radians, a length in metres) gets a warning at the call, FILE:LINE:COL: warning: ...,
# naming the unit expected; the call goes on with the value as given. Each call site warns once.

SLOW_SPEED = 1.0  # mm/s: a Speed below this looks like m/s (0.05 m/s is 50 mm/s)
SHORT_LENGTH = 1.0  # mm: a Depart/Appro distance below this looks like metres
NEAR_ORIGIN = 2.0  # mm: a motion's target this close to the world's origin looks like metres
RADIAN_TOLERANCE = 0.005  # an angle this close to a multiple of π/12 (15°) looks like radians


def warn(ctx: NativeContext, message: str) -> None:
    """A warning at the call being executed, once per call site (a loop warns once)."""
    seen = ctx.state.setdefault("args.warned", set())
    key = (ctx.code_file() if ctx.code_file is not None else None, ctx.line, ctx.col, message)
    if key in seen:
        return
    seen.add(key)
    if ctx.warn is not None:
        ctx.warn(message)


def check_speed_unit(ctx: NativeContext, proc: str, v: float) -> None:
    if 0.0 < v < SLOW_SPEED:
        warn(
            ctx,
            f"{proc}: {number(v)} mm/s is very slow and looks like m/s: speeds are in mm/s "
            f"({number(v)} m/s is {number(v * 1000.0)} mm/s)",
        )


def looks_like_radians(value: float) -> bool:
    """Not a whole number of degrees, within ±2π, and at a multiple of π/12 (0.2618, 0.5236,
    0.7854, 1.5708, 3.1416, ...), as an angle written in radians usually is."""
    if value == round(value) or abs(value) > 2.0 * math.pi + RADIAN_TOLERANCE:
        return False
    steps = abs(value) / (math.pi / 12.0)
    return abs(steps - round(steps)) * (math.pi / 12.0) <= RADIAN_TOLERANCE and round(steps) > 0


def check_angle_units(ctx: NativeContext, proc: str, names: str, values: tuple[float, ...]) -> None:
    """A warning for each angle that looks like radians: angles are in degrees."""
    for name, value in zip(names.split(), values, strict=True):
        if looks_like_radians(value):
            warn(
                ctx,
                f"{proc}: {name} = {number(value)} degrees looks like an angle in radians: angles are "
                f"in degrees ({number(value)} rad is {math.degrees(value):.4g} degrees)",
            )


def check_length_unit(ctx: NativeContext, proc: str, name: str, d: float) -> None:
    """A motion's distance under a millimetre looks like metres."""
    if 0.0 < abs(d) < SHORT_LENGTH:
        warn(
            ctx,
            f"{proc}: {name} = {number(d)} mm is under a millimetre and looks like metres: lengths "
            f"are in mm ({number(d)} m is {number(d * 1000.0)} mm)",
        )


def check_target_unit(ctx: NativeContext, proc: str, f: np.ndarray) -> None:
    """A motion's target (a tool pose in the world) within NEAR_ORIGIN of the world's origin,
    which is on the floor under the arm: a position written in metres."""
    distance = float(np.linalg.norm(f[:3, 3]))
    if 0.0 < distance < NEAR_ORIGIN:
        x, y, z = (number(float(v)) for v in f[:3, 3])
        warn(
            ctx,
            f"{proc}: the target ({x}, {y}, {z}) mm is {distance:.3g} mm from the world's origin and "
            "looks like metres: positions are in mm",
        )
