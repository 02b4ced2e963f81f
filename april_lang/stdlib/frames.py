"""Frames: the FRAME type and its arithmetic (docs/reference.md), in mm and degrees.

A FRAME value is a 4×4 numpy array that no procedure changes in place, so APRIL
assignment (which copies the reference) has copy semantics.
"""

from __future__ import annotations

from april_lang.stdlib import args as A
from april_lang.stdlib.lazy import LazyModule
from april_lang.stdlib.native import NativeContext, NativeModule

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from april_lang.runtime import frames as F
    from april_lang.stdlib.native import Ref
else:
    F = LazyModule("april_lang.runtime.frames")  # (with numpy: by the first call, stdlib/lazy.py)

INTERFACE = """
DEFINITION MODULE Frames;
  TYPE FRAME;  (* a right-handed homogeneous transformation, mm and degrees *)
  PROCEDURE Trans(x, y, z, rx, ry, rz: REAL): FRAME;
  PROCEDURE Null(): FRAME;
  PROCEDURE Compose(a, b: FRAME): FRAME;
  PROCEDURE Inverse(a: FRAME): FRAME;
  PROCEDURE RotX(deg: REAL): FRAME;
  PROCEDURE RotY(deg: REAL): FRAME;
  PROCEDURE RotZ(deg: REAL): FRAME;
  PROCEDURE Shift(f: FRAME; dx, dy, dz: REAL): FRAME;
  PROCEDURE PosX(f: FRAME): REAL;
  PROCEDURE PosY(f: FRAME): REAL;
  PROCEDURE PosZ(f: FRAME): REAL;
  PROCEDURE Decompose(f: FRAME; VAR x, y, z, rx, ry, rz: REAL);
  PROCEDURE Distance(a, b: FRAME): REAL;
  PROCEDURE WriteFrame(f: FRAME);
END Frames.
"""


def two_decimals(v: float) -> str:
    """'%.2f' without a '-0.00' for values that round to zero."""
    r = round(v, 2)
    return f"{(r if r != 0 else 0.0):.2f}"


def decompose(_ctx: NativeContext, f, *refs: Ref) -> None:
    for ref, value in zip(refs, F.decompose(f), strict=True):
        ref.set(value)


def write_frame(ctx: NativeContext, f) -> None:
    ctx.write(" ".join(two_decimals(v) for v in F.decompose(f)))


def trans(ctx: NativeContext, *values: float):
    x, y, z = A.reals("Trans", "x y z", values[:3], "mm", A.MAX_LENGTH)
    rx, ry, rz = A.reals("Trans", "rx ry rz", values[3:], "degrees", A.MAX_ANGLE)
    A.check_angle_units(ctx, "Trans", "rx ry rz", (rx, ry, rz))
    return F.trans(x, y, z, rx, ry, rz)


def rot(name: str, axis: int):
    def call(ctx: NativeContext, deg: float):
        angles = [0.0, 0.0, 0.0]
        angles[axis] = A.real(name, "deg", deg, "degrees", -A.MAX_ANGLE, A.MAX_ANGLE)
        A.check_angle_units(ctx, name, "deg", (angles[axis],))
        return F.trans(0, 0, 0, *angles)

    return call


def shift(_ctx: NativeContext, f, dx: float, dy: float, dz: float):
    d = A.reals("Shift", "dx dy dz", (dx, dy, dz), "mm", A.MAX_LENGTH)
    return A.result_frame("Shift", F.shift(A.frame("Shift", "f", f), *d))


def compose(_ctx: NativeContext, a, b):
    return A.result_frame("Compose", F.compose(a, b))


def inverse(_ctx: NativeContext, a):
    return A.result_frame("Inverse", F.inverse(A.frame("Inverse", "a", a)))


MODULE = NativeModule(
    name="Frames",
    interface=INTERFACE,
    procs={
        "Trans": trans,
        "Null": lambda _c: F.null(),
        "Compose": compose,
        "Inverse": inverse,
        "RotX": rot("RotX", 0),
        "RotY": rot("RotY", 1),
        "RotZ": rot("RotZ", 2),
        "Shift": shift,
        "PosX": lambda _c, f: float(f[0, 3]),
        "PosY": lambda _c, f: float(f[1, 3]),
        "PosZ": lambda _c, f: float(f[2, 3]),
        "Decompose": decompose,
        "Distance": lambda _c, a, b: F.distance(a, b),
        "WriteFrame": write_frame,
    },
)
