"""RealInOut: REAL input and output as gm2's PIM RealInOut does it (WriteReal is %f, right-justified)."""

from __future__ import annotations

import math

from april_lang.stdlib.inout import field, read_token
from april_lang.stdlib.native import NativeContext, NativeModule

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from april_lang.stdlib.native import Ref

INTERFACE = """
DEFINITION MODULE RealInOut;
VAR Done: BOOLEAN;
PROCEDURE ReadReal(VAR x: REAL);
PROCEDURE WriteReal(x: REAL; n: CARDINAL);
PROCEDURE WriteLongReal(x: LONGREAL; n: CARDINAL);
PROCEDURE ReadLongReal(VAR x: LONGREAL);
END RealInOut.
"""


def format_real(x: float, n: int) -> str:
    if math.isnan(x):
        text = "nan"
    elif math.isinf(x):
        text = "inf" if x > 0 else "-inf"
    else:
        text = f"{x:f}"
    return text.rjust(n)


def WriteReal(ctx: NativeContext, x: float, n: int) -> None:
    ctx.write(format_real(x, field("WriteReal", n)))


def ReadReal(ctx: NativeContext, x: Ref) -> None:
    text = read_token(ctx)
    try:
        value = float(text)
        ok = math.isfinite(value)
    except ValueError:
        ok = False
    ctx.state.setdefault("RealInOut", {})["Done"] = ok
    if ok:
        x.set(value)


MODULE = NativeModule(
    name="RealInOut",
    interface=INTERFACE,
    procs={
        "WriteReal": WriteReal,
        "ReadReal": ReadReal,
        "WriteLongReal": WriteReal,
        "ReadLongReal": ReadReal,
    },
    variables={"Done": lambda ctx: ctx.state.get("RealInOut", {}).get("Done", True)},
)
