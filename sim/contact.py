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

from dataclasses import dataclass

import numpy as np

CONTACT_STIFFNESS = 2000.0  # N/m: sensor + contact compliance, 2 N/mm
# Damping time constant c/k = 1 ms, one tick: it takes the edge off an impact without
# adding a force the damping controller would notice (0.02 N at 10 mm/s).
CONTACT_DAMPING = 2.0  # N·s/m
FRICTION_MU = 0.2
FRICTION_SMOOTHING = 1e-3  # m/s: below this sliding speed friction fades in linearly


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


NO_CONTACT_POINTS = 0


class Obstacles:
    """The cell's boxes as arrays, for vectorised sphere–box depths."""

    def __init__(self, boxes: list[Box]) -> None:
        self.boxes = boxes
        self.rotations = np.array([b.pose[:3, :3] for b in boxes])  # (B, 3, 3)
        self.origins = np.array([b.pose[:3, 3] for b in boxes])  # (B, 3)
        self.half = np.array([b.half_extents for b in boxes])  # (B, 3)
        bounds = [b.aabb() for b in boxes]
        self.lo = np.array([lo for lo, _ in bounds])
        self.hi = np.array([hi for _, hi in bounds])
        self.top = float(self.hi[:, 2].max())

    def near(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Indices of boxes whose bounds overlap [lo, hi]."""
        return np.flatnonzero(np.all(self.lo <= hi, axis=1) & np.all(self.hi >= lo, axis=1))


def sphere_depths(
    centers: np.ndarray, radii: np.ndarray, obstacles: Obstacles, which: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each sphere, against the union of the boxes `which`: (depth (S,), outward
    normal of the surface (S, 3), signed distance of the centre to it (S,))."""
    rot, half = obstacles.rotations[which], obstacles.half[which]
    local = np.einsum("sbi,bij->sbj", centers[:, None, :] - obstacles.origins[which][None], rot)
    q = np.abs(local) - half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=2)
    inside = np.minimum(q.max(axis=2), 0.0)
    sdf = outside + inside  # (S, B)
    best = np.argmin(sdf, axis=1)
    s = np.arange(len(centers))
    l_best, q_best, sdf_best = local[s, best], q[s, best], sdf[s, best]
    # Outward normal in the box frame: from the nearest surface point if outside, else the
    # face of least depth.
    closest = np.clip(l_best, -half[best], half[best])
    n_out = l_best - closest
    face = np.argmax(q_best, axis=1)
    n_in = np.zeros_like(l_best)
    n_in[s, face] = np.sign(l_best[s, face])
    out = outside[s, best] > 1e-12
    n_local = np.where(out[:, None], n_out / np.maximum(outside[s, best], 1e-12)[:, None], n_in)
    normals = np.einsum("sij,sj->si", rot[best], n_local)
    return radii - sdf_best, normals, sdf_best


class ContactElement:
    """Spring, damper and smoothed Coulomb friction between the tool spheres and the cell."""

    def __init__(self, obstacles: Obstacles, spheres: Spheres) -> None:
        self.obstacles = obstacles
        self.set_spheres(spheres)

    def set_spheres(self, spheres: Spheres) -> None:
        self.spheres = spheres
        self._reach = float(np.max(np.linalg.norm(spheres.centers, axis=1) + spheres.radii))

    def wrench(
        self, position: np.ndarray, rotation: np.ndarray, com: np.ndarray, velocity: np.ndarray, omega: np.ndarray
    ) -> ContactResult | None:
        """The contact wrench on the tool, or None when nothing touches.

        position, rotation: the tool link frame in the world; com, velocity, omega: a point
        of the link and its velocity, and the link's angular velocity (world)."""
        if position[2] - self._reach > self.obstacles.top:
            return None
        centers = position + self.spheres.centers @ rotation.T
        radii = self.spheres.radii
        which = self.obstacles.near((centers - radii[:, None]).min(axis=0), (centers + radii[:, None]).max(axis=0))
        if len(which) == 0:
            return None
        depth, normals, sdf = sphere_depths(centers, radii, self.obstacles, which)
        touching = depth > 0.0
        if not np.any(touching):
            return None
        depth, n, c = depth[touching], normals[touching], centers[touching]
        points = c - sdf[touching][:, None] * n  # on the box surface
        v = velocity + np.cross(omega, points - com)
        vn = np.einsum("si,si->s", v, n)
        f_normal = np.maximum(CONTACT_STIFFNESS * depth - CONTACT_DAMPING * vn, 0.0)
        v_t = v - vn[:, None] * n
        speed = np.sqrt(np.einsum("si,si->s", v_t, v_t) + FRICTION_SMOOTHING**2)
        forces = f_normal[:, None] * n - (FRICTION_MU * f_normal / speed)[:, None] * v_t
        torque = np.cross(points - position, forces).sum(axis=0)
        return ContactResult(forces.sum(axis=0), torque, position.copy(), int(touching.sum()))


def peg_spheres(tip_z: float, radius: float, shaft_from: float) -> Spheres:
    """A round-ended peg along +z of the tool frame: the end sphere, then the shaft from
    10 mm behind the tip back to `shaft_from`, every 2.5 mm (so that pressing on the end
    up to ~5 mm deep touches with the end alone)."""
    shaft = np.arange(tip_z - radius - 0.010, shaft_from - 1e-9, -0.0025)
    zs = np.concatenate([[tip_z - radius], shaft])
    return _on_axis(zs, np.full(len(zs), radius))


def sharp_peg_spheres(tip_z: float, radius: float, cone: float, shaft_from: float) -> Spheres:
    """A peg ending in a cone of length `cone`: a small sphere at the apex, spheres
    inscribed in the cone further back, then the shaft."""
    sin_half = radius / np.hypot(radius, cone)
    s = np.array([0.0003, 0.008, 0.013])  # distances from the apex along the axis
    r_cone = np.maximum(s * sin_half, 1e-4)
    shaft = np.arange(tip_z - cone - 0.0025, shaft_from - 1e-9, -0.0025)
    zs = np.concatenate([tip_z - s, shaft])
    return _on_axis(zs, np.concatenate([r_cone, np.full(len(shaft), radius)]))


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
