"""The six infrared proximity sensors of the gripper (paper section 2.2, Fig. 2b).

Each sensor is a modulated IR emitter beside a phototransistor, looking along
its own +Z. Its beam is cast as a few rays, the axis and a ring at the beam's
half-angle; each ray that meets a surface within the range returns

    I_k = ρ(θ_k) · (r0 / (r_k + r0))²

with r_k the distance along the ray, θ_k the angle of incidence, ρ the
surface's reflectance (materials.py) and r0 the near-field length of the
emitter/receiver geometry (the return is finite at contact). The reading is the
beam-weighted sum of the rays, scaled to A/D counts, plus noise, through a
12-bit A/D; below the detection threshold, or with nothing within MAX_RANGE,
it reads 0 (no echo). Rays are cast only when the array is sampled.

A reading is turned back into a distance with a calibration curve per
material, measured here in the simulator at normal incidence (calibration());
read with the wrong material's curve, or off an oblique surface, the distance
is biased the way a real sensor's is.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from itertools import chain

import numpy as np
import pybullet as p

from sim.sensors.materials import MATERIALS, Material, material

MAX_RANGE = 0.040  # m: rays end here, beyond it nothing is seen
NEAR_FIELD = 0.006  # m, r0: the emitter-receiver geometry that keeps the return finite at contact
BEAM_HALF_ANGLE = np.radians(8.0)  # the ring of rays around the axis
RING_RAYS = 4
AXIS_WEIGHT = 0.4  # share of the beam's power on the axis ray; the ring shares the rest
GAIN_COUNTS = 4000.0  # reading of a perfect reflector (ρ = 1) at contact, in counts
ADC_MAX = 4095  # 12-bit unipolar converter
NOISE_FLOOR_COUNTS = 0.8  # rms electronic noise, counts
NOISE_RELATIVE = 0.005  # rms noise proportional to the signal (ambient light, LED drift)
THRESHOLD_COUNTS = 5  # the detector reports nothing below this
CALIBRATION_STEP = 0.00025  # m between the rungs of the calibration ladder
# Rays start this far behind the sensor's face (inside its housing): Bullet reports a ray
# that starts within its 1 mm collision margin of a surface as a hit at the start, which
# would flatten the curve below 1 mm; from inside a body, a ray does not hit that body.
RAY_BACKSET = 0.002  # m
FEW_RAYS = 8  # a bundle of at most this many rays is worked out in plain floats, not numpy

MaterialOf = Callable[[int, int], str | None]


def cone_directions(ring: int, half_angle: float) -> np.ndarray:
    """Unit ray directions in the sensor frame: +Z first, then a ring at half_angle about it."""
    a = 2 * np.pi * np.arange(ring) / ring
    s = np.sin(half_angle)
    ring_dirs = np.column_stack([s * np.cos(a), s * np.sin(a), np.full(ring, np.cos(half_angle))])
    return np.vstack([[0.0, 0.0, 1.0], ring_dirs])


@dataclass
class RayHits:
    """What each of the k rays of n sensors met. A ray that met nothing has body −1, the
    distance of its end and cos_incidence 0."""

    body: tuple[int, ...]  # pybullet body id per ray, n·k in sensor-major order
    link: tuple[int, ...]  # link index per ray (−1 the base)
    distance: np.ndarray  # (n, k) m along the ray from the sensor's origin
    cos_incidence: np.ndarray  # (n, k) cos of the angle between the ray and the surface normal


class RayCone:
    """A fixed bundle of rays in a sensor's frame, cast from many poses with one rayTestBatch.

    Each ray starts backset behind the sensor's origin (see RAY_BACKSET) and ends length
    ahead of it; distances are measured from the origin, a surface met between the start
    and the origin being at distance 0."""

    def __init__(self, directions: np.ndarray, lengths: np.ndarray, backset: float = 0.0) -> None:
        self.directions = directions
        self.lengths = lengths
        self.backset = backset
        k = len(directions)
        # columns in the sensor frame, homogeneous: ray starts, ray ends (points), ray directions
        # (vectors): one matrix product takes them all into the world
        columns = np.hstack([-backset * directions.T, lengths * directions.T, directions.T])
        self._columns = np.vstack([columns, np.concatenate([np.ones(2 * k), np.zeros(k)])])
        self._cast_length = lengths + backset

    def cast(self, client_id: int, poses: np.ndarray | list[np.ndarray]) -> RayHits:
        """Cast from each pose (n, 4, 4) in the world."""
        return self.mount(np.asarray(poses, dtype=float).reshape(-1, 4, 4)).cast(client_id, _EYE4)

    def mount(self, frames: np.ndarray) -> RayBundle:
        """The cone at each of the fixed frames (n, 4, 4) of a carrier (the sensors on the
        flange), ready to be cast from wherever the carrier is."""
        frames = np.asarray(frames, dtype=float).reshape(-1, 4, 4)
        n, k = len(frames), len(self.directions)
        # (n, 4, [starts | ends | directions] × k) → (4, [starts of all | ends of all | directions of all])
        columns = (frames @ self._columns).reshape(n, 4, 3, k).transpose(1, 2, 0, 3).reshape(4, 3, n * k)
        columns[:, 2] *= -1.0  # directions reversed: cos θ is then (−direction) · normal as it stands
        return RayBundle(columns.transpose(1, 2, 0), np.tile(self._cast_length, n), self.backset, (n, k))


_EYE4 = np.eye(4)


class RayBundle:
    """A RayCone at fixed frames of a carrier (the six IR sensors on the flange), cast
    with one rayTestBatch. Sampling is the hot path of the sensors, so everything that
    does not move is done once: the rays, in the carrier's frame, are the rows of one
    matrix, and one product with the carrier's pose takes all their starts, ends and
    directions into the world."""

    def __init__(self, rows: np.ndarray, length: np.ndarray, backset: float, shape: tuple[int, int]) -> None:
        """rows (3, m, 4): homogeneous ray starts, ray ends and reversed directions in the
        carrier's frame; length (m,) of each ray from its start, which is backset behind
        its sensor's origin; shape: (sensors, rays per sensor)."""
        self.count, self.shape = rows.shape[1], shape
        self._rows = np.ascontiguousarray(rows.reshape(3 * self.count, 4))  # the product comes out C-ordered
        self._length, self._backset = length, backset
        self._lengths = length.tolist()
        # what a cast whose rays met nothing reports: body −1, the distance of the ray's end, cos 0
        nothing = (-1,) * self.count
        self.misses = RayHits(nothing, nothing, (length - backset).reshape(shape), np.zeros(shape))
        # the box (carrier's axes) around every ray, for may_meet()
        points = rows[:2, :, :3].reshape(-1, 3)
        low, high = points.min(axis=0), points.max(axis=0)
        self._box_centre, self._box_half = (low + high) / 2, (high - low) / 2

    def may_meet(self, client_id: int, carrier: np.ndarray, ignore: int = -1) -> bool:
        """Could a ray meet anything with the carrier at `carrier`? False when no body but
        `ignore` (the robot, which the rays pass through) has its bounds near the box
        around the rays: then no ray can hit, as Bullet tests a ray only against bodies
        whose bounds it crosses. A broad phase of a µs or two for the ~20 µs of casting
        short rays in free space."""
        rotation = carrier[:3, :3]
        centre = rotation @ self._box_centre + carrier[:3, 3]
        half = np.abs(rotation) @ self._box_half
        low, high = (centre - half).tolist(), (centre + half).tolist()
        near = p.getOverlappingObjects(low, high, physicsClientId=client_id) or ()  # None when empty
        return any(body != ignore for body, _ in near)

    def rays(self, carrier: np.ndarray) -> np.ndarray:
        """All rays in the world, (3m, 3): the starts, then the ends, then the directions reversed."""
        return self._rows @ carrier[:3].T

    def cast(self, client_id: int, carrier: np.ndarray) -> RayHits:
        """Cast all rays with the carrier at `carrier` (4×4, world)."""
        world, m = self.rays(carrier), self.count
        results = p.rayTestBatch(world[:m], world[m : 2 * m], numThreads=1, physicsClientId=client_id)
        body, link, fraction, _, normals = zip(*results, strict=True)
        if max(body) < 0:  # nothing met: the common case of the short IR rays in free space
            return self.misses
        if m <= FEW_RAYS:  # the ultrasound's beam: on a handful of rays plain floats are cheaper
            reversed_directions = world[2 * m :].tolist()
            backset, shape = self._backset, self.shape
            along = zip(fraction, self._lengths, strict=True)
            distance = [max(f * length - backset, 0.0) for f, length in along]
            cos_incidence = [
                max(n[0] * d[0] + n[1] * d[1] + n[2] * d[2], 0.0)
                for n, d in zip(normals, reversed_directions, strict=True)
            ]
            return RayHits(body, link, np.reshape(distance, shape), np.reshape(cos_incidence, shape))
        along = np.fromiter(fraction, float, m) * self._length - self._backset
        normal_rows = np.fromiter(chain.from_iterable(normals), float, 3 * m).reshape(m, 3)
        # cos θ = −(ray direction) · normal; a ray that met nothing has a zero normal
        cos_incidence = np.einsum("ki,ki->k", world[2 * m :], normal_rows)
        distance, cos_incidence = np.maximum(along, 0.0), np.maximum(cos_incidence, 0.0)
        return RayHits(body, link, distance.reshape(self.shape), cos_incidence.reshape(self.shape))


class InfraredArray:
    """Six (or any number of) identical IR sensors, sampled together with one batch of rays."""

    max_range = MAX_RANGE

    def __init__(
        self,
        rng: np.random.Generator,
        *,
        noise: bool = True,
        ring_rays: int = RING_RAYS,
        materials: dict[str, Material] | None = None,
    ) -> None:
        """ring_rays: rays around the axis for the beam's width (0: the axis alone, cheapest);
        the calibration curves are measured with the same beam. materials: the surfaces it
        may meet (MATERIALS if None; a workcell's own); the first is the default calibration."""
        self._rng = rng
        self._materials = MATERIALS if materials is None else materials
        # The reflectance parameters (diffuse, specular, shininess) of every material as columns,
        # for computing all rays at once; the last column, self._nothing, is what a ray that met
        # nothing reflects.
        self._column = {name: i for i, name in enumerate(self._materials)}
        self._nothing = len(self._materials)
        rows = [[m.diffuse, m.specular, m.shininess] for m in self._materials.values()]
        self._table = np.array([*rows, [0, 0, 1]]).T
        self._noise = noise
        directions = cone_directions(ring_rays, BEAM_HALF_ANGLE)
        # ring rays are longer so that every ray ends on the plane MAX_RANGE ahead
        self._cone = RayCone(directions, MAX_RANGE / directions[:, 2], RAY_BACKSET)
        axis = AXIS_WEIGHT if ring_rays else 1.0
        self._weights = np.concatenate([[axis], np.full(ring_rays, (1 - axis) / max(ring_rays, 1))])
        self._curves: dict[str, tuple[np.ndarray, np.ndarray]] = {}

    @property
    def rays_per_sensor(self) -> int:
        return len(self._cone.directions)

    def mount(self, frames: np.ndarray) -> RayBundle:
        """The array's beams at fixed frames (n, 4, 4) of a carrier, for sample_hits()."""
        return self._cone.mount(frames)

    # ------------------------------------------------------------ sampling
    def intensity(self, client_id: int, poses_world: list[np.ndarray], material_of: MaterialOf) -> np.ndarray:
        """The noise-free, unquantized reading of each sensor, in counts (the mean of many samples)."""
        return self.intensity_of(self._cone.cast(client_id, poses_world), material_of)

    def intensity_of(self, hits: RayHits, material_of: MaterialOf) -> np.ndarray:
        """intensity() of rays already cast (the beams of this array, sensor-major)."""
        if max(hits.body) < 0:  # nothing within range: the common case in free space
            return np.zeros(len(hits.distance))
        rho = self._reflectances(hits, material_of)  # 0 for a ray that met nothing
        falloff = (NEAR_FIELD / (hits.distance + NEAR_FIELD)) ** 2
        return GAIN_COUNTS * (rho * falloff) @ self._weights

    def sample(self, client_id: int, poses_world: list[np.ndarray], material_of: MaterialOf) -> np.ndarray:
        """Raw readings, one per pose (RF LF RC LC RE LE for the gripper), in counts; 0 is no echo."""
        return self.sample_hits(self._cone.cast(client_id, poses_world), material_of)

    def sample_hits(self, hits: RayHits, material_of: MaterialOf) -> np.ndarray:
        """sample() of rays already cast (by a RayBundle of mount(), say)."""
        noise = self._rng.standard_normal(len(hits.distance))
        if max(hits.body) < 0:  # nothing in range (the common case): the noise floor alone
            counts = np.rint(noise * NOISE_FLOOR_COUNTS) if self._noise else np.zeros(len(noise))
            return np.where(counts < THRESHOLD_COUNTS, 0.0, counts)
        mean = self.intensity_of(hits, material_of)
        if self._noise:
            mean = mean + noise * np.hypot(NOISE_FLOOR_COUNTS, NOISE_RELATIVE * mean)
        counts = np.minimum(np.rint(mean), ADC_MAX)
        return np.where(counts < THRESHOLD_COUNTS, 0.0, counts)  # also what noise pushed below 0

    def _reflectances(self, hits: RayHits, material_of: MaterialOf) -> np.ndarray:
        """ρ (n, k) of each ray's surface at its incidence."""
        keys = list(zip(hits.body, hits.link, strict=True))
        column_of = {  # the column of self._table of each surface seen, asked once each
            key: self._nothing
            if key[0] < 0
            else self._column[material(material_of(*key), self._materials).name]
            for key in set(keys)
        }
        columns = np.fromiter(map(column_of.__getitem__, keys), np.intp, len(keys))
        diffuse, specular, shininess = self._table.take(columns, axis=1)
        c = hits.cos_incidence.ravel()
        rho = diffuse * c + specular * np.maximum(2.0 * c * c - 1.0, 0.0) ** shininess
        return rho.reshape(hits.cos_incidence.shape)

    # ------------------------------------------------------------ calibration
    def materials(self) -> list[str]:
        """The materials with a calibration curve; the first (aluminium in the lab cell) is the
        default calibration, the contour block's."""
        return list(self._materials)

    def calibration(self, material_name: str) -> tuple[np.ndarray, np.ndarray]:
        """(readings increasing, distances m): the curve measured at normal incidence on a
        block of the material, in a pybullet scene of its own; computed once per material."""
        material(material_name, self._materials)  # unknown names fail here, with the list of known ones
        if material_name not in self._curves:
            self._curves[material_name] = self._measure_curve(material_name)
        return self._curves[material_name]

    def distance(self, reading: float, material_name: str) -> float | None:
        """A reading turned back into a distance (m) with the material's curve; None for no echo."""
        if reading <= 0:
            return None
        readings, distances = self.calibration(material_name)
        return float(np.interp(reading, readings, distances))

    def _measure_curve(self, material_name: str) -> tuple[np.ndarray, np.ndarray]:
        distances = np.arange(0.0, MAX_RANGE, CALIBRATION_STEP)
        looking_down = np.diag([1.0, -1.0, -1.0, 1.0])  # +Z of the sensor along −Z of the world
        poses = np.repeat(looking_down[None], len(distances), axis=0)
        poses[:, 2, 3] = distances
        client = p.connect(p.DIRECT)
        try:
            block = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.1, 0.1, 0.02], physicsClientId=client)
            p.createMultiBody(0.0, block, basePosition=[0.0, 0.0, -0.02], physicsClientId=client)
            readings = self.intensity(client, list(poses), lambda body, link: material_name)
        finally:
            p.disconnect(client)
        seen = readings >= THRESHOLD_COUNTS
        return readings[seen][::-1].copy(), distances[seen][::-1].copy()
