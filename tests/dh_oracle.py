"""The tests' own PUMA 560: an independent oracle for the arm model (sim/kinematics.py) and the
simulated arm (sim/data/puma560.urdf).

The standard-DH table, the joint limits and the reference sheet's flange checks are typed
again here from the reference data, and the forward kinematics is written from elementary
rotations and translations, so that a test against it shares no number and no line of code
with what it tests. Nothing outside tests/ may import this module.
"""

from __future__ import annotations

import math

import numpy as np

# d (m), a (m), alpha (deg) per joint, standard DH: T = Rz(θ)·Tz(d)·Tx(a)·Rx(α)
TABLE = [
    (0.6718, 0.0, 90.0),
    (0.0, 0.4318, 0.0),
    (0.15005, 0.0203, -90.0),
    (0.4318, 0.0, 90.0),
    (0.0, 0.0, -90.0),
    (0.0, 0.0, 0.0),
]
LIMITS_DEG = [(-160, 160), (-45, 225), (-225, 45), (-110, 170), (-100, 100), (-266, 266)]
LOWER = np.radians([lo for lo, _ in LIMITS_DEG])
UPPER = np.radians([hi for _, hi in LIMITS_DEG])
NAMED_DEG = {
    "qz": (0, 0, 0, 0, 0, 0),
    "qr": (0, 90, -90, 0, 0, 0),  # READY
    "qs": (0, 0, -90, 0, 0, 0),
    "qn": (0, 45, -180, 0, 45, 0),
}
# The flange's position (m, to 0.1 mm) at the named poses, as the reference sheet prints it.
REFERENCE_P = {
    "qz": (0.4521, -0.1500, 1.1036),
    "qr": (0.0203, -0.1500, 1.5354),
    "qs": (0.8636, -0.1501, 0.6515),
    "qn": (0.5963, -0.1501, 0.6575),
}


def elementary(kind: str, v: float) -> np.ndarray:
    """One of Rz(v), Rx(v) (rad), Tz(v), Tx(v) (m), 4×4."""
    m = np.eye(4)
    c, s = math.cos(v), math.sin(v)
    if kind == "rz":
        m[:2, :2] = [[c, -s], [s, c]]
    elif kind == "rx":
        m[1:3, 1:3] = [[c, -s], [s, c]]
    elif kind == "tz":
        m[2, 3] = v
    elif kind == "tx":
        m[0, 3] = v
    return m


def reference_frames(q: np.ndarray) -> list[np.ndarray]:
    """DH frames 1..6 in the world (the last is the flange)."""
    frames, t = [], np.eye(4)
    for theta, (d, a, alpha) in zip(q, TABLE, strict=True):
        t = t @ elementary("rz", theta) @ elementary("tz", d) @ elementary("tx", a)
        t = t @ elementary("rx", math.radians(alpha))
        frames.append(t)
    return frames


def reference_fk(q: np.ndarray) -> np.ndarray:
    """The flange in the world, 4×4, m."""
    return reference_frames(q)[-1]
