"""The arm's joint servo (pybullet motors); its kinematics are the arm model's (sim/kinematics.py).

The servo is the MK-II's joint loop: pybullet's POSITION_CONTROL motors, which solve
for each tick's joint velocity  q̇ = kp·(q* − q)/tick + q̇*  as a constraint, with the
joint torque bounded by the PUMA's torque limits. That holds a pose under gravity with
no steady error (the constraint supplies the gravity torque) and tracks a moving
set-point q* with a lag of about tick/kp. The Cartesian (ALTER) channel integrates
q̇* = J⁺·twist (damped least squares) into the set-point every tick; J⁺ itself is made
again only every ALTER_REFRESH ticks or after ALTER_DRIFT of set-point motion (see there).
"""

from __future__ import annotations

from operator import mul

import numpy as np
import pybullet as pb

from sim import puma560 as P

SERVO_KP = 0.2  # fraction of the position error removed per tick: 5 ms time constant at 1 ms
SERVO_KD = 1.0  # velocity feed-forward taken in full
_ZEROS = [0.0] * 6
# s: a joint set-point moves on at its velocity this long without a new command; and a
# command nearer than this at the speed limits is a trajectory sample, not a move
EXTRAPOLATION = 0.05
DLS_DAMPING = 0.01  # λ of the damped least squares, m (λ² added to J·Jᵀ)
# The ALTER channel's J⁺ = Jᵀ(J·Jᵀ + λ²I)⁻¹ is kept for up to ALTER_REFRESH ticks, and made
# again sooner once any joint of the set-point has moved ALTER_DRIFT from where it was made:
# J⁺ changes by ~1e-4 of itself over that (about 1/λ per rad near the wrist singularity, so
# still < 1 %), a twist error of ~1 µm/s at 10 mm/s. Making it (pybullet's Jacobian and a 6×6
# solve) was three quarters of a contact tick's servo cost; the MK-II's ALTER ran at 28 ms.
ALTER_REFRESH = 8  # ticks
ALTER_DRIFT = 1e-4  # rad


_INV_VELOCITY_LIMIT = 1.0 / P.VELOCITY_LIMIT
_INV_VELOCITY_LIMITS = _INV_VELOCITY_LIMIT.tolist()
_LOWER, _UPPER = P.LOWER.tolist(), P.UPPER.tolist()


def dls_matrix(j: np.ndarray, damping: float = DLS_DAMPING) -> np.ndarray:
    """J⁺ = Jᵀ·(J·Jᵀ + λ²·I)⁻¹ (6×6): q̇ = J⁺·twist, exact away from singularities, bounded near them."""
    a = j @ j.T
    a.ravel()[::7] += damping * damping  # the diagonal (a is C-ordered: ravel is a view, cheaper than .flat)
    return np.linalg.solve(a, j).T  # (A⁻¹·J)ᵀ = Jᵀ·A⁻¹, A being symmetric


def scale_to_limits(qd: np.ndarray) -> np.ndarray:
    """Scale a joint velocity uniformly (keeping its direction) so no joint exceeds its limit."""
    worst = float((np.abs(qd) * _INV_VELOCITY_LIMIT).max())
    return qd / worst if worst > 1.0 else qd


def _within_limits(q: np.ndarray) -> np.ndarray:
    """q clipped to the joint limits (np.clip's own overhead is twice this, every tick)."""
    return np.minimum(np.maximum(q, P.LOWER), P.UPPER)


def _stepped_within_limits(q: list[float], step: list[float]) -> list[float]:
    """_within_limits(q + step) in plain floats: the same roundings, at half the cost on six numbers."""
    out = []
    for angle, delta, lo, hi in zip(q, step, _LOWER, _UPPER, strict=True):
        moved = angle + delta
        out.append(lo if moved < lo else hi if moved > hi else moved)
    return out


class JointServo:
    """Set-point, optional Cartesian twist, and the pybullet motors that follow them.

    A joint command (q, q̇) near the set-point (reachable within EXTRAPOLATION at the speed
    limits) is a trajectory sample: the set-point jumps to q and moves on at q̇ until the
    next command, for at most EXTRAPOLATION seconds (longer than the slowest control
    period; then it stops, as a controller whose host went quiet). A goal farther away is
    a move: the servo goes there on a straight joint-space path at the speed and
    acceleration limits."""

    def __init__(
        self, client: int, body: int, joints: list[int], flange_link: int, tick: float, q0: np.ndarray
    ) -> None:
        self.client, self.body, self.joints, self.tick = client, body, joints, tick
        self.flange_link = flange_link
        self._target: list[float] = []  # the set-point and its velocity as plain floats (see target)
        self._target_velocity: list[float] = _ZEROS
        self.target = np.array(q0, dtype=float)
        self.target_velocity = np.zeros(6)
        self.goal = self.target.copy()
        self.moving = False  # the rate limiter is still on its way to the goal
        self.extrapolating = 0  # ticks left to move the set-point on at target_velocity
        self.twist: np.ndarray | None = None
        self._alter = np.zeros((6, 6))  # J⁺ of the ALTER channel
        self._alter_age = ALTER_REFRESH  # ticks since J⁺ was made: it is due now
        self._alter_drift = 0.0  # rad, at most, any joint of the set-point has moved since
        self._alter_velocity: list[float] | None = None  # J⁺·twist within the limits, while both hold
        self._alter_step = _ZEROS  # that times the tick
        self._alter_stride = 0.0  # and its largest component
        self._path_speed = 0.0  # rad/s along the straight path of a rate-limited move
        self._kp = [SERVO_KP] * 6
        self._kd = [SERVO_KD] * 6
        self._forces = list(P.TORQUE_LIMIT)
        self._send()

    @property
    def target(self) -> np.ndarray:
        """The joint set-point, rad. Held as plain floats: the ALTER tick moves it on every
        tick, elementwise on six numbers, where numpy's per-call cost would dominate."""
        return np.array(self._target)

    @target.setter
    def target(self, q: np.ndarray) -> None:
        self._target = np.asarray(q, dtype=float).tolist()

    @property
    def target_velocity(self) -> np.ndarray:
        """The set-point's velocity, rad/s (plain floats within, as target)."""
        return np.array(self._target_velocity)

    @target_velocity.setter
    def target_velocity(self, qd: np.ndarray) -> None:
        self._target_velocity = np.asarray(qd, dtype=float).tolist()

    def command(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        self.twist = None
        self._alter_age = ALTER_REFRESH  # the set-point leaves the ALTER channel: J⁺ is made anew
        self.goal = np.clip(np.asarray(q, dtype=float), P.LOWER, P.UPPER)
        velocity = np.zeros(6) if qd is None else scale_to_limits(np.asarray(qd, dtype=float))
        if float((np.abs(self.goal - self.target) * _INV_VELOCITY_LIMIT).max()) <= EXTRAPOLATION:
            self.target, self.target_velocity, self.moving = self.goal.copy(), velocity, False
            self.extrapolating = int(round(EXTRAPOLATION / self.tick)) if np.any(velocity) else 0
            self._send()
        else:
            self.moving, self.extrapolating = True, 0
            self._path_speed = float(np.sqrt(self.target_velocity @ self.target_velocity))
            self._approach_goal()

    def command_twist(self, twist: np.ndarray) -> None:
        self.twist = np.array(twist, dtype=float)  # a copy
        self.moving, self.extrapolating = False, 0
        self._alter_velocity = None

    def tick_update(self) -> None:
        """Once per servo tick: integrate the Cartesian command into the set-point, or move
        the set-point on toward a joint goal or along the last commanded velocity."""
        if self.twist is not None:
            self._alter_tick(self.twist)
        elif self.moving:
            self._approach_goal()
        elif self.extrapolating > 0:
            self.extrapolating -= 1
            if self.extrapolating == 0:
                self.target_velocity = np.zeros(6)
            else:
                self.target = _within_limits(self.target + self.target_velocity * self.tick)
            self._send()

    def _alter_tick(self, twist: np.ndarray) -> None:
        """One tick of the ALTER channel: q̇* = J⁺·twist (within the speed limits) into the
        set-point; J⁺ made again when due (ALTER_REFRESH, ALTER_DRIFT), q̇* when J⁺ or the
        twist changed (plain floats on the six numbers: numpy's per-call cost dominates)."""
        if self._alter_age >= ALTER_REFRESH or self._alter_drift > ALTER_DRIFT:
            self._alter = dls_matrix(self.jacobian_at(self._target))
            self._alter_age, self._alter_drift, self._alter_velocity = 0, 0.0, None
        self._alter_age += 1
        if self._alter_velocity is None:
            qd = self._alter.dot(twist).tolist()  # (numpy's dot: matmul's BLAS call, less of its wrapping)
            worst = max(map(mul, map(abs, qd), _INV_VELOCITY_LIMITS))  # |q̇ᵢ|·(1/limitᵢ)
            if worst > 1.0:  # scale_to_limits
                qd = [v / worst for v in qd]
            tick = self.tick
            self._alter_velocity = self._target_velocity = qd
            self._alter_step = [v * tick for v in qd]
            self._alter_stride = max(map(abs, qd)) * tick  # the most any joint moves a tick
        self._alter_drift += self._alter_stride  # a bound on how far the set-point is from J⁺'s
        self._target = _stepped_within_limits(self._target, self._alter_step)
        self._send()

    def _approach_goal(self) -> None:
        """One tick of a straight joint-space move to the goal, at the speed and
        acceleration limits (accelerate, cruise, brake to stop on the goal)."""
        remaining = self.goal - self.target
        distance = float(np.sqrt(remaining @ remaining))
        if distance < 1e-12:
            self.target, self.target_velocity, self.moving = self.goal.copy(), np.zeros(6), False
            self._send()
            return
        u = remaining / distance
        along = np.maximum(np.abs(u), 1e-12)
        v_max = float((P.VELOCITY_LIMIT / along).min())
        a_max = float((P.ACCELERATION_LIMIT / along).min())
        speed = min(v_max, float(np.sqrt(2.0 * a_max * distance)), self._path_speed + a_max * self.tick)
        step = min(speed * self.tick, distance)
        self._path_speed = speed
        self.target = self.target + u * step
        self.target_velocity = u * speed
        if step >= distance:
            self.target, self.target_velocity, self.moving = self.goal.copy(), np.zeros(6), False
        self._send()

    def jacobian_at(self, q: list[float]) -> np.ndarray:
        """J at the joints q, from pybullet's inverse-dynamics tree: the arm model's
        jacobian() (tests check it) at a fifth of the cost."""
        lin, ang = pb.calculateJacobian(
            self.body, self.flange_link, [0.0, 0.0, 0.0], q, _ZEROS, _ZEROS, physicsClientId=self.client
        )
        return np.array(lin + ang)

    def _send(self) -> None:
        """The set-point to the motors. (Every tick: the arguments go by position, pybullet's
        keyword parsing costing twice the call.)"""
        pb.setJointMotorControlArray(
            self.body,
            self.joints,
            pb.POSITION_CONTROL,
            self._target,  # targetPositions
            self._target_velocity,  # targetVelocities
            self._forces,  # forces
            self._kp,  # positionGains
            self._kd,  # velocityGains
            self.client,  # physicsClientId
        )
