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

from sim.sensors.materials import MATERIALS, material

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

MaterialOf = Callable[[int, int], str | None]

# The reflectance parameters (diffuse, specular, shininess) of every material as columns, for
# computing all rays at once; the last column, NOTHING, is what a ray that met nothing reflects.
MATERIAL_COLUMN = {name: i for i, name in enumerate(MATERIALS)}
NOTHING = len(MATERIALS)
MATERIAL_TABLE = np.array([[m.diffuse, m.specular, m.shininess] for m in MATERIALS.values()] + [[0, 0, 1]]).T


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

    def cast(self, client_id: int, poses: np.ndarray) -> RayHits:
        """Cast from each pose (n, 4, 4) in the world."""
        n, k = len(poses), len(self.directions)
        world = (poses[:, :3, :] @ self._columns).transpose(0, 2, 1)  # (n, 3k, 3)
        starts, ends = world[:, :k].reshape(n * k, 3), world[:, k : 2 * k].reshape(n * k, 3)
        results = p.rayTestBatch(starts, ends, numThreads=1, physicsClientId=client_id)
        body, link, fraction, _, normals = zip(*results, strict=True)
        along = np.fromiter(fraction, float, n * k).reshape(n, k) * self._cast_length - self.backset
        # cos θ = −(ray direction) · normal; a ray that met nothing has a zero normal
        normals = np.fromiter(chain.from_iterable(normals), float, 3 * n * k).reshape(n, k, 3)
        cos_inc = -np.einsum("nki,nki->nk", world[:, 2 * k :], normals)
        return RayHits(body, link, np.maximum(along, 0.0), np.maximum(cos_inc, 0.0))


class InfraredArray:
    """Six (or any number of) identical IR sensors, sampled together with one batch of rays."""

    max_range = MAX_RANGE

    def __init__(self, rng: np.random.Generator, *, noise: bool = True, ring_rays: int = RING_RAYS) -> None:
        """ring_rays: rays around the axis for the beam's width (0: the axis alone, cheapest);
        the calibration curves are measured with the same beam."""
        self._rng = rng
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

    # ------------------------------------------------------------ sampling
    def intensity(self, client_id: int, poses_world: list[np.ndarray], material_of: MaterialOf) -> np.ndarray:
        """The noise-free, unquantized reading of each sensor, in counts (the mean of many samples)."""
        poses = np.asarray(poses_world, dtype=float).reshape(-1, 4, 4)
        hits = self._cone.cast(client_id, poses)
        if max(hits.body) < 0:  # nothing within range: the common case in free space
            return np.zeros(len(poses))
        rho = self._reflectances(hits, material_of)  # 0 for a ray that met nothing
        falloff = (NEAR_FIELD / (hits.distance + NEAR_FIELD)) ** 2
        return GAIN_COUNTS * (rho * falloff) @ self._weights

    def sample(self, client_id: int, poses_world: list[np.ndarray], material_of: MaterialOf) -> np.ndarray:
        """Raw readings, one per pose (RF LF RC LC RE LE for the gripper), in counts; 0 is no echo."""
        mean = self.intensity(client_id, poses_world, material_of)
        noise = self._rng.standard_normal(len(mean))
        if self._noise:
            mean = mean + noise * np.hypot(NOISE_FLOOR_COUNTS, NOISE_RELATIVE * mean)
        counts = np.minimum(np.rint(mean), ADC_MAX)
        return np.where(counts < THRESHOLD_COUNTS, 0.0, counts)  # also what noise pushed below 0

    @staticmethod
    def _reflectances(hits: RayHits, material_of: MaterialOf) -> np.ndarray:
        """ρ (n, k) of each ray's surface at its incidence."""
        keys = list(zip(hits.body, hits.link, strict=True))
        column_of = {}  # the column of MATERIAL_TABLE of each surface seen, asked once each
        for key in dict.fromkeys(keys):
            column_of[key] = NOTHING if key[0] < 0 else MATERIAL_COLUMN[material(material_of(*key)).name]
        diffuse, specular, shininess = MATERIAL_TABLE[:, [column_of[key] for key in keys]]
        c = hits.cos_incidence.ravel()
        rho = diffuse * c + specular * np.maximum(2.0 * c * c - 1.0, 0.0) ** shininess
        return rho.reshape(hits.cos_incidence.shape)

    # ------------------------------------------------------------ calibration
    def materials(self) -> list[str]:
        """The materials with a calibration curve; the first (aluminium) is the contour block's."""
        return list(MATERIALS)

    def calibration(self, material_name: str) -> tuple[np.ndarray, np.ndarray]:
        """(readings increasing, distances m): the curve measured at normal incidence on a
        block of the material, in a pybullet scene of its own; computed once per material."""
        material(material_name)  # unknown names fail here, with the list of known ones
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
