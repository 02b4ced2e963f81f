"""The default proximity law's governor: the paper's C·(Dd − D) through changes of face.

On a face, the proximity loop keeps the front pair within the sensor's noise. Where the face
under a beam changes (Table 1(b)'s corners) three things go wrong, and this part answers each:

* **The beam hold.** The reading of a beam whose spot crosses an edge jumps: the beam's rays
  meet the edge's rounding at grazing incidence and the new face at another incidence, so the
  reading says 17 mm for a distance of 10 mm for a millimetre of path, and a few millimetres
  more off the tilted face (aluminium's sheen). The distance itself cannot change faster than
  the beam moves: by its speed along its axis, plus its speed across it times the steepest
  face the law follows (45°). A reading that moved farther than that (and HOLD_BAND, its
  noise) since the last one taken is not followed: the value the law takes moves toward it at
  that rate only, so a jump that lasts is taken up as a ramp the motion could have made, and
  one that passes is never followed.
* **The correction's bounds.** The correction of a proximity loop turns the gripper with
  c'·(RF − LF): a jump of a few millimetres turned it at the 30°/s bound at once, and the empty
  gripper's inertia read as up to 2.7 N on the wrist sensor. The governor bounds the rotation
  to MAX_TURN and the correction's change per second to MAX_ACCEL (translation) and
  MAX_TURN_ACCEL (rotation): what those put on the sensor through the gripper's 0.9 kg is a
  few tenths of a newton.
* **The corner governor.** Between the two front beams' crossings of an edge (25 mm of path)
  the gripper must turn by the change of face, Δθ, and the θx loop lags a turn at ω by ω/k_θ
  (k_θ = 2·b·c'·π/180, 4.4 /s for the default C): a beam b = 12.5 mm off the axis is then
  b·ω/k_θ off its distance. At Speed v the turn is ω ≈ v·Δθ/(2b), so the governor bounds the
  speed near a change of face to

      v_corner = CORNER_LAG · k_θ · 2 / Δθ        (5 mm/s for 20°, CORNER_LAG = 0.2 mm)

  from MARGIN before a beam meets the edge until SETTLE past the last beam's crossing, rising
  ahead of it at 1/BRAKE_TIME per mm. Where the edges are is the workcell's (approach.Solids,
  the cell's scene, as corner_preview.py reads it for contact): each beam's axis is cast on the
  solids from where the gripper is and from points ahead of it along the path, and a change of
  the face's normal by FACE_CHANGE is an edge. A held beam (the readings' jump, the second cue)
  keeps the speed at v_corner too, so a cell without a scene still slows at an edge, later.
  Speed is a bound, not a promise: the trace's `stop` column is the safety stops', so where the
  governor slowed is said in its own events (`slowed`, a list of (t, y-free) marks kept for the
  trace's owner) and in the run's figures: the pose's progress shows it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from april_lang.runtime import approach, frames

HOLD_BAND = 0.5  # mm: a reading this far (plus HOLD_SHARE of it) off the last one taken is noise
HOLD_TIME = 0.15  # s: a jump held this long is followed (the edge's glitch passes within 1 mm of path)
STEADY_TIME = 0.1  # s: a beam is held only after following its reading this long
HOLD_SHARE = 0.02  # of the distance: the IR noise grows with it (0.1 mm rms at 20 mm, 0.3 at 35)
STEEPEST = 1.0  # tan 45°: the steepest face the law follows (damping.MAX_FEEDFORWARD_SLOPE's)
MAX_TURN = 15.0  # deg/s: the rotation of the proximity correction
MAX_TURN_ACCEL = 150.0  # deg/s²: its change per second (0.1 m lever, 0.9 kg: 0.25 N)
MAX_ACCEL = 500.0  # mm/s²: the change per second of its translation (0.9 kg: 0.45 N)
CORNER_LAG = 0.2  # mm: the distance error the θx loop's lag may carry through a turn
FACE_CHANGE = 3.0  # deg: faces whose normals differ by this are two faces
LOOK_AHEAD = 8.0  # mm of path looked ahead of the beams
SETTLE = 6.0  # mm of path past a beam's crossing still at v_corner (the loop settles in ~0.25 s)
MARGIN = 1.5  # mm before a beam meets an edge the speed is down to v_corner
BRAKE_TIME = 0.5  # s: the bound rises by 1/BRAKE_TIME (mm/s) per mm of clear path
PROBE_STEP = 0.5  # mm between the probes along the path
LOOK_EVERY = 0.008  # s: how often the solids are looked at (every period at 28 ms)
TRACE_STEPS = 24  # sphere-tracing steps of a beam's axis on the solids
MIN_CORNER_SPEED = 1.0  # mm/s: v_corner's floor (a sharp edge)
HELD_TURN = 20.0  # deg: the change of face a held beam is taken to have met
LOCAL_ROOM = 0.08  # m: the boxes kept near the gripper are those within this


@dataclass(frozen=True)
class Beam:
    """A beam the law reads: its index in the IR array, and its origin (mm) and unit axis in the
    compliance frame and in the flange (m, for the preview)."""

    index: int
    origin: np.ndarray
    axis: np.ndarray
    origin_flange: np.ndarray
    axis_flange: np.ndarray


def beams_of(
    ir_frames: dict[str, np.ndarray], names: list[str], used: list[int], ref: np.ndarray
) -> list[Beam]:
    """The beams of the law's columns `used` (indices into `names`), from the backend's IR frames
    (flange, m) and the compliance frame `ref` (flange, mm)."""
    inv = frames.inverse(ref)
    beams = []
    for i in used:
        pose = ir_frames[names[i]]
        origin_mm, axis = pose[:3, 3] / frames.MM, pose[:3, 2]
        beams.append(
            Beam(i, inv[:3, :3] @ origin_mm + inv[:3, 3], inv[:3, :3] @ axis, pose[:3, 3].copy(), axis.copy())
        )
    return beams


def turn_gain(law: np.ndarray, beams: list[Beam]) -> float:
    """k_θ (1/s): how fast the law's θx row takes up an error of the gripper's turn about x; 0
    when it has none (then the corner governor has no lag to bound)."""
    x = np.array([1.0, 0.0, 0.0])
    k = 0.0
    for b in beams:  # turning by dθ (deg) moves the beam's spot by (x × p)·dθ; its distance by −u·that
        dd = -float(b.axis @ np.cross(x, b.origin)) * frames.DEG
        k += law[3, b.index] * dd  # θ̇ = C·(Dd − D) = −k·dθ
    return max(k, 0.0)


@dataclass
class BeamHold:
    """The readings the law takes: a beam steady for STEADY_TIME follows its reading while that
    moves no farther than the motion can explain, else moves toward it at that rate, for
    HOLD_TIME at most (a jump that lasts is a change the law must follow); a beam not yet steady
    (from no echo, say, coming onto a face) follows its reading (the module's docstring)."""

    beams: list[Beam]
    value: list[float] = field(default_factory=list)
    held_for: list[float] = field(default_factory=list)
    steady_for: list[float] = field(default_factory=list)
    held: bool = False  # some beam's reading was not followed this period

    def take(self, seen: np.ndarray, rates: list[float], period: float) -> list[float]:
        if not self.value:
            self.value = [float(seen[b.index]) for b in self.beams]
            self.held_for, self.steady_for = [0.0] * len(self.beams), [0.0] * len(self.beams)
            return self.value
        held = False
        for k, b in enumerate(self.beams):
            now, was = float(seen[b.index]), self.value[k]
            step = rates[k] * period
            near = abs(now - was) <= HOLD_BAND + HOLD_SHARE * was + step
            if near or self.steady_for[k] < STEADY_TIME or self.held_for[k] >= HOLD_TIME:
                self.steady_for[k] = self.steady_for[k] + period if near else 0.0
                self.value[k], self.held_for[k] = now, 0.0
            else:
                self.value[k] = was + math.copysign(step, now - was)
                self.held_for[k] += period
                held = True
        self.held = held
        return self.value


def beam_rates(beams: list[Beam], xc: list[float]) -> list[float]:
    """mm/s: how fast each beam's distance can change with the compliance frame moving at xc
    (mm/s, deg/s): its speed along its axis, plus STEEPEST times its speed across it."""
    v = np.array(xc[:3])
    w = np.array(xc[3:]) * frames.DEG
    rates = []
    for b in beams:
        vb = v + np.cross(w, b.origin)
        along = float(b.axis @ vb)
        across = float(np.linalg.norm(vb - along * b.axis))
        rates.append(abs(along) + STEEPEST * across)
    return rates


@dataclass
class CorrectionBounds:
    """The proximity correction's turn bounded by MAX_TURN, its change per second by MAX_ACCEL
    and MAX_TURN_ACCEL."""

    last: list[float] = field(default_factory=lambda: [0.0] * 6)

    def bound(self, dx: list[float], period: float) -> list[float]:
        w = math.sqrt(dx[3] ** 2 + dx[4] ** 2 + dx[5] ** 2)
        if w > MAX_TURN:
            dx = dx[:3] + [c * MAX_TURN / w for c in dx[3:]]
        out = _step_bounded(self.last[:3], dx[:3], MAX_ACCEL * period) + _step_bounded(
            self.last[3:], dx[3:], MAX_TURN_ACCEL * period
        )
        self.last = out
        return out


def _step_bounded(last: list[float], goal: list[float], most: float) -> list[float]:
    step = [g - a for g, a in zip(goal, last, strict=True)]
    size = math.sqrt(sum(s * s for s in step))
    if size <= most:
        return list(goal)
    return [a + s * most / size for a, s in zip(last, step, strict=True)]


@dataclass
class CornerGovernor:
    """The speed bound near a change of face under the beams, from the workcell's solids."""

    solids: approach.Solids
    beams: list[Beam]
    turn_gain: float  # k_θ, 1/s
    max_range: float  # mm: a beam's reach
    local: approach.Solids | None = None
    picked_at: np.ndarray | None = None

    def limit(self, flange: np.ndarray, direction: np.ndarray, speed: float) -> float:
        """mm/s: the speed along the path allowed now, the flange at `flange` (4×4, m) moving
        along `direction` (unit, world) at `speed` mm/s."""
        normals = []
        for b in self.beams:
            origin = flange[:3, :3] @ b.origin_flange + flange[:3, 3]
            axis = flange[:3, :3] @ b.axis_flange
            starts = origin[None, :] + (PROBES * frames.MM)[:, None] * direction[None, :]
            normals.append(self.normals_along(starts, axis))
        bound = speed
        for angle, ahead in changes_of_face(normals):
            bound = min(bound, corner_speed(angle, self.turn_gain) + max(ahead - MARGIN, 0.0) / BRAKE_TIME)
        return bound

    def normals_along(self, starts: np.ndarray, axis: np.ndarray) -> np.ndarray:
        """(k, 3): the normal (unit, world, out of the solid) of the face each beam from `starts`
        (k, 3; m) along `axis` meets within the beam's reach; NaN where it meets none."""
        solids = self.around(starts[len(starts) // 2])
        reach = self.max_range * frames.MM
        t = np.zeros(len(starts))
        for _ in range(TRACE_STEPS):
            d = solids.distance(starts + t[:, None] * axis[None, :])
            t = np.minimum(t + np.maximum(d, 0.0), reach)
        points = starts + t[:, None] * axis[None, :]
        normals = _gradients(solids, points)
        missed = (t >= reach) | (np.abs(solids.distance(points)) > 2e-4)
        normals[missed] = np.nan
        return normals

    def around(self, point: np.ndarray) -> approach.Solids:
        """The boxes within LOCAL_ROOM of `point` (m), picked again once it has moved half that."""
        moved = self.picked_at is None or float(np.linalg.norm(point - self.picked_at)) > LOCAL_ROOM / 2
        if self.local is None or moved:
            self.local = self.solids.near(point, LOCAL_ROOM + self.max_range * frames.MM)
            self.picked_at = point
        return self.local


PROBES = np.arange(-SETTLE, LOOK_AHEAD + PROBE_STEP / 2, PROBE_STEP)  # mm along the path
HERE = int(np.argmin(np.abs(PROBES)))


def changes_of_face(normals: list[np.ndarray]) -> list[tuple[float, float]]:
    """(the change in deg, mm of path to it; 0 when a beam is in it) of each change of face under
    the beams: between the two beams' faces now, and along each beam's probes (PROBES), one
    behind it (within SETTLE: the loop still settling) counting as here."""
    found = []
    now = [n[HERE] for n in normals if not np.isnan(n[HERE]).any()]
    if len(now) == 2 and (between := _angle(now[0], now[1])) > FACE_CHANGE:
        found.append((between, 0.0))  # the beams on two faces: the gripper is turning
    for n in normals:
        if np.isnan(n[HERE]).any():
            continue
        seen = ~np.isnan(n).any(axis=1)
        angles = np.degrees(np.arccos(np.clip(n[seen] @ n[HERE], -1.0, 1.0)))
        off = angles > FACE_CHANGE
        if off.any():
            where = PROBES[seen][off]
            found.append((float(angles[off].max()), max(float(where.min()), 0.0)))
    return found


def corner_speed(angle: float, gain: float) -> float:
    """v_corner (mm/s) through a change of face of `angle` degrees, the θx loop's k_θ `gain`."""
    return max(MIN_CORNER_SPEED, 2.0 * CORNER_LAG * gain / max(math.radians(angle), 1e-3))


def _gradients(solids: approach.Solids, points: np.ndarray) -> np.ndarray:
    """(k, 3): the signed distance's gradient at each point, normalized (the face's outward normal)."""
    h = 5e-5  # m
    offsets = np.vstack([np.eye(3), -np.eye(3)]) * h
    d = solids.distance((points[:, None, :] + offsets[None]).reshape(-1, 3)).reshape(len(points), 6)
    g = (d[:, :3] - d[:, 3:]) / (2 * h)
    size = np.linalg.norm(g, axis=1, keepdims=True)
    return g / np.maximum(size, 1e-9)


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip(a @ b, -1.0, 1.0))))


class ProximityGovernor:
    """The three parts as CompMove's proximity loop calls them each period: pace (the nominal
    velocity under the corner governor), correction (the law on the readings taken, bounded)
    and commanded (the velocity sent, for the next period's rates)."""

    def __init__(
        self,
        law: np.ndarray,
        setpoint: np.ndarray,
        beams: list[Beam],
        period: float,
        solids: approach.Solids | None,
        max_range: float,
    ):
        self.law, self.setpoint, self.beams, self.period = law, setpoint, beams, period
        self.hold = BeamHold(beams)
        self.bounds = CorrectionBounds()
        self.max_range = max_range
        self.turn_gain = turn_gain(law, beams)
        self.governor = (
            None
            if solids is None or len(beams) < 2
            else CornerGovernor(solids, beams, self.turn_gain, max_range)
        )
        self.rates = self.rates_now = [0.0] * len(beams)
        self.look_every = max(1, int(round(LOOK_EVERY / period)))
        self.look_count, self.limit = 0, math.inf
        self.slowed = False  # the nominal speed was bounded this period
        self.corner_speed = math.inf  # the bound of now, mm/s (inf: none)

    def pace(self, nominal: list[float], flange: np.ndarray, compliance_rotation: np.ndarray) -> list[float]:
        """The nominal velocity (compliance frame) no faster than the corner governor allows;
        `compliance_rotation` the compliance frame's axes in the world."""
        speed = math.sqrt(nominal[0] ** 2 + nominal[1] ** 2 + nominal[2] ** 2)
        self.slowed = False
        if speed == 0.0:
            return nominal
        limit = self.look(nominal, flange, compliance_rotation, speed)
        if self.hold.held and self.turn_gain > 0.0:  # the readings' jump: an edge under a beam
            limit = min(limit, corner_speed(HELD_TURN, self.turn_gain))
        self.corner_speed = limit
        if limit >= speed:
            return nominal
        self.slowed = True
        scale = limit / speed
        return [c * scale for c in nominal]

    def look(self, nominal: list[float], flange: np.ndarray, rotation: np.ndarray, speed: float) -> float:
        if self.governor is None:
            return math.inf
        self.look_count -= 1
        if self.look_count <= 0:
            self.look_count = self.look_every
            direction = rotation @ np.array(nominal[:3]) / speed
            self.limit = self.governor.limit(flange, direction, speed)
        return self.limit

    def correction(self, ir: np.ndarray) -> list[float]:
        """C·(Dd − D) on the readings the hold takes, no echo as the end of the range, bounded."""
        seen = np.minimum(ir, self.max_range)
        taken = self.hold.take(seen, self.rates, self.period)
        d = seen.copy()
        for k, b in enumerate(self.beams):
            d[b.index] = taken[k]
        return self.bounds.bound((self.law @ (self.setpoint - d)).tolist(), self.period)

    def commanded(self, xc: list[float]) -> None:
        """The velocity sent this period (compliance frame): the next period's rates are the
        larger of this one's and the last one's (the arm follows through the twist filter)."""
        now = beam_rates(self.beams, xc)
        self.rates = [max(a, b) for a, b in zip(now, self.rates_now, strict=True)]
        self.rates_now = now
