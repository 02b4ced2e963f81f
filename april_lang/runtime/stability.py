"""The force loop's model: how large a damping gain the contact allows.

One compliant axis of CompMove pressing on a surface of stiffness S is a sampled loop:

    every period T:   u = k·(Fd − F)                     the paper's law, one axis (mm/s)
    every tick h:     v ← v + a·(u − v)                  the twist filter, a = h/τ
                      p* ← p* + h·v                      the ALTER channel into the set-point
                      p ← p + g·(p* − p) + h·v           the joint servo: a fraction g of the
                                                         error per tick, full velocity feed-forward
    what is read:     F = S·p₋ + m·(ā − ā*)              the contact force one tick old (the
                                                         sensor reads the wrench of the last
                                                         tick) and the load's inertia left over
                                                         after CompMove removes what it commanded:
                                                         ā the load's mean acceleration over the
                                                         sensor's window of W ticks, ā* the
                                                         commanded twist's over the same window

All of it is linear, so one period is x ← Φ·x + Γ·u with x the tick-level state (filter,
set-point, position, the last position, and the W-tick histories of the actual and the
commanded velocity), and with u = k·(Fd − C·x) the closed loop is x ← (Φ − k·Γ·C)·x. The
loop is stable while the spectral radius ρ of that matrix is below 1: `critical_gain` finds
the k where ρ reaches 1 (by bisection; ρ grows with k past its minimum), and
`advised_gain` the gain the runtime uses and advises: critical_gain / GAIN_MARGIN, or less
where the loop, landing from its own approach speed k·Fd, would overshoot the setpoint by
more than LANDING_PEAK (`landing_peak`: the model's step response).

Units: k (mm/s)/N, S N/mm, m kg, times s. The 50 mm/s bound on the correction
(damping.MAX_CORR_V) is left out: it only bounds what an unstable loop does.
docs/control.md compares the model's critical gains with the onsets measured in the
simulated cell (bench/stability.py).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from april_lang.runtime.controller import Controller

# The advised gain is the critical one over this margin (about 10 dB): at a third of the
# critical gain the loop's slowest mode is still well damped on every period and stiffness
# of the benchmark, and a stiffness estimate 2x too low still leaves a margin of 1.5.
GAIN_MARGIN = 3.0
# ... and at most the gain that lands on the surface (from the approach k·Fd) with a force
# peak of this many setpoints: what the default law's landing is designed for
LANDING_PEAK = 1.5
# s: τ of the first-order filter CompMove passes its commanded twist through (why: compmove.py)
TWIST_FILTER_TIME = 0.020
# ... and a loop that follows an angle (follow_gain) overshoots a step of it by at most this
FOLLOW_OVERSHOOT = 0.05
SERVO_GAIN = 0.2  # for a backend that does not say (RobotBackend.servo_gain)


@dataclass(frozen=True)
class LoopParameters:
    """What the loop is made of besides the gain and the stiffness."""

    period: float  # s, the control period T
    tick: float = 0.001  # s, the servo tick h
    filter_time: float = TWIST_FILTER_TIME  # s, τ of the twist filter
    servo_gain: float = SERVO_GAIN  # g: the fraction of the position error the servo removes per tick
    load_mass: float = 0.0  # kg, the load the wrist sensor carries (its inertia is read)
    inertia_window: int = 1  # ticks W over which the sensor (and CompMove) average acceleration
    damping: float = 0.0  # N·s/mm, the contact's damper

    @property
    def ticks(self) -> int:
        return max(1, int(round(self.period / self.tick)))


def _tick_matrices(lp: LoopParameters, stiffness: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A (n×n), B (n), C (n) of one tick: x ← A·x + B·u, F = C·x (mm, mm/s, N)."""
    h, g, w = lp.tick, lp.servo_gain, lp.inertia_window
    a = min(1.0, h / lp.filter_time)
    V, PSET, P, PPREV = 0, 1, 2, 3
    act = 4  # actual velocity history: act..act+w (newest first)
    cmd = act + w + 1  # commanded (filter output) velocity history: cmd..cmd+w
    n = cmd + w + 1
    A, B = np.zeros((n, n)), np.zeros(n)
    # v' = (1 − a)·v + a·u
    A[V, V], B[V] = 1.0 - a, a
    # p*' = p* + h·v'
    A[PSET] = h * A[V]
    A[PSET, PSET] += 1.0
    B[PSET] = h * B[V]
    # p' = (1 − g)·p + g·p*' + h·v'
    A[P] = g * A[PSET] + h * A[V]
    A[P, P] += 1.0 - g
    B[P] = g * B[PSET] + h * B[V]
    A[PPREV, P] = 1.0
    # the newest actual velocity (p' − p)/h and commanded velocity v'; the rest shift down
    A[act] = A[P] / h
    A[act, P] -= 1.0 / h
    B[act] = B[P] / h
    A[cmd], B[cmd] = A[V], B[V]
    for i in range(1, w + 1):
        A[act + i, act + i - 1] = 1.0
        A[cmd + i, cmd + i - 1] = 1.0
    # F = S·p₋ + c·(p₋'s velocity) + m·(ā − ā*), ā over the window (mm/s² → m/s²: 1e-3)
    C = np.zeros(n)
    C[PPREV] = stiffness
    C[act + 1] += lp.damping
    inertia = lp.load_mass * 1e-3 / (w * h)
    C[act] += inertia
    C[act + w] -= inertia
    C[cmd] -= inertia
    C[cmd + w] += inertia
    return A, B, C


@lru_cache(maxsize=256)
def _period_matrices(lp: LoopParameters, stiffness: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Φ, Γ, C of one period (the input held for its ticks)."""
    A, B, C = _tick_matrices(lp, stiffness)
    phi, gamma = np.eye(len(B)), np.zeros(len(B))
    for _ in range(lp.ticks):
        phi, gamma = A @ phi, A @ gamma + B
    return phi, gamma, C


def spectral_radius(lp: LoopParameters, stiffness: float, gain: float) -> float:
    """ρ of the closed loop per period: below 1 the loop is stable, and ρ^n is how much of a
    disturbance is left after n periods."""
    phi, gamma, c = _period_matrices(lp, stiffness)
    return float(np.max(np.abs(np.linalg.eigvals(phi - gain * np.outer(gamma, c)))))


@lru_cache(maxsize=1024)
def critical_gain(lp: LoopParameters, stiffness: float) -> float:
    """The gain k ((mm/s)/N) at which the loop on a contact of `stiffness` (N/mm) starts to
    oscillate: the smallest k with ρ ≥ 1 (geometric bisection to 0.1 %)."""
    lo, hi = 1e-6, 1.0
    while spectral_radius(lp, stiffness, hi) < 1.0:
        lo, hi = hi, hi * 4.0
        if hi > 1e7:
            return float("inf")
    while hi / lo > 1.001:
        mid = (lo * hi) ** 0.5
        lo, hi = (mid, hi) if spectral_radius(lp, stiffness, mid) < 1.0 else (lo, mid)
    return lo


@lru_cache(maxsize=1024)
def advised_gain(lp: LoopParameters, stiffness: float) -> float:
    """The gain the runtime uses where a program sets none, and advises: the critical gain
    over GAIN_MARGIN, or less where that would land with a peak above LANDING_PEAK times the
    setpoint (at fast periods the twist filter's mode, lightly damped at a third of the
    critical gain, sets the peak; geometric bisection to 1 %)."""
    top = critical_gain(lp, stiffness) / GAIN_MARGIN
    if landing_peak(lp, stiffness, top) <= LANDING_PEAK:
        return top
    lo, hi = top / 1000.0, top
    while hi / lo > 1.01:
        mid = (lo * hi) ** 0.5
        lo, hi = (mid, hi) if landing_peak(lp, stiffness, mid) <= LANDING_PEAK else (lo, mid)
    return lo


def loop_parameters(robot: Controller, damping: float = 0.0) -> LoopParameters:
    """The loop of `robot`'s force motions now: its period, its backend's tick, servo and
    inertia window, and the load its wrist sensor carries."""
    backend = robot.backend
    tick = float(backend.tick)
    servo, window = backend.servo_gain(), backend.inertia_window()
    return LoopParameters(
        period=robot.period_s,
        tick=tick,
        servo_gain=SERVO_GAIN if servo is None else float(servo),
        load_mass=float(robot.force_reader.tool.mass),
        inertia_window=1 if window is None else max(1, int(round(window / tick))),
        damping=damping,
    )


def landing_peak(lp: LoopParameters, stiffness: float, gain: float, periods: int = 400) -> float:
    """The largest force, as a multiple of the setpoint, when the tool lands on the surface
    at the loop's own approach speed k·Fd (every velocity of the state at that speed, the
    tool just touching): the step response of the closed loop from a steady approach.

    The closed loop is one affine map x' = (Φ − kΓC)x + kΓ, so its states are worked out by
    doubling (the states so far, then the map's 2^j-th power applied to them all): nine matrix
    products for 400 periods instead of 400 steps of the loop, since the runtime calls this in a
    control period whenever the contact's stiffness estimate moves (at 4 ms over a link the
    stepped loop took 45 ms of one period: an Overrun)."""
    return _peak(lp, stiffness, gain, _approach_state(lp, gain), periods)


def step_peak(lp: LoopParameters, stiffness: float, gain: float, periods: int = 400) -> float:
    """The largest reading, as a multiple of the step, when the setpoint steps by one with the
    loop at rest: the overshoot of a loop whose reference jumps (orientation_follow.py: the face
    under the tool changes at a corner)."""
    return _peak(lp, stiffness, gain, np.zeros(4 + 2 * (lp.inertia_window + 1)), periods)


def _peak(lp: LoopParameters, stiffness: float, gain: float, start: np.ndarray, periods: int) -> float:
    """max over `periods` of C·x of the closed loop (setpoint 1) from the state `start`, by
    doubling (landing_peak)."""
    phi, gamma, c = _period_matrices(lp, stiffness)
    n = len(gamma)
    step = np.zeros((n + 1, n + 1))
    step[:n, :n] = phi - gain * np.outer(gamma, c)
    step[:n, n] = gain * gamma
    step[n, n] = 1.0  # the constant the map's kΓ rides on
    states = np.append(start, 1.0)[:, None]  # columns: x_0 … x_(m-1)
    power = step
    while states.shape[1] < periods:
        states = np.hstack([states, power @ states])
        power = power @ power
    return max(0.0, float(np.max(c @ states[:n, :periods])))


@lru_cache(maxsize=64)
def follow_gain(lp: LoopParameters) -> float:
    """(deg/s)/deg: the gain of a loop that turns the tool toward an angle it reads from the
    arm's own pose (orientation_follow.py): the loop model with the angle as its reading (a
    stiffness of 1, no load read, since the pose is not the wrist sensor), the critical gain over
    GAIN_MARGIN, or less where a step of the reference would overshoot by more than
    FOLLOW_OVERSHOOT (geometric bisection to 1 %)."""
    pose = replace(lp, load_mass=0.0, damping=0.0)
    top = critical_gain(pose, 1.0) / GAIN_MARGIN
    if step_peak(pose, 1.0, top) <= 1.0 + FOLLOW_OVERSHOOT:
        return top
    lo, hi = top / 1000.0, top
    while hi / lo > 1.01:
        mid = (lo * hi) ** 0.5
        lo, hi = (mid, hi) if step_peak(pose, 1.0, mid) <= 1.0 + FOLLOW_OVERSHOOT else (lo, mid)
    return lo


def _approach_state(lp: LoopParameters, gain: float) -> np.ndarray:
    """The tick-level state of a steady approach at k·Fd (Fd = 1), the tool at the surface."""
    w = lp.inertia_window
    x = np.zeros(4 + 2 * (w + 1))
    speed = gain * 1.0
    x[0] = speed  # the filter's output
    x[4:] = speed  # the velocity histories
    x[3] = -speed * lp.tick  # the position a tick before
    return x
