"""The workcell file: the cell's table, objects, materials and tools, read from TOML.

load_workcell(path) reads and checks a file (format in docs/workcell.md) and returns a
Workcell; sim/cell.py builds it in pybullet and SimCell takes it (or a path) as `cell=`.
DEFAULT_CELL is the lab cell of docs/workcell.md, shipped as package data. A bad file raises
WorkcellError naming FILE:LINE:COL and the field, before anything is built: a syntax error,
a figure beyond the bounds from physics below (docs/workcell.md, "Bounds"), a solid where the
arm stands at READY, one solid twice, an object no tool reaches.

What a file leaves out comes from the defaults: no [table] is the default cell's table,
no [tools] its tools, and the library of sim/sensors/materials.py holds every material a
file does not define ([materials.NAME] defines one, or changes some figures of one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from sim.kinematics import ArmModel
from sim.puma560 import FINGER_TIP, GRIPPER_LOAD_MASS, MODEL, SENSOR_MASS
from sim.sensors.materials import (
    MATERIALS,
    PEG_POISSON,
    PEG_TIP_RADIUS,
    PEG_YOUNGS,
    WORKING_FORCE,
    Material,
    hertz_stiffness,
    loss_damping,
)
from sim.toml_file import FieldReader, TomlFileError, read_toml, shown

DEFAULT_CELL = Path(__file__).resolve().parent / "data" / "lab_cell.toml"

# Bounds from physics (docs/workcell.md, "Bounds"): what a cell of this arm can hold.
FLOOR_CENTER, FLOOR_SIDE = (0.5, 0.0), 4.0  # m: the cell's floor (sim/cell.py), everything stands on it
CELL_HEIGHT = 3.0  # m: a lab's ceiling; the arm reaches 1.6 m up at READY
MIN_SIZE = 1e-4  # m: a sheet of paper; thinner, a box is no solid for the contact element
MAX_TOOL_LENGTH = 1.0  # m: longer than the arm's own reach (0.86 m: a2 + d4 of the DH table)
PAYLOAD = 2.5  # kg: the PUMA 560's rated payload (Unimation, PUMA Mark II 500 series specification)
MAX_TOOL_MASS = PAYLOAD - SENSOR_MASS - GRIPPER_LOAD_MASS  # what the wrist carries besides sensor and gripper
MAX_YOUNGS = 1.2e12  # Pa: diamond's, the stiffest bulk solid
# N/m: the steel peg's round end on a rigid flat at the working force (Hertz with E2 = ∞): no
# surface is stiffer under it
MAX_STIFFNESS = (6.0 * WORKING_FORCE * PEG_TIP_RADIUS * (PEG_YOUNGS / (1.0 - PEG_POISSON**2)) ** 2) ** (1 / 3)
MAX_FRICTION = 10.0  # in air no dry pair reaches it: rubber on clean glass about 3 (Roberts), metals 1.5
MAX_LOSS_FACTOR = 10.0  # the most lossy elastomers reach about 2 at their glass transition
MAX_DAMPING = loss_damping(MAX_LOSS_FACTOR, MAX_STIFFNESS)  # N·s/m: the lossiest on the stiffest
SHAPES = ("box", "profile")
TOOL_SHAPES = ("round", "cone", "none")
HELD_TOOL = "peg"  # what the gripper holds at the start (docs/contract.md, The workcell)


class WorkcellError(TomlFileError):
    """A bad workcell file: where (line and column of the field, 1-based) and what."""


@dataclass(frozen=True)
class Table:
    center: tuple[float, float]  # x, y of the top's centre
    size: tuple[float, float, float]  # x, y, thickness
    top: float  # height of the top
    leg: float  # side of the square legs
    material: str


@dataclass(frozen=True)
class Hole:
    name: str  # the frame at the hole's axis on the top face, +Z out of it
    offset: tuple[float, float]  # of the axis from the box's centre, in its frame
    side: float  # of the square hole


@dataclass(frozen=True)
class Obj:
    """An object on (or above) the table: a box, or a block with a profiled top."""

    name: str
    shape: str  # "box" | "profile"
    material: str
    position: tuple[float, float]  # x, y of its frame in the world
    bottom: float | None  # z of its underside; None: on the table top
    yaw: float  # deg, about the world's z
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)  # box: x, y, z
    hole: Hole | None = None  # box
    width: float = 0.0  # profile: across the profile (x)
    base: float = 0.0  # profile: thickness under the frame's origin
    profile: tuple[float, ...] = ()  # profile: breakpoints along +Y, m
    slopes: tuple[float, ...] = ()  # profile: each segment's slope, deg

    def heights(self) -> list[float]:
        """The profile's height above the frame's origin at each breakpoint."""
        z = [0.0]
        for (ya, yb), slope in zip(
            zip(self.profile, self.profile[1:], strict=False), self.slopes, strict=False
        ):
            z.append(z[-1] + (yb - ya) * float(np.tan(np.radians(slope))))
        return z

    def height_at(self, y: float) -> float:
        """The profile's height above the frame's origin at y along its +Y (the ends' beyond it)."""
        ys, zs = self.profile, self.heights()
        for ya, yb, za, slope in zip(ys, ys[1:], zs, self.slopes, strict=False):
            if y < yb:
                return za + max(y - ya, 0.0) * float(np.tan(np.radians(slope)))
        return zs[-1]


@dataclass(frozen=True)
class Tool:
    """A tool of the changer, in the flange frame (m, kg)."""

    name: str
    shape: str  # "round" | "cone" | "none"
    radius: float = 0.0
    top: float = 0.0  # the held end
    tip: float = 0.0  # the working end: PegTip (for "none", the gripper's ToolRef)
    cone: float = 0.0  # length of the point ("cone")
    mass: float = 0.0
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Workcell:
    path: str
    table: Table
    objects: tuple[Obj, ...]
    materials: dict[str, Material]  # the library with the file's own
    tools: dict[str, Tool]
    ir_calibration: str  # the material whose IR curve is in force at the start

    def material_names(self) -> list[str]:
        """The IR calibration's first, then the rest in the library's order and the file's."""
        return [self.ir_calibration] + [m for m in self.materials if m != self.ir_calibration]


# ---------------------------------------------------------------- reading


def load_workcell(path: str | Path, arm: ArmModel | None = None) -> Workcell:
    """Read and check the workcell file at `path` (WorkcellError if it is bad). The start pose
    and the reach are checked against `arm` (a robot file's; the simulated PUMA 560 if None)."""
    text, data = read_toml(path, "a workcell file", WorkcellError)
    reader = _Reader(str(path), text, MODEL if arm is None else arm)
    defaults = None if Path(path).resolve() == DEFAULT_CELL else default_workcell()
    return reader.workcell(data, defaults)


_DEFAULT: list[Workcell] = []


def default_workcell() -> Workcell:
    """The lab cell (DEFAULT_CELL), read once."""
    if not _DEFAULT:
        _DEFAULT.append(load_workcell(DEFAULT_CELL))
    return _DEFAULT[0]


class _Reader(FieldReader):
    """Checks the parsed tables field by field; an error names the field's line."""

    error = WorkcellError

    def __init__(self, path: str, text: str, arm: ArmModel) -> None:
        super().__init__(path, text)
        self.arm = arm  # whose READY pose and reach the cell is checked against

    # ------------------------------------------------------------ values
    def number(
        self,
        value: Any,
        where: tuple,
        low: float | None = None,
        positive: bool = False,
        high: tuple[float, str] | None = None,
    ) -> float:
        """A finite number, > 0 if positive, >= low, and <= high[0] (high[1] says why)."""
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            self.fail(where, f"expected a number, found {shown(value)}")
        if positive and value <= 0:
            self.fail(where, f"must be greater than 0, found {value}")
        if low is not None and value < low:
            self.fail(where, f"must be at least {low}, found {value}")
        if high is not None and value > high[0]:
            self.fail(where, f"must be at most {high[0]:.4g} ({high[1]}), found {shown(value)}")
        return float(value)

    def numbers(
        self,
        value: Any,
        where: tuple,
        counts: tuple[int, ...],
        positive: bool = False,
        low: float | None = None,
        high: tuple[float, str] | None = None,
    ) -> tuple:
        if not isinstance(value, list) or len(value) not in counts:
            wanted = " or ".join(str(c) for c in counts)
            self.fail(where, f"expected a list of {wanted} numbers, found {shown(value)}")
        return tuple(
            self.number(v, (*where, i), low=low, positive=positive, high=high) for i, v in enumerate(value)
        )

    def size(self, value: Any, where: tuple, count: int = 3) -> tuple:
        """Lengths of a solid: from MIN_SIZE to the floor's side."""
        sizes = self.numbers(value, where, (count,), high=(FLOOR_SIDE, "the cell's floor"))
        for i, v in enumerate(sizes):
            if v < MIN_SIZE:
                self.fail((*where, i), f"must be at least {MIN_SIZE} m (a sheet of paper), found {v}")
        return sizes

    def length(self, value: Any, where: tuple) -> float:
        """One length of a solid (as size)."""
        v = self.number(value, where, positive=True, high=(FLOOR_SIDE, "the cell's floor"))
        if v < MIN_SIZE:
            self.fail(where, f"must be at least {MIN_SIZE} m (a sheet of paper), found {v}")
        return v

    def on_floor(self, position: tuple, where: tuple) -> None:
        """x, y on the cell's floor; a z (an underside) between the floor and the ceiling."""
        for axis, centre in zip(position[:2], FLOOR_CENTER, strict=True):
            if abs(axis - centre) > FLOOR_SIDE / 2:
                self.fail(where, f"{shown(list(position))} is off the cell's {FLOOR_SIDE:g} m floor")
        if len(position) == 3 and not 0.0 <= position[2] <= CELL_HEIGHT:
            self.fail(
                where, f"the underside must be from the floor (0) to {CELL_HEIGHT} m, found {position[2]}"
            )

    def text(self, value: Any, where: tuple) -> str:
        if not isinstance(value, str) or not value:
            self.fail(where, f"expected a name in quotes, found {shown(value)}")
        return value

    def choice(self, value: Any, where: tuple, options: tuple[str, ...]) -> str:
        if value not in options:
            self.fail(where, f"expected one of {', '.join(map(repr, options))}, found {shown(value)}")
        return value

    # ------------------------------------------------------------ sections
    def workcell(self, data: dict, defaults: Workcell | None) -> Workcell:
        self.table_of(data, (), ("ir_calibration", "table", "objects", "materials", "tools"))
        materials = self.materials(data.get("materials", {}), defaults)
        if "table" in data:
            table = self.table(data["table"], materials)
        elif defaults is not None:
            table = defaults.table
        else:
            self.fail((), "missing [table]")
        objects = self.objects(data.get("objects", []), materials)
        if "tools" in data:
            tools = self.tools(data["tools"])
        elif defaults is not None:
            tools = defaults.tools
        else:
            self.fail((), "missing [tools]")
        self.clear_of_the_arm(table, objects, tools[HELD_TOOL])
        self.within_reach(table, objects, tools)
        first = objects[0].material if objects else table.material
        calibration = data.get("ir_calibration", first)
        self.known_material(calibration, ("ir_calibration",), materials)
        return Workcell(self.path, table, tuple(objects), materials, tools, calibration)

    def clear_of_the_arm(self, table: Table, objects: list[Obj], tool: Tool) -> None:
        """No solid where the arm is at READY (where every run starts), the base's pedestal
        included, and no object twice (the same solid at the same place)."""
        arm = _ready_arm_points(tool, self.arm)
        pedestal = arm[:, 2] <= self.arm.frames(self.arm.ready)[1][2, 3]
        solids: list[tuple[tuple, Solid]] = [(("table",), b) for b in _table_solids(table)]
        solids += [(("objects", i, "position"), _object_solid(o, table.top)) for i, o in enumerate(objects)]
        for where, (centre, half, yaw) in solids:
            if centre[2] + half[2] > CELL_HEIGHT:
                top = centre[2] + half[2]
                self.fail(where, f"its top is {top:.3g} m up, above a lab's {CELL_HEIGHT:g} m ceiling")
            inside = _inside(arm, centre, half, yaw)
            if inside[pedestal].any():
                self.fail(where, "encloses the robot's base (its pedestal, from the floor to the shoulder)")
            if inside.any():
                x, y, z = arm[np.argmax(inside)]
                self.fail(
                    where,
                    f"is where the arm is at READY, its pose at the start (at {x:.3f}, {y:.3f}, {z:.3f} m)",
                )
        seen: dict[tuple, int] = {}  # (one pass: 1,000 objects compared pairwise took 28 s)
        for i, o in enumerate(objects):
            j = seen.setdefault(_solid_key(o, table.top), i)
            if j != i:
                self.fail(("objects", i, "position"), f"the same solid at the same place as objects[{j}]")

    def within_reach(self, table: Table, objects: list[Obj], tools: dict[str, Tool]) -> None:
        """Every object's frame (on its top face) is one a tool of the changer can touch
        pointing straight down, within the joints' limits: an object out of reach is said
        here, not by the first motion to it at run time."""
        tips = sorted({tool.tip if tool.shape != "none" else FINGER_TIP for tool in tools.values()})
        for i, o in enumerate(objects):
            bottom = table.top if o.bottom is None else o.bottom
            top = bottom + (o.size[2] if o.shape == "box" else o.base)
            point = np.array([*o.position, top])
            if not any(_reaches_down(point, o.yaw, tip, self.arm) for tip in tips):
                x, y, z = point
                self.fail(
                    ("objects", i, "position"),
                    f"out of the arm's reach: no tool reaches its frame (at {x:.3f}, {y:.3f}, {z:.3f} m, "
                    f"{math.hypot(x, y):.3f} m from the base's axis) pointing down",
                )

    def known_material(self, name: Any, where: tuple, materials: dict[str, Material]) -> str:
        name = self.text(name, where)
        if name not in materials:
            self.fail(where, f"unknown material {shown(name)}; known: {', '.join(materials)}")
        return name

    def materials(self, data: Any, defaults: Workcell | None) -> dict[str, Material]:
        table = dict(MATERIALS if defaults is None else defaults.materials)
        if not isinstance(data, dict):
            self.fail(("materials",), "expected tables [materials.NAME]")
        for name, entry in data.items():
            table[name] = self.material(name, entry, table.get(name))
        return table

    def material(self, name: str, data: Any, base: Material | None) -> Material:
        where = ("materials", name)
        known: tuple[str, ...] = ("diffuse", "specular", "shininess", "looks_like", "colour", "stiffness")
        known += ("youngs_modulus",)
        known += ("poisson_ratio", "damping", "loss_factor", "friction")
        self.table_of(data, where, known)
        values: dict[str, Any] = {} if base is None else {f.name: getattr(base, f.name) for f in fields(base)}
        values["name"] = name
        for key in ("diffuse", "specular"):  # reflectances: no surface gives back more than it gets
            if key in data:
                values[key] = self.number(data[key], (*where, key), low=0.0, high=(1.0, "a reflectance"))
        if "friction" in data:
            why = (MAX_FRICTION, "beyond any dry friction in air")
            values["friction"] = self.number(data["friction"], (*where, "friction"), low=0.0, high=why)
        if "shininess" in data:
            values["shininess"] = self.number(data["shininess"], (*where, "shininess"), positive=True)
        if "looks_like" in data:
            values["looks_like"] = self.text(data["looks_like"], (*where, "looks_like"))
        if "colour" in data:
            rgb = self.numbers(data["colour"], (*where, "colour"), (3,))
            if not all(0.0 <= c <= 1.0 for c in rgb):
                self.fail((*where, "colour"), "each of red, green, blue must be between 0 and 1")
            values["colour"] = rgb
        if "stiffness" in data and "youngs_modulus" in data:
            self.fail((*where, "youngs_modulus"), "give stiffness or youngs_modulus, not both")
        if "stiffness" in data:
            rigid = (MAX_STIFFNESS, "N/m: the steel peg on a rigid flat at 5 N")
            values["stiffness"] = self.number(
                data["stiffness"], (*where, "stiffness"), positive=True, high=rigid
            )
        elif "youngs_modulus" in data:
            diamond = (MAX_YOUNGS, "Pa: diamond's, the stiffest solid")
            e = self.number(data["youngs_modulus"], (*where, "youngs_modulus"), positive=True, high=diamond)
            nu = self.number(self.need(data, "poisson_ratio", where), (*where, "poisson_ratio"), low=0.0)
            if nu > 0.5:
                self.fail((*where, "poisson_ratio"), f"must be at most 0.5, found {nu}")
            values["stiffness"] = hertz_stiffness(e, nu)
        if "damping" in data and "loss_factor" in data:
            self.fail((*where, "loss_factor"), "give damping or loss_factor, not both")
        if "damping" in data:
            lossiest = (MAX_DAMPING, "N·s/m: the most lossy material on the stiffest surface")
            values["damping"] = self.number(data["damping"], (*where, "damping"), low=0.0, high=lossiest)
        elif "loss_factor" in data:
            lossy = (MAX_LOSS_FACTOR, "the most lossy elastomers reach about 2")
            eta = self.number(data["loss_factor"], (*where, "loss_factor"), low=0.0, high=lossy)
            if "stiffness" not in values:
                self.fail((*where, "loss_factor"), "needs the material's stiffness (or youngs_modulus)")
            values["damping"] = loss_damping(eta, values["stiffness"])
        values.setdefault("looks_like", name)
        values.setdefault("colour", (0.55, 0.56, 0.58))
        for key in ("diffuse", "specular", "shininess", "stiffness", "damping", "friction"):
            if key not in values:
                self.fail(where, f"a new material needs '{key}'" + _alternative(key))
        return Material(**values)

    def table(self, data: Any, materials: dict[str, Material]) -> Table:
        where = ("table",)
        self.table_of(data, where, ("center", "size", "top", "leg", "material"))
        center = self.numbers(self.need(data, "center", where), (*where, "center"), (2,))
        self.on_floor(center, (*where, "center"))
        size = self.size(self.need(data, "size", where), (*where, "size"))
        ceiling = (CELL_HEIGHT, "a lab's ceiling")
        top = self.number(self.need(data, "top", where), (*where, "top"), positive=True, high=ceiling)
        leg = self.length(self.need(data, "leg", where), (*where, "leg"))
        if size[2] >= top:
            self.fail(
                (*where, "size"), f"the top ({size[2]} m thick) must be thinner than its height {top} m"
            )
        if 2 * leg > min(size[0], size[1]):
            self.fail((*where, "leg"), "the legs do not fit under the top")
        material = self.known_material(self.need(data, "material", where), (*where, "material"), materials)
        return Table(center, size, top, leg, material)

    def objects(self, data: Any, materials: dict[str, Material]) -> list[Obj]:
        if not isinstance(data, list):
            self.fail(("objects",), "expected [[objects]] tables")
        objects = [self.obj(entry, ("objects", i), materials) for i, entry in enumerate(data)]
        seen = {"table"}
        for i, o in enumerate(objects):
            for name in (o.name, o.hole.name if o.hole else None):
                if name is None:
                    continue
                if name in seen:
                    self.fail(("objects", i, "name"), f"a second object named {name!r}")
                seen.add(name)
        return objects

    def obj(self, data: Any, where: tuple, materials: dict[str, Material]) -> Obj:
        known = ("name", "shape", "material", "position", "yaw", "size", "hole", "width", "base")
        self.table_of(data, where, (*known, "profile", "slopes"))
        name = self.text(self.need(data, "name", where), (*where, "name"))
        shape = self.choice(self.need(data, "shape", where), (*where, "shape"), SHAPES)
        material = self.known_material(self.need(data, "material", where), (*where, "material"), materials)
        position = self.numbers(self.need(data, "position", where), (*where, "position"), (2, 3))
        self.on_floor(position, (*where, "position"))
        yaw = self.number(data.get("yaw", 0.0), (*where, "yaw"), low=-360.0, high=(360.0, "a whole turn"))
        bottom = position[2] if len(position) == 3 else None
        common: dict[str, Any] = {"name": name, "shape": shape, "material": material}
        common |= {"position": position[:2], "bottom": bottom, "yaw": yaw}
        if shape == "box":
            for key in ("width", "base", "profile", "slopes"):
                if key in data:
                    self.fail((*where, key), "a field of a profile, not of a box")
            size = self.size(self.need(data, "size", where), (*where, "size"))
            hole = self.hole(data["hole"], (*where, "hole"), size) if "hole" in data else None
            return Obj(**common, size=size, hole=hole)
        for key in ("size", "hole"):
            if key in data:
                self.fail((*where, key), "a field of a box, not of a profile")
        width = self.length(self.need(data, "width", where), (*where, "width"))
        base = self.length(self.need(data, "base", where), (*where, "base"))
        floor = (FLOOR_SIDE, "the cell's floor")
        profile = self.numbers(
            self.need(data, "profile", where), (*where, "profile"), tuple(range(2, 65)), low=0.0, high=floor
        )
        if profile[0] != 0.0 or any(b <= a for a, b in zip(profile, profile[1:], strict=False)):
            self.fail((*where, "profile"), "the breakpoints must start at 0 and increase")
        slopes = self.numbers(self.need(data, "slopes", where), (*where, "slopes"), (len(profile) - 1,))
        if any(abs(s) >= 80.0 for s in slopes):
            self.fail((*where, "slopes"), "each slope must be less than 80 degrees")
        o = Obj(**common, width=width, base=base, profile=profile, slopes=slopes)
        if min(o.heights()) < -1e-9:
            self.fail((*where, "slopes"), "the profile dips below its start (its frame's origin)")
        return o

    def hole(self, data: Any, where: tuple, size: tuple[float, float, float]) -> Hole:
        self.table_of(data, where, ("name", "offset", "side"))
        name = self.text(data.get("name", "hole"), (*where, "name"))
        offset = self.numbers(self.need(data, "offset", where), (*where, "offset"), (2,))
        side = self.length(self.need(data, "side", where), (*where, "side"))
        if any(abs(o) + side / 2 >= s / 2 for o, s in zip(offset, size[:2], strict=False)):
            self.fail(where, "the hole does not fit inside the box")
        return Hole(name, offset, side)

    def tools(self, data: Any) -> dict[str, Tool]:
        if not isinstance(data, dict):
            self.fail(("tools",), "expected tables [tools.NAME]")
        tools = {name: self.tool(name, entry, ("tools", name)) for name, entry in data.items()}
        if HELD_TOOL not in tools:
            self.fail(("tools",), f"no tool '{HELD_TOOL}': the gripper holds it at the start")
        return tools

    def tool(self, name: str, data: Any, where: tuple) -> Tool:
        self.table_of(data, where, ("shape", "radius", "top", "tip", "cone", "mass", "com"))
        shape = self.choice(self.need(data, "shape", where), (*where, "shape"), TOOL_SHAPES)
        payload = (MAX_TOOL_MASS, f"the arm's {PAYLOAD} kg payload less the sensor's and the gripper's")
        mass = self.number(self.need(data, "mass", where), (*where, "mass"), low=0.0, high=payload)
        reach = (MAX_TOOL_LENGTH, "m: the arm's own reach")
        com = self.numbers(
            self.need(data, "com", where), (*where, "com"), (3,), low=-MAX_TOOL_LENGTH, high=reach
        )
        if shape == "none":
            for key in ("radius", "top", "tip", "cone"):
                if key in data:
                    self.fail((*where, key), "the empty gripper has no geometry")
            if mass != 0.0:
                self.fail((*where, "mass"), "the empty gripper carries no tool: its mass is 0")
            return Tool(name, shape, mass=mass, com=com)
        radius = self.number(self.need(data, "radius", where), (*where, "radius"), positive=True, high=reach)
        top = self.number(self.need(data, "top", where), (*where, "top"), positive=True, high=reach)
        tip = self.number(self.need(data, "tip", where), (*where, "tip"), positive=True, high=reach)
        if tip <= top + radius:
            self.fail(
                (*where, "tip"), f"the tip must lie beyond the held end by more than the radius ({radius} m)"
            )
        cone = 0.0
        if shape == "cone":
            cone = self.number(self.need(data, "cone", where), (*where, "cone"), positive=True)
            if cone >= tip - top:
                self.fail((*where, "cone"), "the point is longer than the tool")
        elif "cone" in data:
            self.fail((*where, "cone"), "only a 'cone' tool has a point")
        return Tool(name, shape, radius, top, tip, cone, mass, com)


# ---------------------------------------------------------------- solids and the arm
Solid = tuple[np.ndarray, np.ndarray, float]  # centre, half extents (m), yaw (deg)


def _table_solids(table: Table) -> list[Solid]:
    """The top and the four legs (as sim/cell.py builds them)."""
    (cx, cy), (sx, sy, th), top, leg = table.center, table.size, table.top, table.leg
    solids = [(np.array([cx, cy, top - th / 2]), np.array([sx, sy, th]) / 2, 0.0)]
    for dx in (-1, 1):
        for dy in (-1, 1):
            x, y = cx + dx * (sx / 2 - leg), cy + dy * (sy / 2 - leg)
            solids.append((np.array([x, y, (top - th) / 2]), np.array([leg, leg, top - th]) / 2, 0.0))
    return solids


def _object_solid(o: Obj, table_top: float) -> Solid:
    """The box an object fills (a profile's: from its base to its highest point)."""
    bottom = table_top if o.bottom is None else o.bottom
    x, y = o.position
    if o.shape == "box":
        return np.array([x, y, bottom + o.size[2] / 2]), np.array(o.size) / 2, o.yaw
    height = o.base + max(o.heights())
    along = _yaw_matrix(o.yaw) @ np.array([0.0, o.profile[-1] / 2, 0.0])
    centre = np.array([x, y, bottom + height / 2]) + along
    return centre, np.array([o.width, o.profile[-1], height]) / 2, o.yaw


def _yaw_matrix(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ready_arm_points(tool: Tool, arm: ArmModel) -> np.ndarray:
    """Points 5 mm apart along the arm at READY: from the base up through the DH frames'
    origins to the flange, and on along the tool to its tip (or the gripper's fingers)."""
    frames = arm.frames(arm.ready)
    ends = [f[:3, 3] for f in frames]
    ends.append((frames[-1] @ np.array([0.0, 0.0, max(tool.tip, FINGER_TIP), 1.0]))[:3])
    points = [
        a + np.outer(np.linspace(0.0, 1.0, max(int(np.linalg.norm(b - a) / 0.005), 1) + 1), b - a)
        for a, b in zip(ends, ends[1:], strict=False)
    ]
    return np.vstack(points)


REACH_TURNS = tuple(range(0, 360, 30))  # deg: the turns of the tool about the vertical tried


def _reaches_down(point: np.ndarray, yaw: float, tip: float, arm: ArmModel) -> bool:
    """Can a tool whose tip is `tip` along the flange's axis touch point pointing straight
    down (at some turn about the vertical), within the joints' limits?"""
    down = np.diag([1.0, -1.0, -1.0])  # the tool's axis along the world's -z
    for turn in REACH_TURNS:
        flange = np.eye(4)
        flange[:3, :3] = _yaw_matrix(yaw + turn) @ down
        flange[:3, 3] = point - flange[:3, 2] * tip
        if arm.solve(flange, arm.ready).q is not None:
            return True
    return False


def _inside(points: np.ndarray, centre: np.ndarray, half: np.ndarray, yaw: float) -> np.ndarray:
    local = (points - centre) @ _yaw_matrix(yaw)  # (rows: each point in the solid's axes)
    return np.all(np.abs(local) < half, axis=1)


def _solid_key(o: Obj, table_top: float) -> tuple:
    """The solid an object fills, to the micrometre and the micro-degree: two objects with one
    key are one solid twice (its yaw taken modulo a half turn for a box, whose shape repeats)."""
    centre, half, yaw = _object_solid(o, table_top)
    turn = yaw % (180.0 if o.shape == "box" else 360.0)
    return (o.shape, *np.round(centre, 6), *np.round(half, 6), round(turn, 6))


def _alternative(key: str) -> str:
    return {"stiffness": " (or youngs_modulus and poisson_ratio)", "damping": " (or loss_factor)"}.get(
        key, ""
    )


__all__ = [
    "DEFAULT_CELL",
    "Hole",
    "Obj",
    "Table",
    "Tool",
    "Workcell",
    "WorkcellError",
    "default_workcell",
    "load_workcell",
]
