"""Surface materials: how the infrared sensors see them and how the peg meets them.

Optical. A surface returns the emitter's light to the co-located phototransistor in two
parts (a Phong-like model of a retro-reflecting sensor):

    ρ(θ) = diffuse · cos θ + specular · max(cos 2θ, 0) ** shininess

θ is the angle between the beam and the surface normal. The diffuse part is
Lambertian; the specular lobe points back at the sensor only when the beam
meets the surface square on (the mirror direction makes 2θ with the beam), so
polished metals and glazes lose most of their return when tilted. ρ(0) is the
reflectance the sensor sees at normal incidence.

Mechanical. The contact of the steel peg's round end (r = 5 mm) on the surface, as the
contact element's spring, damper and Coulomb friction (sim/contact.py's Surface): the
stiffness is the tangent dF/dδ of the contact law at a WORKING_FORCE of 5 N, for solids
Hertz's sphere on a half-space from the two materials' E and ν, for the pads the figures
of docs/workcell.md; the damper is the material's loss factor η at LOSS_FREQUENCY
(c = η·k/ω: a Kelvin–Voigt element with that loss at that frequency); μ is the dry
sliding friction against steel. The robot's own compliance (wrist sensor, servo) is not
here: the contact element puts it in series.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.contact import Surface

WORKING_FORCE = 5.0  # N: the press the stiffness is linearised at (the paper's fzd)
PEG_TIP_RADIUS = 0.005  # m: the peg's round end (sim/data/lab_cell.toml, tool "peg")
PEG_YOUNGS, PEG_POISSON = 200e9, 0.29  # the peg's steel
LOSS_FREQUENCY = 2.0 * math.pi * 10.0  # rad/s: the force loop's band (the 28 ms ALTER's Nyquist is 18 Hz)


def hertz_stiffness(youngs: float, poisson: float, force: float = WORKING_FORCE) -> float:
    """N/m: dF/dδ of the steel peg's round end pressed with `force` on a flat of an elastic
    material (Hertz: F = 4/3·E*·√R·δ^1.5, so k = (6·F·R·E*²)^⅓, with
    1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂ over the peg and the surface)."""
    e_star = 1.0 / ((1.0 - PEG_POISSON**2) / PEG_YOUNGS + (1.0 - poisson**2) / youngs)
    return (6.0 * force * PEG_TIP_RADIUS * e_star**2) ** (1.0 / 3.0)


def layer_stiffness(modulus: float, thickness: float, force: float = WORKING_FORCE) -> float:
    """N/m: dF/dδ of the peg's round end pressed with `force` into a soft layer on a rigid
    base, as a Winkler foundation (each point of the layer a column of its own, pressure
    p = E·w/t): F = π·R·E·δ²/t, so k = 2·√(π·R·E·F/t). A foam's cells crush locally and
    spread little load sideways, which is what the Winkler model assumes."""
    return 2.0 * math.sqrt(math.pi * PEG_TIP_RADIUS * modulus * force / thickness)


def shore_a_modulus(hardness: float) -> float:
    """Pa: Young's modulus of a rubber from its Shore A hardness, by Gent's relation
    (Gent 1958): E = 0.0981·(56 + 7.62336·S) / (0.137505·(254 − 2.54·S)) MPa."""
    return 0.0981 * (56.0 + 7.62336 * hardness) / (0.137505 * (254.0 - 2.54 * hardness)) * 1e6


def foam_modulus(solid_modulus: float, density: float, solid_density: float) -> float:
    """Pa: Young's modulus of a foam from its solid's, E*/Eₛ = (ρ*/ρₛ)² (Gibson and Ashby,
    Cellular Solids, the bending of the cell edges)."""
    return solid_modulus * (density / solid_density) ** 2


def loss_damping(loss_factor: float, stiffness: float) -> float:
    """N·s/m: the damper that gives a spring of `stiffness` the loss factor η at LOSS_FREQUENCY."""
    return loss_factor * stiffness / LOSS_FREQUENCY


@dataclass(frozen=True)
class Material:
    name: str
    diffuse: float  # Lambertian reflectance at the IR wavelength (~900 nm)
    specular: float  # peak of the mirror lobe, at normal incidence
    shininess: float  # lobe exponent: larger is a sharper, more mirror-like lobe
    looks_like: str
    stiffness: float  # N/m: the contact's own spring against the peg, at WORKING_FORCE
    damping: float  # N·s/m
    friction: float  # μ, dry sliding against the steel peg
    colour: tuple[float, float, float]  # red, green, blue in the pictures

    def reflectance(self, cos_theta: np.ndarray | float) -> np.ndarray:
        """ρ at the given cosines of incidence (cos θ ≤ 0 returns nothing)."""
        c = np.clip(cos_theta, 0.0, 1.0)
        lobe = np.maximum(2.0 * c * c - 1.0, 0.0) ** self.shininess
        return self.diffuse * c + self.specular * lobe

    def surface(self) -> Surface:
        """What the contact element meets on a box of this material."""
        return Surface(self.stiffness, self.damping, self.friction)


def _solid(
    name: str, optical: tuple, youngs: float, poisson: float, loss: float, friction: float
) -> Material:
    """An elastic solid: Hertz's stiffness from its E and ν."""
    return _pad(name, optical, hertz_stiffness(youngs, poisson), loss, friction)


def _pad(name: str, optical: tuple, k: float, loss: float, friction: float) -> Material:
    """optical: diffuse, specular, shininess, looks_like, colour."""
    diffuse, specular, shininess, looks_like, colour = optical
    return Material(
        name, diffuse, specular, shininess, looks_like, k, loss_damping(loss, k), friction, colour
    )


PAD_THICKNESS = 0.010  # m: the rubber and foam samples (80 × 80 × 10 mm, like the others)
RUBBER_SHORE_A = 60.0  # a neoprene pad
FOAM_DENSITY, POLYETHYLENE_DENSITY, POLYETHYLENE_YOUNGS = 33.0, 920.0, 0.2e9  # kg/m³, kg/m³, Pa
RUBBER_STIFFNESS = hertz_stiffness(shore_a_modulus(RUBBER_SHORE_A), 0.5)  # 10 mm: ≫ the 1.6 mm contact radius
FOAM_STIFFNESS = layer_stiffness(
    foam_modulus(POLYETHYLENE_YOUNGS, FOAM_DENSITY, POLYETHYLENE_DENSITY), PAD_THICKNESS
)

# The sources of each figure are in docs/workcell.md. The first is the contour block's
# material: the IR calibration in force before any Surface(...). Each: diffuse, specular,
# shininess, what it looks like, colour; then E (Pa), ν (or the pad's stiffness, N/m),
# the loss factor η and μ.
MATERIALS: dict[str, Material] = {
    m.name: m
    for m in (
        _solid(
            "aluminium",
            (0.45, 0.25, 4.0, "milled aluminium, a soft sheen", (0.78, 0.80, 0.83)),
            68.9e9,
            0.33,
            1e-4,
            0.47,
        ),
        _solid(
            "steel",
            (0.12, 0.40, 12.0, "ground steel, mirror-like", (0.48, 0.50, 0.54)),
            200e9,
            0.29,
            1e-4,
            0.42,
        ),
        _solid("wood", (0.28, 0.03, 2.0, "planed beech, matt", (0.62, 0.45, 0.28)), 1.4e9, 0.35, 0.01, 0.4),
        _solid(
            "black_plastic",
            (0.05, 0.04, 30.0, "black ABS, dark with a faint gloss", (0.06, 0.06, 0.07)),
            2.3e9,
            0.35,
            0.02,
            0.35,
        ),
        _solid(
            "white_ceramic",
            (0.78, 0.12, 40.0, "glazed white tile", (0.96, 0.96, 0.94)),
            70e9,
            0.22,
            1e-3,
            0.3,
        ),
        _solid(
            "grey_paint",
            (0.16, 0.02, 2.0, "the painted robot and table: what an unnamed body is", (0.55, 0.56, 0.58)),
            200e9,
            0.29,
            1e-4,
            0.42,
        ),
        _pad(
            "rubber_pad",
            (0.09, 0.02, 2.0, "dark grey neoprene, Shore A 60, matt", (0.22, 0.22, 0.23)),
            RUBBER_STIFFNESS,
            0.1,
            0.8,
        ),
        _pad(
            "foam_pad",
            (0.22, 0.01, 2.0, "grey closed-cell polyethylene foam, 33 kg/m³", (0.45, 0.50, 0.55)),
            FOAM_STIFFNESS,
            0.1,
            0.3,
        ),
    )
}

DEFAULT_MATERIAL = "grey_paint"  # what a body without a registered material reflects like


def material(name: str | None, materials: dict[str, Material] | None = None) -> Material:
    """The material by name (of `materials`, else MATERIALS); None is an unnamed surface
    (DEFAULT_MATERIAL)."""
    table = MATERIALS if materials is None else materials
    if name is None:
        return table.get(DEFAULT_MATERIAL, MATERIALS[DEFAULT_MATERIAL])
    try:
        return table[name]
    except KeyError:
        known = ", ".join(table)
        raise ValueError(f"unknown surface material {name!r}; known: {known}") from None
