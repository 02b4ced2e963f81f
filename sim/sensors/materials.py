"""Surface materials as the infrared sensors see them.

A surface returns the emitter's light to the co-located phototransistor in two
parts (a Phong-like model of a retro-reflecting sensor):

    ρ(θ) = diffuse · cos θ + specular · max(cos 2θ, 0) ** shininess

θ is the angle between the beam and the surface normal. The diffuse part is
Lambertian; the specular lobe points back at the sensor only when the beam
meets the surface square on (the mirror direction makes 2θ with the beam), so
polished metals and glazes lose most of their return when tilted. ρ(0) is the
reflectance the sensor sees at normal incidence.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Material:
    name: str
    diffuse: float  # Lambertian reflectance at the IR wavelength (~900 nm)
    specular: float  # peak of the mirror lobe, at normal incidence
    shininess: float  # lobe exponent: larger is a sharper, more mirror-like lobe
    looks_like: str

    def reflectance(self, cos_theta: np.ndarray | float) -> np.ndarray:
        """ρ at the given cosines of incidence (cos θ ≤ 0 returns nothing)."""
        c = np.clip(cos_theta, 0.0, 1.0)
        lobe = np.maximum(2.0 * c * c - 1.0, 0.0) ** self.shininess
        return self.diffuse * c + self.specular * lobe


# The first is the contour block's material: the calibration in force before any Surface(...).
MATERIALS: dict[str, Material] = {
    m.name: m
    for m in (
        Material("aluminium", 0.45, 0.25, 4.0, "milled aluminium, a soft sheen"),
        Material("steel", 0.12, 0.40, 12.0, "ground steel, mirror-like"),
        Material("wood", 0.28, 0.03, 2.0, "planed beech, matt"),
        Material("black_plastic", 0.05, 0.04, 30.0, "black ABS, dark with a faint gloss"),
        Material("white_ceramic", 0.78, 0.12, 40.0, "glazed white tile"),
        Material("grey_paint", 0.16, 0.02, 2.0, "the painted robot and table: what an unnamed body is"),
    )
}

DEFAULT_MATERIAL = "grey_paint"  # what a body without a registered material reflects like


def material(name: str | None) -> Material:
    """The material by name; None is an unnamed surface (DEFAULT_MATERIAL)."""
    if name is None:
        return MATERIALS[DEFAULT_MATERIAL]
    try:
        return MATERIALS[name]
    except KeyError:
        known = ", ".join(MATERIALS)
        raise ValueError(f"unknown surface material {name!r}; known: {known}") from None
