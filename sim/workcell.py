"""The workcell file: the cell's table, objects, materials and tools, read from TOML.

load_workcell(path) reads and checks a file (format in docs/workcell.md) and returns a
Workcell; sim/cell.py builds it in pybullet and SimCell takes it (or a path) as `cell=`.
DEFAULT_CELL is the lab cell of docs/workcell.md, shipped as package data. A bad file raises
WorkcellError naming FILE:LINE:COL and the field, before anything is built.

What a file leaves out comes from the defaults: no [table] is the default cell's table,
no [tools] its tools, and the library of sim/sensors/materials.py holds every material a
file does not define ([materials.NAME] defines one, or changes some figures of one).
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from sim.sensors.materials import MATERIALS, Material, hertz_stiffness, loss_damping

DEFAULT_CELL = Path(__file__).resolve().parent / "data" / "lab_cell.toml"
SHAPES = ("box", "profile")
TOOL_SHAPES = ("round", "cone", "none")
HELD_TOOL = "peg"  # what the gripper holds at the start (docs/contract.md, The workcell)


class WorkcellError(Exception):
    """A bad workcell file: where (line and column of the field, 1-based) and what."""

    def __init__(self, path: str, line: int, column: int, where: str, message: str) -> None:
        self.path, self.line, self.column, self.where, self.message = path, line, column, where, message
        super().__init__(f"{path}:{line}:{column}: error: {where + ': ' if where else ''}{message}")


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


def load_workcell(path: str | Path) -> Workcell:
    """Read and check the workcell file at `path` (WorkcellError if it is bad)."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise WorkcellError(name, 1, 1, "", "no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise WorkcellError(name, 1, 1, "", f"cannot read: {e}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        line, column, message = _toml_position(e)
        raise WorkcellError(name, line, column, "", message) from None
    reader = _Reader(name, text)
    defaults = None if Path(path).resolve() == DEFAULT_CELL else default_workcell()
    return reader.workcell(data, defaults)


_DEFAULT: list[Workcell] = []


def default_workcell() -> Workcell:
    """The lab cell (DEFAULT_CELL), read once."""
    if not _DEFAULT:
        _DEFAULT.append(load_workcell(DEFAULT_CELL))
    return _DEFAULT[0]


def _toml_position(e: tomllib.TOMLDecodeError) -> tuple[int, int, str]:
    """tomllib's own message ends '(at line L, column C)' (or 'at end of document')."""
    text = str(e)
    found = re.search(r"\s*\(at line (\d+), column (\d+)\)$", text)
    if found:
        return int(found.group(1)), int(found.group(2)), text[: found.start()]
    found = re.search(r"\s*\(at end of document\)$", text)
    return (
        (getattr(e, "lineno", 1) or 1),
        (getattr(e, "colno", 1) or 1),
        text[: found.start()] if found else text,
    )


class _Reader:
    """Checks the parsed tables field by field; an error names the field's line."""

    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.lines = _key_lines(text)

    def fail(self, where: tuple, message: str) -> None:
        line, column = self._position(where)
        raise WorkcellError(self.path, line, column, _dotted(where), message)

    def _position(self, where: tuple) -> tuple[int, int]:
        for n in range(len(where), 0, -1):  # the field's own line, else its table's
            if where[:n] in self.lines:
                return self.lines[where[:n]]
        return 1, 1

    # ------------------------------------------------------------ values
    def table_of(self, data: Any, where: tuple, known: tuple[str, ...]) -> dict:
        if not isinstance(data, dict):
            self.fail(where, "expected a table")
        for key in data:
            if key not in known:
                self.fail((*where, key), f"unknown field; known: {', '.join(known)}")
        return data

    def need(self, data: dict, key: str, where: tuple) -> Any:
        if key not in data:
            self.fail(where, f"missing field '{key}'")
        return data[key]

    def number(self, value: Any, where: tuple, low: float | None = None, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            self.fail(where, f"expected a number, found {_shown(value)}")
        if positive and value <= 0:
            self.fail(where, f"must be greater than 0, found {value}")
        if low is not None and value < low:
            self.fail(where, f"must be at least {low}, found {value}")
        return float(value)

    def numbers(self, value: Any, where: tuple, counts: tuple[int, ...], positive: bool = False) -> tuple:
        if not isinstance(value, list) or len(value) not in counts:
            wanted = " or ".join(str(c) for c in counts)
            self.fail(where, f"expected a list of {wanted} numbers, found {_shown(value)}")
        return tuple(self.number(v, (*where, i), positive=positive) for i, v in enumerate(value))

    def text(self, value: Any, where: tuple) -> str:
        if not isinstance(value, str) or not value:
            self.fail(where, f"expected a name in quotes, found {_shown(value)}")
        return value

    def choice(self, value: Any, where: tuple, options: tuple[str, ...]) -> str:
        if value not in options:
            self.fail(where, f"expected one of {', '.join(map(repr, options))}, found {_shown(value)}")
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
        first = objects[0].material if objects else table.material
        calibration = data.get("ir_calibration", first)
        self.known_material(calibration, ("ir_calibration",), materials)
        return Workcell(self.path, table, tuple(objects), materials, tools, calibration)

    def known_material(self, name: Any, where: tuple, materials: dict[str, Material]) -> str:
        name = self.text(name, where)
        if name not in materials:
            self.fail(where, f"unknown material {name!r}; known: {', '.join(materials)}")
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
        for key in ("diffuse", "specular", "friction"):
            if key in data:
                values[key] = self.number(data[key], (*where, key), low=0.0)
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
            values["stiffness"] = self.number(data["stiffness"], (*where, "stiffness"), positive=True)
        elif "youngs_modulus" in data:
            e = self.number(data["youngs_modulus"], (*where, "youngs_modulus"), positive=True)
            nu = self.number(self.need(data, "poisson_ratio", where), (*where, "poisson_ratio"), low=0.0)
            if nu > 0.5:
                self.fail((*where, "poisson_ratio"), f"must be at most 0.5, found {nu}")
            values["stiffness"] = hertz_stiffness(e, nu)
        if "damping" in data and "loss_factor" in data:
            self.fail((*where, "loss_factor"), "give damping or loss_factor, not both")
        if "damping" in data:
            values["damping"] = self.number(data["damping"], (*where, "damping"), low=0.0)
        elif "loss_factor" in data:
            eta = self.number(data["loss_factor"], (*where, "loss_factor"), low=0.0)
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
        size = self.numbers(self.need(data, "size", where), (*where, "size"), (3,), positive=True)
        top = self.number(self.need(data, "top", where), (*where, "top"), positive=True)
        leg = self.number(self.need(data, "leg", where), (*where, "leg"), positive=True)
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
        yaw = self.number(data.get("yaw", 0.0), (*where, "yaw"))
        bottom = position[2] if len(position) == 3 else None
        common: dict[str, Any] = {"name": name, "shape": shape, "material": material}
        common |= {"position": position[:2], "bottom": bottom, "yaw": yaw}
        if shape == "box":
            for key in ("width", "base", "profile", "slopes"):
                if key in data:
                    self.fail((*where, key), "a field of a profile, not of a box")
            size = self.numbers(self.need(data, "size", where), (*where, "size"), (3,), positive=True)
            hole = self.hole(data["hole"], (*where, "hole"), size) if "hole" in data else None
            return Obj(**common, size=size, hole=hole)
        for key in ("size", "hole"):
            if key in data:
                self.fail((*where, key), "a field of a box, not of a profile")
        width = self.number(self.need(data, "width", where), (*where, "width"), positive=True)
        base = self.number(self.need(data, "base", where), (*where, "base"), positive=True)
        profile = self.numbers(self.need(data, "profile", where), (*where, "profile"), tuple(range(2, 65)))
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
        side = self.number(self.need(data, "side", where), (*where, "side"), positive=True)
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
        mass = self.number(self.need(data, "mass", where), (*where, "mass"), low=0.0)
        com = self.numbers(self.need(data, "com", where), (*where, "com"), (3,))
        if shape == "none":
            for key in ("radius", "top", "tip", "cone"):
                if key in data:
                    self.fail((*where, key), "the empty gripper has no geometry")
            if mass != 0.0:
                self.fail((*where, "mass"), "the empty gripper carries no tool: its mass is 0")
            return Tool(name, shape, mass=mass, com=com)
        radius = self.number(self.need(data, "radius", where), (*where, "radius"), positive=True)
        top = self.number(self.need(data, "top", where), (*where, "top"), positive=True)
        tip = self.number(self.need(data, "tip", where), (*where, "tip"), positive=True)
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


def _alternative(key: str) -> str:
    return {"stiffness": " (or youngs_modulus and poisson_ratio)", "damping": " (or loss_factor)"}.get(
        key, ""
    )


def _shown(value: Any) -> str:
    text = (
        repr(value)
        if isinstance(value, str)
        else str(value).lower()
        if isinstance(value, bool)
        else str(value)
    )
    return text if len(text) <= 40 else text[:37] + "..."


def _dotted(where: tuple) -> str:
    """('objects', 2, 'size') -> 'objects[2].size' (0-based, as the file's order)."""
    out = ""
    for part in where:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


# ---------------------------------------------------------------- where each field is
_HEADER = re.compile(r'^\s*(\[\[?)\s*([A-Za-z_"][A-Za-z0-9_."\- ]*?)\s*\]\]?\s*(#.*)?$')
_KEY = re.compile(r'^(\s*)([A-Za-z0-9_"\-]+(?:\s*\.\s*[A-Za-z0-9_"\-]+)*)\s*=')


def _key_lines(text: str) -> dict[tuple, tuple[int, int]]:
    """(line, column) of each table header and key of the file, by its path
    (('objects', 2, 'size'), ('materials', 'foam')); a key of an inline table on its
    line is found too ('hole', 'offset'). Lines inside a multi-line array are skipped."""
    found: dict[tuple, tuple[int, int]] = {}
    counts: dict[tuple, int] = {}
    table: tuple = ()
    depth = 0  # of open brackets in a value that spans lines
    for number, line in enumerate(text.splitlines(), start=1):
        if depth > 0:
            depth += _bracket_balance(line)
            continue
        header = _HEADER.match(line)
        if header:
            path: tuple = _split_key(header.group(2))
            if header.group(1) == "[[":
                counts[path] = counts.get(path, -1) + 1
                path = (*path, counts[path])
            table = path
            found.setdefault(table, (number, line.index("[") + 1))
            continue
        key = _KEY.match(line)
        if key:
            path = (*table, *_split_key(key.group(2)))
            found.setdefault(path, (number, len(key.group(1)) + 1))
            rest = line[key.end() :]
            for inner in re.finditer(r"([A-Za-z0-9_]+)\s*=", rest):  # an inline table's keys
                found.setdefault((*path, inner.group(1)), (number, key.end() + inner.start() + 1))
            depth = _bracket_balance(rest)
    return found


def _bracket_balance(text: str) -> int:
    text = re.sub(r'"[^"]*"|#.*$', "", text)
    return text.count("[") + text.count("{") - text.count("]") - text.count("}")


def _split_key(key: str) -> tuple[str, ...]:
    return tuple(part.strip().strip('"') for part in key.split("."))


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
