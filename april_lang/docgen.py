"""The library reference (docs/reference.md), generated from the native modules' INTERFACE texts.

    python -m april_lang.docgen > docs/reference.md
    python -m april_lang.docgen --html > reference.html   (one page, highlighted)

Each module's section shows its interface exactly as the checker reads it (the same
text, parsed by the same april_lang.checker.parse_interface), then a table of every
name it exports: the declaration, sliced from the interface with its comment, and what
it means. The meanings live in MEANINGS below; tests/test_docgen.py checks that every
exported name has one and every one names an exported name, and that the committed
docs/reference.md equals a fresh generation, so the reference cannot drift from the
interfaces.
"""

from __future__ import annotations

import sys
import textwrap
from dataclasses import dataclass

from april_lang import ast as A
from april_lang.checker import parse_interface
from april_lang.stdlib import registry
from april_lang.stdlib.native import NativeModule

# The robot library first, then the plain Modula-2 modules.
ORDER = ("Frames", "Robot", "Sensors", "World", "InOut", "RealInOut", "SRealIO", "MathLib0", "Storage")

INTRO = {
    "Frames": "Frames: transformations in mm and degrees ([units and frames](contract.md#frames-and-signs): "
    "Trans(x, y, z, rx, ry, rz) = translation · Rz(rz) · Ry(ry) · Rx(rx)). A FRAME value is immutable, "
    "so assignment copies it.",
    "Robot": "Robot: motions, compliance frames, setpoints, gains and end conditions. Every motion "
    "blocks until it has ended; Status() says why. CompMove is the paper's generalized damping: "
    "force ΔẊr = rQc·K·(Fd − cMs·Fs), proximity ΔẊr = rQc·C·(Dd − Dc), added to the nominal "
    "velocity toward the target (docs/control.md).",
    "Sensors": "Sensors: the wrist force/torque sensor, the six infrared sensors and the ultrasonic "
    "sensor (docs/sensors.md).",
    "World": "World: the world model of named objects, the tool frames and the tool changer "
    "(docs/workcell.md).",
    "InOut": "InOut: PIM terminal input and output, printing exactly what GNU Modula-2's PIM InOut prints.",
    "RealInOut": "RealInOut: reading and writing REAL numbers.",
    "SRealIO": "SRealIO: ISO Modula-2's writer of a REAL with chosen decimals (ISO/IEC 10514-1's SRealIO, "
    "its WriteFixed; GNU Modula-2 has it with `-flibs=iso`). WriteFixed(x, 2, 8) writes `    3.14` for "
    "3.14159: rounded to the nearest, a half away from zero, of x's binary value; place 0 writes `3.`, "
    "a negative place rounds left of the point (-1: units, -2: tens) and writes no point.",
    "MathLib0": "MathLib0: the PIM mathematical functions (radians).",
    "Storage": "Storage: the heap behind NEW and DISPOSE.",
    "Params": "Params: values given on the command line (`april run --set NAME=VALUE`), which "
    "`april sweep --set NAME=V1,V2,...` varies from run to run (docs/testing.md). A program that "
    'reads a gain as `k33 := Param("k33", 4.0)` runs with 4.0 outside a sweep.',
}

MEANINGS: dict[str, dict[str, str]] = {
    "Params": {
        "Param": "the value of `--set name=V` on the command line, else default",
        "IsSet": "whether the command line gave a value for name (`--set name=V`)",
    },
    "Frames": {
        "FRAME": "a right-handed homogeneous transformation; assignment copies it",
        "Trans": "the frame of a translation (x, y, z mm) and rotations rz about Z, then ry about Y, "
        "then rx about X (degrees)",
        "Null": "the identity",
        "Compose": "a·b: b expressed in a",
        "Inverse": "a⁻¹",
        "RotX": "a pure rotation about X, degrees",
        "RotY": "a pure rotation about Y, degrees",
        "RotZ": "a pure rotation about Z, degrees",
        "Shift": "f translated by (dx, dy, dz) mm along the world axes",
        "PosX": "the x of f's translation, mm",
        "PosY": "the y of f's translation, mm",
        "PosZ": "the z of f's translation, mm",
        "Decompose": "the inverse of Trans: x, y, z (mm) and rx, ry, rz (degrees)",
        "Distance": "the distance between the origins of a and b, mm",
        "WriteFrame": "prints `x y z rx ry rz`, each with two decimals, space-separated, no newline",
    },
    "Robot": {
        "AXIS": "the axes of a compliance frame",
        "AXES": "a set of axes",
        "IR": "the six infrared sensors: right/left; front, centre, external",
        "STATUS": "why the last motion ended; OverForce, ContactLost, OutOfReach, JointLimit and "
        "Unstable (the stability guard stopped a force motion that oscillated or bounced) are safety stops; "
        "so is Stalled: a CompMove that made no progress toward its end condition for 5 s (the tool "
        "still and the condition no closer) is stopped, since its end can never come; Overrun (a real-time "
        "control period finished more than a whole period late) and LinkLost (a link to the arm or a sensor "
        "failed) stop the run whatever Tolerate says (docs/realtime.md); Interrupted: "
        "a Ctrl-C in `april repl` stopped the motion",
        "SENSOR": "which sensor a CompMove is guided by: the constants ForceSensor and ProxSensor",
        "FORCE": "a force/torque setpoint (fx, fy, fz N; mx, my, mz N·m); any component may be Und",
        "DISTANCES": "a distance setpoint per IR sensor, mm; any component may be Und",
        "GAIN": "the matrix K of force motions, (mm/s)/N and (deg/s)/N·m",
        "CORRECTION": "the matrix C of proximity motions, (mm/s)/mm and (deg/s)/mm",
        "ENDCOND": "when a CompMove ends",
        "SETPOINT": "FORCE or DISTANCES: CompMove's setpoint must match its sensor (a mismatch is a "
        "compile error)",
        "ForceSensor": "the wrist force/torque sensor, for CompMove",
        "ProxSensor": "the six IR proximity sensors, for CompMove",
        "Und": "an undefined setpoint component: it takes no part in the error",
        "Speed": "the nominal Cartesian speed of MoveS and CompMove, mm/s (a motion whose tool runs into a "
        "solid of the cell slows to the impact speed the wrist sensor survives, 45 mm/s on steel: "
        "docs/safety.md)",
        "Move": "joint-interpolated motion to the tool pose f",
        "MoveS": "straight-line motion to the tool pose f",
        "MoveJ": "joint motion to the given joint angles, degrees",
        "Ready": "joint motion to the READY pose",
        "Appro": "as VAL's APPRO: to f backed off d mm along the tool's −Z",
        "Depart": "as VAL's DEPART: back off d mm along the tool's −Z",
        "Here": "the current tool pose in the world",
        "Joint": "the current angle of joint i (1..6), degrees",
        "Tool": "the tool transform relative to the flange; Null() (the flange) by default",
        "Delay": "hold still for t simulated seconds",
        "IsUnd": "whether x is Und",
        "ForceRef": "the force compliance frame, fixed to the end effector (f relative to the flange; "
        "the sensor frame until called): the frame of ReadForce and of the over-force check against "
        "ForceLimit, in every motion. A force CompMove controls in its own ref: give both the same "
        "frame (a CompMove whose ref is not the ForceRef frame gets a warning at the call)",
        "ProxDef": "the proximity compliance frame, fixed to the end effector",
        "ForceDef": "a force/torque setpoint; any argument may be Und",
        "DistanceDef": "a distance setpoint per IR sensor; any argument may be Und",
        "GainDef": "a diagonal K",
        "SetGain": "one entry of K, e.g. k42 = SetGain(g, RX, Y, -0.5)",
        "Gain": "make g the K of later force motions",
        "DefaultGain": "go back to the default K: the axes with a non-zero setpoint are compliant, "
        "with the gain the loop model advises for the contact met (see docs/control.md), "
        "plus the surface's tangent fed forward",
        "CorrDef": "an all-zero C",
        "SetCorr": "one entry of C: row axis, IR sensor s",
        "Correction": "make c the C of later proximity motions",
        "DefaultCorrection": "go back to the default C, which follows the sensor layout",
        "Reached": "the target's coordinate on axis a is reached",
        "ForceAbove": "the measured force/torque on a, in the compliance frame, reaches f in magnitude",
        "DistBelow": "IR sensor s reads d mm or less",
        "After": "t seconds have passed",
        "Either": "whichever of c1 and c2 comes first",
        "CompMove": "the guarded and compliant motion of the paper, guided by sensor s in the "
        "compliance frame ref, toward target, holding setpoint, until end. ref (relative to the "
        "flange) is the frame of the setpoint, the gain, the end condition and the trace's pose and "
        "wrench while it runs; over-force is checked in the ForceRef frame (see ForceRef)",
        "Status": "why the last motion ended",
        "Tolerate": "FALSE (the default): a safety stop halts the program with a runtime error "
        "(exit status 4); TRUE: the motion ends and the program goes on and reads Status()",
        "ForceLimit": "over-force thresholds per axis (Und: the sensor's rated maximum, the default)",
        "StableGain": "the gain the loop model advises on axis a for the contact the last force "
        "motion met (before any, the stiffest the arm can meet), at this period: on X, Y or Z in "
        "(mm/s)/N, what the default K uses there; on RX, RY or RZ in (deg/s)/(N·m), about the "
        "ForceRef frame's axis with the held tool's inertia (docs/control.md)",
        "WriteStatus": "prints the name of a STATUS (`WriteStatus(Status())` prints e.g. `EndForce`), "
        "no newline",
        "WriteAxis": "prints the name of an AXIS (`X` … `RZ`), no newline",
        "WriteIR": "prints the name of an IR sensor (`RF` … `LE`), no newline",
    },
    "Sensors": {
        "ReadForce": "the current wrench in the current force compliance frame",
        "Component": "one component of f",
        "ReadProx": "the six IR distances, mm",
        "ProxValue": "the distance of sensor s in d, mm",
        "Ultrasound": "the ultrasonic range, mm (NoEcho below 300 mm or beyond 1800 mm)",
        "NoEcho": "what a distance reads when nothing is in range (or in the dead zone)",
        "Tare": "zero the force sensor with the load it carries now",
        "Surface": "which IR calibration curve to apply (one per surface material of the workcell)",
    },
    "World": {
        "PegTip": "the tip of the tool the gripper holds, relative to the flange",
        "ToolRef": "the end of the gripper where the IR sensors look out, relative to the flange",
        "Obj": "the frame of a named object of the world model (an unknown name is a runtime error "
        "that lists the known ones)",
        "DefObject": "add an object to the world model",
        "Equip": 'a tool change: "peg" (held at start), "sharp_peg", "none"; PegTip and the force '
        "sensor's load follow the tool",
    },
    "InOut": {
        "EOL": "the end-of-line character",
        "Done": "whether the last read succeeded",
        "termCH": "the character that ended the last ReadString, ReadInt or ReadCard",
        "Read": "read one character",
        "ReadString": "read a string, skipping leading blanks, up to a blank or the end of the line",
        "ReadInt": "read an INTEGER",
        "ReadCard": "read a CARDINAL",
        "Write": "write one character",
        "WriteLn": "end the line",
        "WriteString": "write s",
        "WriteInt": "write x right-aligned in n characters",
        "WriteCard": "write x right-aligned in n characters",
        "WriteOct": "write x in octal, right-aligned in n characters",
        "WriteHex": "write x in hexadecimal, right-aligned in n characters",
    },
    "RealInOut": {
        "Done": "whether the last read succeeded",
        "ReadReal": "read a REAL",
        "WriteReal": "write x right-aligned in n characters",
        "WriteLongReal": "write x right-aligned in n characters",
        "ReadLongReal": "read a LONGREAL",
    },
    "SRealIO": {
        "WriteFixed": "write real rounded to place decimals, right-aligned in width characters",
    },
    "MathLib0": {
        "pi": "π",
        "exp1": "e",
        "sqrt": "the square root (a negative x is a runtime error)",
        "exp": "eˣ",
        "ln": "the natural logarithm",
        "sin": "the sine of x radians",
        "cos": "the cosine of x radians",
        "tan": "the tangent of x radians",
        "arctan": "the arc tangent, radians",
        "real": "x as a REAL",
        "entier": "the largest INTEGER not above x",
    },
    "Storage": {
        "ALLOCATE": "allocate size units of storage (NEW calls it)",
        "DEALLOCATE": "free them (DISPOSE calls it)",
        "Available": "whether size units can still be allocated",
    },
}


@dataclass
class Entry:
    """One exported name: its declaration as written (with its comment) and its kind."""

    name: str
    kind: str
    declaration: str
    comment: str


def exported(mod: NativeModule) -> list[Entry]:
    """The names mod exports, in interface order, then its typed constants."""
    tree = parse_interface(mod)
    text = mod.interface
    entries: list[Entry] = []
    for d in tree.decls:
        for kind, ident in names_of(d):
            declaration, comment = declaration_at(text, ident.pos)
            if kind == "VAR":  # one name of a list: "VAR a, b: T" gives "VAR b: T"
                declaration = f"{ident.name}: {declaration.rsplit(':', 1)[1].strip()}"
            entries.append(Entry(ident.name, kind, f"{kind} {declaration}", comment))
    for name, (_value, type_name) in mod.constants.items():
        entries.append(Entry(name, "CONST", f"CONST {name}: {type_name}", ""))
    return entries


def names_of(d: A.Decl) -> list[tuple[str, A.Ident]]:
    if isinstance(d, A.ConstDecl):
        return [("CONST", d.name)]
    if isinstance(d, A.TypeDecl):
        return [("TYPE", d.name)]
    if isinstance(d, A.VarDecl):
        return [("VAR", n) for n in d.names]
    if isinstance(d, A.ProcForward):
        return [("PROCEDURE", d.heading.name)]
    return []


def declaration_at(text: str, pos: A.Pos) -> tuple[str, str]:
    """The declaration that starts at pos, up to its ';' (comments left out, white space
    collapsed), and the comment that follows it on its last line, if any."""
    lines = text.split("\n")
    start = sum(len(line) + 1 for line in lines[: pos.line - 1]) + pos.col - 1
    i, depth, parts = start, 0, []
    while i < len(text):
        if text.startswith("(*", i):
            i = text.index("*)", i) + 2
            continue
        ch = text[i]
        depth += ch == "("
        depth -= ch == ")"
        if (ch == ";" and depth == 0) or text.startswith("END ", i) and depth == 0:
            break
        parts.append(ch)
        i += 1
    declaration = " ".join("".join(parts).split())
    rest = text[i + 1 : text.find("\n", i)] if "\n" in text[i:] else text[i + 1 :]
    comment = ""
    if rest.strip().startswith("(*") and "*)" in rest:
        comment = " ".join(rest.strip()[2 : rest.index("*)") - rest.index("(*")].split())
    return declaration, comment


def module_section(mod: NativeModule) -> str:
    meanings = MEANINGS.get(mod.name, {})
    rows = []
    for e in exported(mod):
        declaration = f"`{e.declaration}`" + (f" (\\* {e.comment} \\*)" if e.comment else "")
        rows.append(f"| `{e.name}` | {declaration} | {meanings.get(e.name, '')} |")
    interface = textwrap.dedent(mod.interface).strip("\n")
    return "\n".join(
        [
            f"## {mod.name}",
            "",
            INTRO.get(mod.name, ""),
            "",
            "```modula2",
            interface,
            "```",
            "",
            "| name | declaration | meaning |",
            "|---|---|---|",
            *rows,
            "",
        ]
    )


def reference() -> str:
    mods = registry()
    names = [n for n in ORDER if n in mods] + sorted(n for n in mods if n not in ORDER)
    head = [
        "# The APRIL library: reference",
        "",
        "<!-- Generated by `python -m april_lang.docgen > docs/reference.md` from the INTERFACE",
        "     texts of april_lang/stdlib/ (the texts the checker reads). Do not edit by hand. -->",
        "",
        "Every library module is imported like any Modula-2 module (`FROM Robot IMPORT Move;`).",
        "Units: mm, degrees, seconds, N and N·m ([units and frames](contract.md#frames-and-signs)).",
        "The robot library (Frames, Robot, Sensors, World) starts the workcell on its first use",
        "(with `april run --robot ROBOT.toml`, it connects to that robot over its network links",
        "instead: [robots.md](robots.md)); the plain modules never do.",
        "",
        "A program may also import modules of its own, each a definition module `Name.def` and",
        "an implementation module `Name.mod` (or `Name.april`), found beside the program, then in",
        "each `-I DIR` folder, then along `APRIL_PATH`; a name found in none of them is one of the",
        "library modules below (docs/language.md, Modules). A user module may import these.",
        "",
        "Modules: " + ", ".join(f"[{n}](#{n.lower()})" for n in names) + ".",
        "",
    ]
    return "\n".join(head + [module_section(mods[n]) for n in names])


def html_reference() -> str:
    """The same reference as one HTML page, each interface highlighted by the Pygments lexer
    registered as `april` (april_lang/highlight.py)."""
    from html import escape

    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import get_lexer_by_name

    lexer, formatter = get_lexer_by_name("april"), HtmlFormatter(cssclass="april")
    mods = registry()
    names = [n for n in ORDER if n in mods] + sorted(n for n in mods if n not in ORDER)
    body = ["<h1>The APRIL library: reference</h1>"]
    for name in names:
        mod, meanings = mods[name], MEANINGS.get(name, {})
        rows = "".join(
            f"<tr><td><code>{escape(e.name)}</code></td><td><code>{escape(e.declaration)}</code>"
            + (f" (* {escape(e.comment)} *)" if e.comment else "")
            + f"</td><td>{escape(meanings.get(e.name, ''))}</td></tr>\n"
            for e in exported(mod)
        )
        body += [
            f'<h2 id="{name.lower()}">{name}</h2>',
            f"<p>{escape(INTRO.get(name, ''))}</p>",
            highlight(textwrap.dedent(mod.interface).strip("\n"), lexer, formatter),
            f"<table>\n<tr><th>name</th><th>declaration</th><th>meaning</th></tr>\n{rows}</table>",
        ]
    style = formatter.get_style_defs(".april") + "\ntable {border-collapse: collapse}"
    style += " td, th {border: 1px solid #ccc; padding: 2px 6px}"
    return (
        '<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>APRIL library reference</title>\n'
        f"<style>{style}</style></head>\n<body>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def main() -> None:
    sys.stdout.write(html_reference() if "--html" in sys.argv[1:] else reference())


if __name__ == "__main__":
    main()
