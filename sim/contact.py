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

Three phases find the touches. Broad: the boxes within the tool's reach plus NEAR_MARGIN,
made again once the tool link's origin has moved NEAR_MARGIN from where they were made.
Mid: the sphere–box pairs of those boxes less than PAIR_MARGIN apart, made again once the
tool has moved PAIR_MARGIN (a bound on how far any sphere has gone) or the near boxes
changed. Narrow: every tick, those few pairs' depths in plain floats. Each phase only leaves
out what provably cannot touch, so the touches are those of testing every sphere against
every box.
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
NEAR_MARGIN = 0.03  # m the tool link's origin may travel before the broad phase is made again
_NEAR_TRAVEL_SQUARED = (0.999 * NEAR_MARGIN) ** 2  # a hair short of it: no rounding takes a travel past
_NOWHERE = (math.inf, math.inf, math.inf)
# m: the mid phase keeps the sphere–box pairs closer than this. Pressing on a surface up to
# ~5 mm deep that is the end sphere and the box(es) under it (the next sphere is 10 mm back);
# at 10 mm/s the pairs are made again every ~0.2 s.
PAIR_MARGIN = 0.002
_SMOOTHING_SQUARED = FRICTION_SMOOTHING**2


@dataclass(frozen=True)
class Surface:
    """The mechanical side of a box's material, as the contact element meets it: the
    spring, damper and Coulomb friction of the contact itself (what the robot adds in
    series, its wrist sensor and servo, is ContactElement's `series_compliance`)."""

    stiffness: float = CONTACT_STIFFNESS  # N/m
    damping: float = CONTACT_DAMPING  # N·s/m
    friction: float = FRICTION_MU  # μ, against the tool's material


DEFAULT_SURFACE = Surface()


@dataclass(frozen=True)
class Box:
    """An obstacle: a box of the cell, in the world."""

    name: str
    pose: np.ndarray  # 4×4, the box's centre and axes
    half_extents: np.ndarray  # (3,)
    surface: Surface = DEFAULT_SURFACE

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        reach = np.abs(self.pose[:3, :3]) @ self.half_extents
        return self.pose[:3, 3] - reach, self.pose[:3, 3] + reach


@dataclass(frozen=True)
class Spheres:
    """The contact geometry of what the gripper carries, in the tool link's frame."""

    centers: np.ndarray  # (S, 3), m
    radii: np.ndarray  # (S,), m


@dataclass(slots=True)
class ContactResult:
    """The wrench the cell applies to the tool (world axes; moment about `origin`).

    Held as plain floats (pybullet and the force sensor's arithmetic take them so, every
    tick); force, torque and origin give them as arrays. Made on every tick in contact, so
    not frozen (a frozen dataclass's constructor costs three times as much); nobody alters one."""

    force_xyz: list[float]
    torque_xyz: list[float]
    origin_xyz: list[float]
    points: int  # how many spheres touch

    @property
    def force(self) -> np.ndarray:
        return np.array(self.force_xyz)

    @property
    def torque(self) -> np.ndarray:
        return np.array(self.torque_xyz)

    @property
    def origin(self) -> np.ndarray:
        return np.array(self.origin_xyz)


class Obstacles:
    """The cell's boxes as arrays, for vectorised sphere–box depths."""

    def __init__(self, boxes: list[Box]) -> None:
        self.boxes = boxes
        self.rotations = np.array([b.pose[:3, :3] for b in boxes])  # (B, 3, 3)
        # the same as plain floats, for the narrow phase: R by rows, Rᵀ by rows, centre, half sizes
        self.rotation_rows = [r.tolist() for r in self.rotations]
        self.rotation_columns = [r.T.tolist() for r in self.rotations]
        self.origin_rows = [o.tolist() for o in (b.pose[:3, 3] for b in boxes)]
        self.half_rows = [b.half_extents.tolist() for b in boxes]
        self.surfaces = [b.surface for b in boxes]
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
    local, sdf = _box_distances(centers, obstacles)
    depth = (radii - sdf.min(axis=1)).tolist()  # in the union of the boxes: from the nearest one
    hits = [i for i, d in enumerate(depth) if d > 0.0]  # (on a handful of spheres, cheaper than numpy)
    if not hits:
        return []
    best = sdf.argmin(axis=1).tolist()
    previous = previous or {}
    return [
        _touch(i, float(radii[i]), local[i, b].tolist(), b, obstacles, centers[i].tolist(), previous.get(i))[
            :4
        ]
        for i, b in ((i, best[i]) for i in hits)
    ]


def _box_distances(centers: np.ndarray, obstacles: Obstacles) -> tuple[np.ndarray, np.ndarray]:
    """The centres in each box's frame (S, B, 3) and their signed distances to the boxes (S, B)."""
    local = (centers @ obstacles.to_local - obstacles.offset).reshape(len(centers), -1, 3)
    q = np.abs(local) - obstacles.half
    q_out = np.maximum(q, 0.0)
    return local, np.sqrt(np.einsum("sbi,sbi->sb", q_out, q_out)) + np.minimum(q.max(axis=2), 0.0)


def _touch(
    i: int,
    radius: float,
    l: list[float],
    b: int,
    obstacles: Obstacles,
    center: list[float],
    previous: list[float] | None,
):
    """Sphere i (centre `center`, world; `l` in the frame of box b) touching box b: the
    outward normal toward its centre from the nearest surface point if the centre is
    outside; else out of the face whose normal is nearest the previous normal, or with no
    previous contact the nearest face. (Plain floats: on three numbers they are faster
    than numpy.)"""
    half = obstacles.half_rows[b]
    (lx, ly, lz), (hx, hy, hz) = l, half
    qx, qy, qz = abs(lx) - hx, abs(ly) - hy, abs(lz) - hz
    ex, ey, ez = 0.0 if 0.0 > qx else qx, 0.0 if 0.0 > qy else qy, 0.0 if 0.0 > qz else qz  # max(q, 0.0)
    outside = math.sqrt(ex**2 + ey**2 + ez**2)
    rows = obstacles.rotation_rows[b]
    if outside > 1e-12:
        nx, ny, nz = (
            math.copysign(ex / outside, lx),
            math.copysign(ey / outside, ly),
            math.copysign(ez / outside, lz),
        )
        sdf = outside
    else:
        if previous is None:
            k = max(range(3), key=(qx, qy, qz).__getitem__)
            sign = 1.0 if l[k] >= 0.0 else -1.0
        else:
            p = [sum(r[axis] * v for r, v in zip(rows, previous, strict=True)) for axis in range(3)]  # Rᵀ·n
            k = max(range(3), key=lambda axis: abs(p[axis]))
            sign = 1.0 if p[k] >= 0.0 else -1.0
        n_local = [0.0, 0.0, 0.0]
        n_local[k] = sign
        nx, ny, nz = n_local
        sdf = sign * l[k] - half[k]  # minus the distance in to that face
    normal = [r[0] * nx + r[1] * ny + r[2] * nz for r in rows]  # R·n
    cx, cy, cz = center
    point = [cx - sdf * normal[0], cy - sdf * normal[1], cz - sdf * normal[2]]
    return i, radius - sdf, normal, point, obstacles.surfaces[b]


class ContactElement:
    """Spring, damper and smoothed Coulomb friction between the tool spheres and the cell.

    Each box's Surface is in series with the robot's own compliance, `series_compliance`
    (m/N: the wrist sensor's and the arm servo's, which pybullet's position-controlled
    arm does not have of itself): a touch on a box of stiffness k meets
    k_eff = k / (1 + k·series_compliance), and its damper c is seen through the series
    spring as c·(k_eff/k)² (the low-frequency limit of a Kelvin–Voigt element in series
    with a spring)."""

    def __init__(self, obstacles: Obstacles, spheres: Spheres, series_compliance: float = 0.0) -> None:
        self.obstacles = obstacles
        self.series_compliance = series_compliance
        self._near: Obstacles | None = None
        self._near_at: Sequence[float] = _NOWHERE  # the tool link's origin when _near was made
        self._normals: dict[int, list[float]] = {}  # of the spheres that touched last tick
        # the mid phase: per sphere near a box, (index, centre in the tool frame, radius, boxes
        # of _pairs_of), made with the tool frame at _pairs_at
        self._pairs: list[tuple[int, list[float], float, list[int]]] = []
        self._pairs_of: Obstacles | None = None
        self._pairs_at: tuple[Sequence[float], Sequence[float]] = ((0.0, 0.0, 0.0), (0.0,) * 9)
        self.set_spheres(spheres)

    @property
    def series_compliance(self) -> float:
        """m/N in series with every touch."""
        return self._series

    @series_compliance.setter
    def series_compliance(self, value: float) -> None:
        self._series = float(value)
        # per Surface (by id: the obstacles hold them), its k_eff, c_eff and μ with this in series
        self._springs: dict[int, tuple[float, float, float]] = {}

    def _spring(self, surface: Surface) -> tuple[float, float, float]:
        """k_eff, c_eff and μ of a Surface, through the series compliance (made once per Surface)."""
        spring = self._springs.get(id(surface))
        if spring is None:
            k = surface.stiffness / (1.0 + surface.stiffness * self._series)
            spring = self._springs[id(surface)] = (
                k,
                surface.damping * (k / surface.stiffness) ** 2,
                surface.friction,
            )
        return spring

    def set_spheres(self, spheres: Spheres) -> None:
        self.spheres = spheres
        self._centers = spheres.centers.tolist()
        self.reach = float(np.max(np.linalg.norm(spheres.centers, axis=1) + spheres.radii))
        self._lever = float(np.max(np.linalg.norm(spheres.centers, axis=1)))
        self._near_at = _NOWHERE
        self._normals = {}
        self._pairs_of = None

    def may_touch(self, position: Sequence[float]) -> bool:
        """Could the tool, its link frame at `position`, touch anything now? The broad
        phase: the boxes within reach plus NEAR_MARGIN of where the tool link's origin was
        when they were picked, picked again once it has moved farther than that (a box the
        tool touches is within reach of the origin, so within reach plus the travel of where
        they were picked). In between it costs a distance."""
        (x, y, z), (x0, y0, z0) = position, self._near_at
        dx, dy, dz = x - x0, y - y0, z - z0
        if not dx * dx + dy * dy + dz * dz <= _NEAR_TRAVEL_SQUARED:  # (a NaN position too)
            which = self.obstacles.near(np.asarray(position), self.reach + NEAR_MARGIN)
            self._near = self.obstacles.subset(which) if len(which) else None
            self._near_at = tuple(position)
        return self._near is not None

    def wrench(
        self,
        position: Sequence[float],
        rotation: Sequence[float],
        com: Sequence[float],
        velocity: Sequence[float],
        omega: Sequence[float],
    ) -> ContactResult | None:
        """The contact wrench on the tool, or None when nothing touches. Call may_touch
        first, once per tick.

        position, rotation: the tool link frame in the world (rotation as 9 floats by rows,
        as pybullet's getMatrixFromQuaternion gives it); com, velocity, omega: a point of
        the link and its velocity, and the link's angular velocity (world). All plain
        floats (pybullet's tuples)."""
        if self._near is None:
            self._normals = {}
            return None
        if self._near is not self._pairs_of or self._travel(position, rotation) > PAIR_MARGIN:
            self._make_pairs(position, rotation)
        touches = self._touches(position, rotation) if self._pairs else []
        self._normals = {touch[0]: touch[2] for touch in touches}
        if not touches:
            return None
        fx = fy = fz = tx = ty = tz = 0.0
        (ox, oy, oz), (cx, cy, cz), (vx0, vy0, vz0), (wx, wy, wz) = position, com, velocity, omega
        springs, smoothing = self._springs, _SMOOTHING_SQUARED
        for _, depth, (nx, ny, nz), (px, py, pz), surface in touches:  # written out: plain floats
            k, c, mu = springs.get(id(surface)) or self._spring(surface)
            rx, ry, rz = px - cx, py - cy, pz - cz
            vx, vy, vz = (
                vx0 + wy * rz - wz * ry,
                vy0 + wz * rx - wx * rz,
                vz0 + wx * ry - wy * rx,
            )  # v + ω × r
            vn = vx * nx + vy * ny + vz * nz
            f_normal = k * depth - c * vn
            f_normal = 0.0 if 0.0 > f_normal else f_normal  # max(f_normal, 0.0), as the builtin decides it
            ux, uy, uz = vx - vn * nx, vy - vn * ny, vz - vn * nz  # the sliding velocity
            speed = math.sqrt(ux * ux + uy * uy + uz * uz + smoothing)
            friction = mu * f_normal / speed
            gx, gy, gz = (
                f_normal * nx - friction * ux,
                f_normal * ny - friction * uy,
                f_normal * nz - friction * uz,
            )
            ax, ay, az = px - ox, py - oy, pz - oz
            fx, fy, fz = fx + gx, fy + gy, fz + gz
            tx, ty, tz = tx + (ay * gz - az * gy), ty + (az * gx - ax * gz), tz + (ax * gy - ay * gx)
        return ContactResult([fx, fy, fz], [tx, ty, tz], list(position), len(touches))

    def _travel(self, position: Sequence[float], rotation: Sequence[float]) -> float:
        """A bound on how far any sphere centre has moved since the pairs were made:
        |Δp| + ‖R − R₀‖_F·max|c| (the Frobenius norm bounds the spectral one)."""
        (x0, y0, z0), (a0, a1, a2, a3, a4, a5, a6, a7, a8) = self._pairs_at
        x, y, z = position
        b0, b1, b2, b3, b4, b5, b6, b7, b8 = rotation
        dp = math.sqrt((x - x0) ** 2 + (y - y0) ** 2 + (z - z0) ** 2)
        dr = math.sqrt(
            (b0 - a0) ** 2
            + (b1 - a1) ** 2
            + (b2 - a2) ** 2
            + (b3 - a3) ** 2
            + (b4 - a4) ** 2
            + (b5 - a5) ** 2
            + (b6 - a6) ** 2
            + (b7 - a7) ** 2
            + (b8 - a8) ** 2
        )
        return dp + dr * self._lever

    def _make_pairs(self, position: Sequence[float], rotation: Sequence[float]) -> None:
        """The mid phase: each sphere with the near boxes it is within PAIR_MARGIN of."""
        near = self._near
        assert near is not None
        r = np.array(rotation).reshape(3, 3)
        centers = np.asarray(position) + self.spheres.centers @ r.T
        _, sdf = _box_distances(centers, near)
        close = (sdf - self.spheres.radii[:, None] <= PAIR_MARGIN).tolist()
        self._pairs = [
            (i, self._centers[i], float(self.spheres.radii[i]), [b for b, yes in enumerate(row) if yes])
            for i, row in enumerate(close)
            if any(row)
        ]
        self._pairs_of, self._pairs_at = near, (tuple(position), tuple(rotation))

    def _touches(
        self, position: Sequence[float], rotation: Sequence[float]
    ) -> list[tuple[int, float, list[float], list[float], Surface]]:
        """The narrow phase, as sphere_depths but on the pairs alone, in plain floats."""
        near = self._near
        assert near is not None
        px, py, pz = position
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = rotation
        columns, origins, halves = near.rotation_columns, near.origin_rows, near.half_rows
        touches = []
        for i, (cx, cy, cz), radius, boxes in self._pairs:
            x = px + r0 * cx + r1 * cy + r2 * cz
            y = py + r3 * cx + r4 * cy + r5 * cz
            z = pz + r6 * cx + r7 * cy + r8 * cz
            best, best_box, best_local = math.inf, -1, [0.0, 0.0, 0.0]
            for b in boxes:  # the deepest box: the least signed distance, the first of equals
                (ox, oy, oz), (u, v, w), (hx, hy, hz) = origins[b], columns[b], halves[b]
                dx, dy, dz = x - ox, y - oy, z - oz
                lx = u[0] * dx + u[1] * dy + u[2] * dz  # Rᵀ·(x − o)
                ly = v[0] * dx + v[1] * dy + v[2] * dz
                lz = w[0] * dx + w[1] * dy + w[2] * dz
                qx, qy, qz = abs(lx) - hx, abs(ly) - hy, abs(lz) - hz
                # max(q, 0.0) and min(max(qx, qy, qz), 0.0) written as the builtins decide them
                # (the same value, signed zeros and NaN included) at a fraction of their calls
                ex, ey, ez = 0.0 if 0.0 > qx else qx, 0.0 if 0.0 > qy else qy, 0.0 if 0.0 > qz else qz
                most = qy if qy > qx else qx
                most = qz if qz > most else most
                sdf = math.sqrt(ex * ex + ey * ey + ez * ez) + (0.0 if 0.0 < most else most)
                if sdf < best:
                    best, best_box, best_local = sdf, b, [lx, ly, lz]
            if radius - best > 0.0:
                previous = self._normals.get(i)
                touches.append(_touch(i, radius, best_local, best_box, near, [x, y, z], previous))
        return touches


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
