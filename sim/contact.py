"""The compliant contact element between the tool and the cell.

pybullet's own soft contacts (contactStiffness/contactDamping) are solved inside its
constraint solver; at 1 kHz they put a damped force loop into a limit cycle. So the tool
does not collide through pybullet at all. Each tick this module measures how far the
tool's contact geometry (a chain of spheres in the tool link's frame) has sunk into the
cell's boxes, analytically, and turns that into a wrench from a spring and damper with
Coulomb friction. The spring stands for the wrist sensor's own compliance in series with
the contact: CONTACT_STIFFNESS, 2 N/mm, is what the runtime's damping gains K are
designed against (see docs/workcell.md).

Per sphere, the depth is that into the union of the boxes (the deepest box), so a sphere
rolling over an edge between two boxes of the contour feels one surface, not two.
Spheres add up: a peg in a hole touching two walls gets two forces.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

CONTACT_STIFFNESS = 2000.0  # N/m: sensor + contact compliance, 2 N/mm
# Damping time constant c/k = 1 ms, one tick: it takes the edge off an impact without
# adding a force the damping controller would notice (0.02 N at 10 mm/s).
CONTACT_DAMPING = 2.0  # N·s/m
FRICTION_MU = 0.2
FRICTION_SMOOTHING = 1e-3  # m/s: below this sliding speed friction fades in linearly
APEX_RADIUS = 1e-4  # m: the sharp peg's point
NEAR_REFRESH = 8  # ticks between broad-phase refreshes
NEAR_MARGIN = 0.03  # m the tool may travel between refreshes (the PUMA's tool moves < 2 m/s)


@dataclass(frozen=True)
class Box:
    """An obstacle: a box of the cell, in the world."""

    name: str
    pose: np.ndarray  # 4×4, the box's centre and axes
    half_extents: np.ndarray  # (3,)

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        reach = np.abs(self.pose[:3, :3]) @ self.half_extents
        return self.pose[:3, 3] - reach, self.pose[:3, 3] + reach


@dataclass(frozen=True)
class Spheres:
    """The contact geometry of what the gripper carries, in the tool link's frame."""

    centers: np.ndarray  # (S, 3), m
    radii: np.ndarray  # (S,), m


@dataclass
class ContactResult:
    """The wrench the cell applies to the tool (world axes; moment about `origin`)."""

    force: np.ndarray
    torque: np.ndarray
    origin: np.ndarray
    points: int  # how many spheres touch


class Obstacles:
    """The cell's boxes as arrays, for vectorised sphere–box depths."""

    def __init__(self, boxes: list[Box]) -> None:
        self.boxes = boxes
        self.rotations = np.array([b.pose[:3, :3] for b in boxes])  # (B, 3, 3)
        self.rotation_rows = [r.tolist() for r in self.rotations]  # the same, as plain floats
        self.origins = np.array([b.pose[:3, 3] for b in boxes])  # (B, 3)
        self.half = np.array([b.half_extents for b in boxes])  # (B, 3)
        # local = world · M − T for all boxes at once: M (3, 3B) holds the rotations side by side
        self.to_local = np.hstack(list(self.rotations))
        self.offset = np.concatenate([o @ r for o, r in zip(self.origins, self.rotations, strict=True)])
        bounds = [b.aabb() for b in boxes]
        self.lo = np.array([lo for lo, _ in bounds])
        self.hi = np.array([hi for _, hi in bounds])
        self.top = float(self.hi[:, 2].max())
        self._subsets: dict[tuple[int, ...], Obstacles] = {}

    def subset(self, which: np.ndarray) -> Obstacles:
        """The boxes `which` as Obstacles of their own (made once per distinct set)."""
        key = tuple(which.tolist())
        if key not in self._subsets:
            self._subsets[key] = Obstacles([self.boxes[i] for i in key])
        return self._subsets[key]

    def near(self, point: np.ndarray, radius: float) -> np.ndarray:
        """Indices of the boxes whose bounds come within `radius` of `point`."""
        gap = np.maximum(self.lo - point, point - self.hi)  # per axis, > 0 outside the bounds
        return (gap.max(axis=1) <= radius).nonzero()[0]


def sphere_depths(
    centers: np.ndarray,
    radii: np.ndarray,
    obstacles: Obstacles,
    previous: dict[int, list[float]] | None = None,
) -> list[tuple[int, float, list[float], list[float]]]:
    """The spheres that sink into the union of the boxes, as (sphere index, depth, outward
    unit normal (world), nearest point of the surface (world)), vectors as plain floats.
    The test runs on all spheres and boxes at once; the few spheres that touch are then
    handled one by one.
    `previous` holds the normals of the spheres that touched on the last tick: a sphere
    whose centre has sunk inside a box keeps pushing out through the face it came in by
    (the nearest face of a thin box would, past half its thickness, be the far one)."""
    local = (centers @ obstacles.to_local - obstacles.offset).reshape(len(centers), -1, 3)  # (S, B, 3)
    q = np.abs(local) - obstacles.half
    q_out = np.maximum(q, 0.0)
    sdf = np.sqrt(np.einsum("sbi,sbi->sb", q_out, q_out)) + np.minimum(q.max(axis=2), 0.0)
    depth = (radii - sdf.min(axis=1)).tolist()  # in the union of the boxes: from the nearest one
    hits = [i for i, d in enumerate(depth) if d > 0.0]  # (on a handful of spheres, cheaper than numpy)
    if not hits:
        return []
    best = sdf.argmin(axis=1).tolist()
    previous = previous or {}
    return [_touch(i, best[i], float(radii[i]), local, obstacles, centers, previous.get(i)) for i in hits]


def _touch(
    i: int,
    b: int,
    radius: float,
    local: np.ndarray,
    obstacles: Obstacles,
    centers: np.ndarray,
    previous: list[float] | None,
):
    """One touching sphere against box b: the outward normal toward its centre from the
    nearest surface point if the centre is outside; else out of the face whose normal is
    nearest the previous normal, or with no previous contact the nearest face.
    (Plain floats: on three numbers they are faster than numpy.)"""
    l, half = local[i, b].tolist(), obstacles.half[b].tolist()
    q = [abs(x) - h for x, h in zip(l, half, strict=True)]
    q_out = [max(x, 0.0) for x in q]
    outside = math.sqrt(q_out[0] ** 2 + q_out[1] ** 2 + q_out[2] ** 2)
    rows = obstacles.rotation_rows[b]
    if outside > 1e-12:
        n_local = [math.copysign(x / outside, y) for x, y in zip(q_out, l, strict=True)]
        sdf = outside
    else:
        if previous is None:
            k = max(range(3), key=q.__getitem__)
            sign = 1.0 if l[k] >= 0.0 else -1.0
        else:
            p = [sum(r[axis] * v for r, v in zip(rows, previous, strict=True)) for axis in range(3)]  # Rᵀ·n
            k = max(range(3), key=lambda axis: abs(p[axis]))
            sign = 1.0 if p[k] >= 0.0 else -1.0
        n_local = [0.0, 0.0, 0.0]
        n_local[k] = sign
        sdf = sign * l[k] - half[k]  # minus the distance in to that face
    normal = [r[0] * n_local[0] + r[1] * n_local[1] + r[2] * n_local[2] for r in rows]  # R·n
    point = [c - sdf * n for c, n in zip(centers[i].tolist(), normal, strict=True)]
    return i, radius - sdf, normal, point


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b for 3-vectors (np.cross costs ten times more on vectors this short; and
    indexing numpy arrays element by element costs more than the arithmetic: plain floats)."""
    return np.array(cross3(np.asarray(a).tolist(), np.asarray(b).tolist()))


class ContactElement:
    """Spring, damper and smoothed Coulomb friction between the tool spheres and the cell."""

    def __init__(self, obstacles: Obstacles, spheres: Spheres) -> None:
        self.obstacles = obstacles
        self._near: Obstacles | None = None
        self._countdown = 0
        self._normals: dict[int, list[float]] = {}  # of the spheres that touched last tick
        self.set_spheres(spheres)

    def set_spheres(self, spheres: Spheres) -> None:
        self.spheres = spheres
        self.reach = float(np.max(np.linalg.norm(spheres.centers, axis=1) + spheres.radii))
        self._countdown = 0
        self._normals = {}

    def may_touch(self, position) -> bool:
        """Could the tool, its link frame at `position`, touch anything now? The broad
        phase: every NEAR_REFRESH calls it picks the boxes within reach plus NEAR_MARGIN
        of travel; in between it only counts."""
        if self._countdown <= 0:
            which = self.obstacles.near(np.asarray(position), self.reach + NEAR_MARGIN)
            self._near = self.obstacles.subset(which) if len(which) else None
            self._countdown = NEAR_REFRESH
        self._countdown -= 1
        return self._near is not None

    def wrench(
        self,
        position: np.ndarray,
        rotation: np.ndarray,
        com: Sequence[float],
        velocity: Sequence[float],
        omega: Sequence[float],
    ) -> ContactResult | None:
        """The contact wrench on the tool, or None when nothing touches. Call may_touch
        first, once per tick.

        position, rotation: the tool link frame in the world; com, velocity, omega: a point
        of the link and its velocity, and the link's angular velocity (world), as plain
        floats (pybullet's tuples)."""
        if self._near is None:
            self._normals = {}
            return None
        centers = position + self.spheres.centers @ rotation.T
        touches = sphere_depths(centers, self.spheres.radii, self._near, self._normals)
        self._normals = {i: normal for i, _, normal, _ in touches}
        if not touches:
            return None
        force, torque = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        o, c, v0, w = position.tolist(), com, velocity, omega
        for _, depth, n, p in touches:
            r = [p[0] - c[0], p[1] - c[1], p[2] - c[2]]
            v = [a + b for a, b in zip(v0, cross3(w, r), strict=True)]  # velocity of the touching point
            vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2]
            f_normal = max(CONTACT_STIFFNESS * depth - CONTACT_DAMPING * vn, 0.0)
            v_t = [v[k] - vn * n[k] for k in range(3)]
            speed = math.sqrt(v_t[0] ** 2 + v_t[1] ** 2 + v_t[2] ** 2 + FRICTION_SMOOTHING**2)
            friction = FRICTION_MU * f_normal / speed
            f = [f_normal * n[k] - friction * v_t[k] for k in range(3)]
            t = cross3([p[0] - o[0], p[1] - o[1], p[2] - o[2]], f)
            for k in range(3):
                force[k] += f[k]
                torque[k] += t[k]
        return ContactResult(np.array(force), np.array(torque), position.copy(), len(touches))


def cross3(a: list[float], b: list[float]) -> list[float]:
    """a × b for 3-vectors as plain floats (lists or tuples)."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def peg_spheres(tip_z: float, radius: float, shaft_from: float) -> Spheres:
    """A round-ended peg along +z of the tool frame: the end sphere, then the shaft from
    10 mm behind the tip back to `shaft_from`, every 2.5 mm (so that pressing on the end
    up to ~5 mm deep touches with the end alone)."""
    shaft = np.arange(tip_z - radius - 0.010, shaft_from - 1e-9, -0.0025)
    zs = np.concatenate([[tip_z - radius], shaft])
    return _on_axis(zs, np.full(len(zs), radius))


def sharp_peg_spheres(tip_z: float, radius: float, cone: float, shaft_from: float) -> Spheres:
    """A peg ending in a cone of length `cone`: a 0.1 mm sphere whose end is the apex,
    spheres inscribed in the cone further back, then the shaft."""
    sin_half = radius / np.hypot(radius, cone)
    s = np.array([0.008, 0.013])  # distances of the inscribed spheres' centres from the apex
    shaft = np.arange(tip_z - cone - 0.0025, shaft_from - 1e-9, -0.0025)
    zs = np.concatenate([[tip_z - APEX_RADIUS], tip_z - s, shaft])
    radii = np.concatenate([[APEX_RADIUS], s * sin_half, np.full(len(shaft), radius)])
    return _on_axis(zs, radii)


def finger_spheres(finger_y: float, tip_z: float, radius: float) -> Spheres:
    """One sphere at each finger tip (the fingers should never touch, but if they do the
    wrist sensor feels it like any other contact below it)."""
    centers = np.array([[0.0, -finger_y, tip_z - radius], [0.0, finger_y, tip_z - radius]])
    return Spheres(centers, np.full(2, radius))


def join(*parts: Spheres) -> Spheres:
    return Spheres(np.vstack([p.centers for p in parts]), np.concatenate([p.radii for p in parts]))


def _on_axis(zs: np.ndarray, radii: np.ndarray) -> Spheres:
    centers = np.zeros((len(zs), 3))
    centers[:, 2] = zs
    return Spheres(centers, radii)
