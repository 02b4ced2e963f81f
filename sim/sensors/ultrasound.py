"""The ultrasonic range finder at the gripper's base (paper section 2.2).

An electrostatic Polaroid transducer: it sends a pulse along its +Z and times
the first echo. The same membrane emits and receives, so the receiver is
blanked while it rings: echoes from nearer than DEAD_ZONE are not heard (an
object there masks the part of the beam it covers), and echoes from beyond
MAX_RANGE come too late. The beam is cast as the axis and a narrow ring of
rays; the nearest heard echo wins. A smooth surface tilted more than
MAX_INCIDENCE from a ray sends that ray's pulse away (no echo from it).
"""

from __future__ import annotations

import numpy as np

from sim.sensors.infrared import RayBundle, RayCone, RayHits, cone_directions

DEAD_ZONE = 0.30  # m
MAX_RANGE = 1.80  # m
BEAM_HALF_ANGLE = np.radians(5.0)  # the ring of rays around the axis
RING_RAYS = 4
MAX_INCIDENCE = np.radians(45.0)
COS_MAX_INCIDENCE = float(np.cos(MAX_INCIDENCE))
NOISE = 0.001  # m rms (air turbulence, echo-detection jitter)
RESOLUTION = 0.001  # m: the range counter's step


class Ultrasound:
    """The gripper's ultrasonic sensor: a range in m, or None for no echo (dead zone, beyond range)."""

    dead_zone = DEAD_ZONE
    max_range = MAX_RANGE

    def __init__(self, rng: np.random.Generator, *, noise: bool = True, ring_rays: int = RING_RAYS) -> None:
        """ring_rays: rays around the axis for the beam's width (0: the axis alone)."""
        self._rng = rng
        self._noise = NOISE if noise else 0.0
        directions = cone_directions(ring_rays, BEAM_HALF_ANGLE)
        self._cone = RayCone(directions, np.full(len(directions), MAX_RANGE))

    def mount(self, frame: np.ndarray) -> RayBundle:
        """The beam at a fixed frame (4×4) of a carrier, for sample_hits()."""
        return self._cone.mount(frame)

    def echo(self, client_id: int, pose_world: np.ndarray) -> float | None:
        """The noise-free distance of the nearest heard echo, m, or None."""
        return self.echo_of(self._cone.cast(client_id, pose_world))

    @staticmethod
    def echo_of(hits: RayHits) -> float | None:
        """echo() of the beam's rays already cast."""
        if max(hits.body) < 0:
            return None
        # a ray that met nothing has cos_incidence 0: never heard
        # (plain floats: on five rays they are faster than numpy)
        rays = zip(hits.distance.ravel().tolist(), hits.cos_incidence.ravel().tolist(), strict=True)
        heard = [d for d, c in rays if d >= DEAD_ZONE and c >= COS_MAX_INCIDENCE]
        return min(heard) if heard else None

    def sample(self, client_id: int, pose_world: np.ndarray) -> float | None:
        """One ranging: m, to the counter's resolution, or None (no echo, or in the dead zone)."""
        return self.sample_hits(self._cone.cast(client_id, pose_world))

    def sample_hits(self, hits: RayHits) -> float | None:
        """sample() of the beam's rays already cast (by a RayBundle of mount(), say)."""
        noise = self._rng.standard_normal() * self._noise  # drawn every sample: streams stay aligned
        r = self.echo_of(hits)
        if r is None:
            return None
        measured = round((r + noise) / RESOLUTION) * RESOLUTION
        return measured if DEAD_ZONE <= measured <= MAX_RANGE else None
