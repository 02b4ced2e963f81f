"""The generalized-damping control law of the paper's §3.2, on plain data.

    force:     ΔẊc = K · (Fd − Fc)          Fc = cMs · Fs (done by the caller)
    proximity: ΔẊc = C · (Dd − Dc)
    both:      Ẋc  = Ẋd + ΔẊc              (then rQc takes Ẋc to the robot frame)

Everything here is in the compliance frame and in the language's units: forces N
and N·m, distances mm, velocities mm/s and deg/s. Und components of a setpoint
(NaN) take no part in the error.

The default K on the force axes is not a constant: it is the loop model's advised gain
for the control period and the contact's stiffness (stability.py, force_loop.py), which
force_loop.ForceLoop puts on the diagonal. What the default law adds to the paper's, the
tangent feed-forward, is tangent_feedforward below (docs/control.md).
"""

from __future__ import annotations

import math

import numpy as np

from april_lang.runtime.values import NO_ECHO

K_TORQUE = 20.0  # (deg/s)/(N·m) on a rotational axis with a non-zero torque setpoint
C_Z = 3.5  # (mm/s)/mm: z from each of RF and LF (c31 = c32, in magnitude)
C_RX = 10.0  # (deg/s)/mm: θx from the RF−LF difference (c41 = −c42, in magnitude)
MAX_CORR_V = 50.0  # mm/s: bound on the translational correction (approach from no echo)
MAX_CORR_W = 30.0  # deg/s: bound on the rotational correction
MAX_NOMINAL_W = 30.0  # deg/s: bound on the nominal rotation toward the target
SETTLE_TIME = 0.1  # s: the nominal velocity slows to error/SETTLE_TIME near the target
COMPLIANT_RATIO = 0.1  # a K row is compliant when it is ≥ 10% of the largest row of its kind

RF, LF = 0, 1


MAX_FEEDFORWARD_SLOPE = 1.0  # the tangent feed-forward follows slopes up to 45°


def default_correction(rf_side: float) -> np.ndarray:
    """C of the paper's Fig. 4d: rows z and θx from RF and LF.

    The compliance frame's +Z looks along the sensors, toward the surface, so moving +z
    shortens both distances: z must move by −(mean error), i.e. c31 = c32 = −C_Z (the
    paper's "positive" c's assume its figure's axis sense). ``rf_side`` is the sign of
    RF's y coordinate in the compliance frame (LF sits on the other side): rotating +θx
    brings the sensor on +y closer, so θ̇x = −C_RX·(e₊ − e₋) with e = d_set − d.
    """
    c = np.zeros((6, 6))
    c[2, RF] = c[2, LF] = -C_Z
    c[3, RF] = -C_RX * rf_side
    c[3, LF] = C_RX * rf_side
    return c


def compliant_axes(matrix: np.ndarray, setpoint: np.ndarray) -> np.ndarray:
    """Which velocity axes take the correction only (no nominal velocity).

    A row of K (or C) counts when it acts on a defined setpoint component with a gain of
    at least COMPLIANT_RATIO of the largest such row among the translational (or the
    rotational) rows: the paper's 'small' k's (Fig. 4a) leave an axis non-compliant."""
    defined = ~np.isnan(setpoint)
    strength = np.max(np.abs(matrix[:, defined]), axis=1) if defined.any() else np.zeros(6)
    out = np.zeros(6, dtype=bool)
    for group in (slice(0, 3), slice(3, 6)):
        top = strength[group].max()
        if top > 0.0:
            out[group] = strength[group] >= COMPLIANT_RATIO * top
    return out


def force_correction(gain: np.ndarray, setpoint: np.ndarray | list[float], measured) -> list[float]:
    """ΔẊc = K·(Fd − Fc), Und components of Fd left out (as `masked` leaves them: a zero
    column of K and a zero in Fd; an unmasked K and Fd work too). The error Fd − Fc in plain
    floats (six subtractions: numpy's calls would cost more than they do), the product K·e in numpy;
    Fd may come as its list."""
    fd_list = setpoint.tolist() if isinstance(setpoint, np.ndarray) else setpoint
    error = [0.0 if math.isnan(fd) else fd - fc for fd, fc in zip(fd_list, measured, strict=True)]
    return (gain @ np.array(error)).tolist()


def proximity_correction(
    corr: np.ndarray, setpoint: np.ndarray, measured: np.ndarray, max_range: float
) -> np.ndarray:
    """ΔẊc = C·(Dd − Dc); a sensor with no echo counts as at the end of its range,
    so a proximity motion approaches from free space by itself."""
    seen = np.where(measured >= NO_ECHO, max_range, measured)
    error = np.where(np.isnan(setpoint), 0.0, setpoint - seen)
    return corr @ error


def masked(matrix: np.ndarray, setpoint: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(matrix with the Und columns zeroed, setpoint with Und as 0): then
    matrix'·(setpoint' − measured) is the law with Und left out, one product per period."""
    und = np.isnan(setpoint)
    return np.where(und[None, :], 0.0, matrix), np.where(und, 0.0, setpoint)


def clamp_correction(dx: list[float]) -> list[float]:
    """ΔẊc with its translational part bounded by MAX_CORR_V and its rotational by MAX_CORR_W
    (on six plain floats: this runs every period, and numpy's per-call cost dominates)."""
    v0, v1, v2, w0, w1, w2 = dx
    vv, ww = v0 * v0 + v1 * v1 + v2 * v2, w0 * w0 + w1 * w1 + w2 * w2
    if vv <= MAX_CORR_V * MAX_CORR_V and ww <= MAX_CORR_W * MAX_CORR_W:
        return dx
    if vv > MAX_CORR_V * MAX_CORR_V:
        s = MAX_CORR_V / vv**0.5
        v0, v1, v2 = v0 * s, v1 * s, v2 * s
    if ww > MAX_CORR_W * MAX_CORR_W:
        s = MAX_CORR_W / ww**0.5
        w0, w1, w2 = w0 * s, w1 * s, w2 * s
    return [v0, v1, v2, w0, w1, w2]


def nominal_velocity(error: list[float], free: list[bool], speed: float) -> list[float]:
    """Ẋd: toward the target on the non-compliant axes (``free``), magnitude Speed (mm/s),
    slowing down within SETTLE_TIME of it; rotations are paced to arrive with the
    translation. ``error`` is the target relative to the compliance frame: (x, y, z mm,
    rotation vector deg), in compliance-frame axes; plain floats, as clamp_correction."""
    e0, e1, e2, e3, e4, e5 = error
    f0, f1, f2, f3, f4, f5 = free
    e0, e1, e2 = e0 if f0 else 0.0, e1 if f1 else 0.0, e2 if f2 else 0.0
    e3, e4, e5 = e3 if f3 else 0.0, e4 if f4 else 0.0, e5 if f5 else 0.0
    dist = (e0 * e0 + e1 * e1 + e2 * e2) ** 0.5
    time_to_go = max(dist / speed, SETTLE_TIME) if speed > 0 else SETTLE_TIME
    w0, w1, w2 = e3 / time_to_go, e4 / time_to_go, e5 / time_to_go
    w = (w0 * w0 + w1 * w1 + w2 * w2) ** 0.5
    if w > MAX_NOMINAL_W:
        s = MAX_NOMINAL_W / w
        w0, w1, w2 = w0 * s, w1 * s, w2 * s
    return [e0 / time_to_go, e1 / time_to_go, e2 / time_to_go, w0, w1, w2]


def tangent_feedforward(nominal: list[float], normal: list[float], compliant: list[bool]) -> list[float]:
    """The default law's addition: a velocity w on the compliant translational axes such
    that the nominal velocity v plus w runs along the surface, (v + w)·n = 0, n the contact
    normal (unit, compliance frame, into the surface): w = −(v·n)·n_c/|n_c|², n_c the part
    of n on the compliant axes. Nothing when the normal lies mostly along the free axes (a
    wall the motion runs into is the force loop's business); bounded to
    MAX_FEEDFORWARD_SLOPE·|v|."""
    nc = [n if c else 0.0 for n, c in zip(normal, compliant[:3], strict=True)]
    ncc = nc[0] * nc[0] + nc[1] * nc[1] + nc[2] * nc[2]
    if ncc < 0.5:  # the normal more than 45° off the compliant axes
        return [0.0] * 6
    v = nominal[:3]
    into = v[0] * normal[0] + v[1] * normal[1] + v[2] * normal[2]
    speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) ** 0.5
    scale = -into / ncc
    bound = MAX_FEEDFORWARD_SLOPE * speed
    size = abs(scale) * ncc**0.5
    if size > bound:
        scale *= bound / size
    return [scale * nc[0], scale * nc[1], scale * nc[2], 0.0, 0.0, 0.0]
