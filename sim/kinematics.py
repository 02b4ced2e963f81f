"""The arm model: a PUMA-geometry arm's standard-DH table, its joint limits and READY, with
forward kinematics, the geometric Jacobian of the flange and closed-form inverse kinematics.
SI units: m, rad.

Why here, and who uses it. There is one arm model and one kinematics, used by both sides of
the backend boundary: the cell (sim/puma560.py makes its model, ``MODEL``, from the table its
URDF is generated from) and the runtime (april_lang/runtime), which asks its backend for the
model the arm obeys (``RobotBackend.arm_model()``) and never imports the cell's data. This
module is part of that boundary, like sim/backend.py, which re-exports its types: it imports
numpy only (no pybullet, no language), so a real arm's backend returns an ArmModel of its own
calibrated table and the runtime plans with it unchanged. The tests keep an independent
oracle (their own numpy DH, typed again from the reference sheet), never this module.

The geometry is the PUMA 560's: link twists (90°, 0, −90°, 90°, −90°, 0), a1 = d2 = 0, and a
spherical wrist (a4 = a5 = a6 = 0, d5 = d6 = 0), so that the flange origin is the wrist centre:
joints 1–3 place it, joints 4–6 orient the flange. The closed form relies on that; ArmModel
refuses a table of another shape.

Inverse kinematics: the three arm choices (shoulder left/right, elbow up/down, wrist flip)
give up to 8 solutions, and each joint can further be shifted by ±360° when its range allows;
the solution within the joint limits closest to the present joints wins. ``solve`` says
OutOfReach when no solution exists and JointLimit when all solutions violate a limit, so the
caller can refuse a motion before the arm moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# The PUMA's link twists (rad), which the closed-form inverse kinematics assumes.
PUMA_TWISTS = (math.pi / 2, 0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0.0)
IK_WEIGHTS = (1.0, 1.0, 1.0, 0.5, 0.5, 0.25)  # the "closest" of solve: wrist joints count less


@dataclass(frozen=True)
class IKResult:
    q: np.ndarray | None  # the chosen joints (rad), None when there is none
    status: str  # "Ok", "OutOfReach" or "JointLimit"
    message: str = ""


@dataclass(frozen=True, eq=False)
class ArmModel:
    """A six-joint arm of the PUMA's geometry. The arrays are read-only (shared by everyone
    who asks for the model)."""

    dh: np.ndarray  # (6, 3): d (m), a (m), alpha (rad) per joint; T = Rz(θ)·Tz(d)·Tx(a)·Rx(α)
    lower: np.ndarray  # (6,) rad: the joint limits
    upper: np.ndarray  # (6,) rad
    ready: np.ndarray  # (6,) rad: READY, where the arm starts and Ready() goes
    _cos_alpha: np.ndarray = field(init=False, repr=False)
    _sin_alpha: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("dh", "lower", "upper", "ready"):
            value = np.array(getattr(self, name), dtype=float)
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        if self.dh.shape != (6, 3) or any(v.shape != (6,) for v in (self.lower, self.upper, self.ready)):
            raise ValueError("an arm model has six joints: dh (6, 3), lower, upper and ready (6,)")
        d, a, alpha = self.dh.T
        spherical_wrist = a[0] == 0.0 and d[1] == 0.0 and not a[3:].any() and not d[4:].any()
        if not spherical_wrist or not np.allclose(alpha, PUMA_TWISTS, atol=1e-9):
            raise ValueError("the closed-form inverse kinematics is for the PUMA's geometry only")
        object.__setattr__(self, "_cos_alpha", np.cos(alpha))
        object.__setattr__(self, "_sin_alpha", np.sin(alpha))

    # ---------------------------------------------------------- forward
    def frames(self, q: np.ndarray) -> np.ndarray:
        """The DH frames 0..6 in the world, shape (7, 4, 4): frame 0 is the base at the
        origin, frame 6 the flange."""
        ct, st = np.cos(q), np.sin(q)
        ca, sa, d, a = self._cos_alpha, self._sin_alpha, self.dh[:, 0], self.dh[:, 1]
        steps = np.zeros((6, 4, 4))
        steps[:, 0, 0], steps[:, 0, 1], steps[:, 0, 2], steps[:, 0, 3] = ct, -st * ca, st * sa, a * ct
        steps[:, 1, 0], steps[:, 1, 1], steps[:, 1, 2], steps[:, 1, 3] = st, ct * ca, -ct * sa, a * st
        steps[:, 2, 1], steps[:, 2, 2], steps[:, 2, 3] = sa, ca, d
        steps[:, 3, 3] = 1.0
        frames = np.empty((7, 4, 4))
        frames[0] = np.eye(4)
        for i in range(6):
            frames[i + 1] = frames[i] @ steps[i]
        return frames

    def forward(self, q: np.ndarray) -> np.ndarray:
        """The flange (DH frame 6) in the world, 4×4, m."""
        return self.frames(q)[6]

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """Geometric Jacobian of the flange origin, world axes: [v; ω] = J·q̇, shape (6, 6)."""
        frames = self.frames(q)
        z = frames[:6, :3, 2].T
        r = (frames[6, :3, 3] - frames[:6, :3, 3]).T
        j = np.empty((6, 6))
        j[0] = z[1] * r[2] - z[2] * r[1]  # z × r, written out: np.cross costs more than the rest
        j[1] = z[2] * r[0] - z[0] * r[2]
        j[2] = z[0] * r[1] - z[1] * r[0]
        j[3:] = z
        return j

    # ---------------------------------------------------------- inverse
    def all_solutions(self, target: np.ndarray, q_now: np.ndarray) -> list[np.ndarray]:
        """Every exact solution placing the flange at ``target`` (before limits), angles
        wrapped to (−π, π]; ``q_now`` keeps joint 4 where it is at the wrist singularity."""
        sols = []
        for q1, q2, q3 in self._arm_solutions(target[:3, 3]):
            r03 = self.frames(np.array([q1, q2, q3, 0.0, 0.0, 0.0]))[3][:3, :3]
            r36 = r03.T @ target[:3, :3]
            for q4, q5, q6 in _wrist_solutions(r36, q_now[3]):
                sol = np.array([q1, q2, q3, q4, q5, q6])
                sols.append(np.arctan2(np.sin(sol), np.cos(sol)))
        return sols

    def solve(
        self,
        target: np.ndarray,
        q_now: np.ndarray,
        lower: np.ndarray | None = None,
        upper: np.ndarray | None = None,
    ) -> IKResult:
        """Joints placing the flange at ``target`` (4×4, m) within [lower, upper] (the model's
        limits unless given), closest to q_now."""
        lower = self.lower if lower is None else lower
        upper = self.upper if upper is None else upper
        sols = self.all_solutions(target, q_now)
        if not sols:
            return IKResult(None, "OutOfReach", "the pose is out of the arm's reach")
        best, best_cost = None, math.inf
        for sol in sols:
            shifted = [_closest_in_range(sol[i], q_now[i], lower[i], upper[i]) for i in range(6)]
            if any(a is None for a in shifted):
                continue
            q = np.array(shifted)
            cost = float(np.sum((q - q_now) ** 2 * IK_WEIGHTS))
            if cost < best_cost:
                best, best_cost = q, cost
        if best is None:
            message = "every arm configuration reaching the pose passes a joint limit"
            return IKResult(None, "JointLimit", message)
        return IKResult(best, "Ok")

    def _arm_solutions(self, p: np.ndarray) -> list[tuple[float, float, float]]:
        """(q1, q2, q3) placing the wrist centre at p: shoulder × elbow, up to 4."""
        d1, a2, d3, a3, d4 = self.dh[0, 0], self.dh[1, 1], self.dh[2, 0], self.dh[2, 1], self.dh[3, 0]
        px, py, pz = p[0], p[1], p[2] - d1
        r = math.hypot(px, py)
        if r < abs(d3) + 1e-9:
            return []
        phi = math.atan2(py, px)
        alpha = math.asin(d3 / r)
        l3 = math.hypot(a3, d4)
        beta = math.atan2(d4, a3)
        out = []
        for q1 in (phi + alpha, phi + math.pi - alpha):
            u = px * math.cos(q1) + py * math.sin(q1)
            cos_e = (u * u + pz * pz - a2 * a2 - l3 * l3) / (2.0 * a2 * l3)
            if abs(cos_e) > 1.0 + 1e-12:
                continue
            gamma0 = math.acos(max(-1.0, min(1.0, cos_e)))
            for gamma in (gamma0, -gamma0):
                q3 = gamma - beta
                q2 = math.atan2(pz, u) - math.atan2(l3 * math.sin(gamma), a2 + l3 * math.cos(gamma))
                out.append((q1, q2, q3))
        return out


def _wrist_solutions(r36: np.ndarray, q4_now: float) -> list[tuple[float, float, float]]:
    """(q4, q5, q6) with R36 = Rz(q4)·Ry(−q5)·Rz(q6): the two wrist flips
    (one at the singularity q5 = 0, keeping q4 where it is)."""
    s_theta = math.hypot(r36[0, 2], r36[1, 2])
    theta = math.atan2(s_theta, r36[2, 2])
    if s_theta < 1e-9:
        # q5 = 0 (or ±180, outside the range): only q4 + q6 is defined.
        q4 = q4_now
        q6 = math.atan2(r36[1, 0], r36[0, 0]) - q4
        return [(q4, 0.0 if r36[2, 2] > 0 else math.pi, q6)]
    a = (math.atan2(r36[1, 2], r36[0, 2]), -theta, math.atan2(r36[2, 1], -r36[2, 0]))
    b = (math.atan2(-r36[1, 2], -r36[0, 2]), theta, math.atan2(-r36[2, 1], r36[2, 0]))
    return [a, b]


def _closest_in_range(angle: float, now: float, lo: float, hi: float) -> float | None:
    """angle + k·2π nearest to now within [lo, hi], or None."""
    best = None
    for k in range(-2, 3):
        a = angle + 2.0 * math.pi * k
        if lo - 1e-9 <= a <= hi + 1e-9 and (best is None or abs(a - now) < abs(best - now)):
            best = a
    return best
