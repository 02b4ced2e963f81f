"""InOut: PIM's terminal input and output, printing exactly what gm2's PIM InOut prints."""

from __future__ import annotations

from april_lang.runtime.errors import RuntimeFault
from april_lang.stdlib.native import NativeContext, NativeModule

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

    from april_lang.stdlib.native import Ref

INTERFACE = """
DEFINITION MODULE InOut;
CONST EOL = 12C;
VAR Done: BOOLEAN;
    termCH: CHAR;
PROCEDURE Read(VAR ch: CHAR);
PROCEDURE ReadString(VAR s: ARRAY OF CHAR);
PROCEDURE ReadInt(VAR x: INTEGER);
PROCEDURE ReadCard(VAR x: CARDINAL);
PROCEDURE Write(ch: CHAR);
PROCEDURE WriteLn;
PROCEDURE WriteString(s: ARRAY OF CHAR);
PROCEDURE WriteInt(x: INTEGER; n: CARDINAL);
PROCEDURE WriteCard(x, n: CARDINAL);
PROCEDURE WriteOct(x, n: CARDINAL);
PROCEDURE WriteHex(x, n: CARDINAL);
END InOut.
"""


class Input:
    """Standard input as a stream of characters, read a line at a time from the context."""

    def __init__(self, ctx: NativeContext):
        self.ctx = ctx
        self.buffer = ""
        self.at = 0
        self.eof = False

    def read(self) -> str | None:
        while self.at >= len(self.buffer):
            if self.eof:
                return None
            line = self.ctx.read_line()
            if line is None:
                self.eof = True
                return None
            self.buffer, self.at = line, 0
        ch = self.buffer[self.at]
        self.at += 1
        return ch


def state(ctx: NativeContext) -> dict[str, Any]:
    st = ctx.state.get("InOut")
    if st is None:
        st = {"Done": True, "termCH": "\0", "input": Input(ctx)}
        ctx.state["InOut"] = st
    return st


def read_char(ctx: NativeContext) -> str:
    st = state(ctx)
    ch = st["input"].read()
    if ch is None:
        st["Done"] = False
        return "\0"
    st["Done"] = True
    return ch


def read_token(ctx: NativeContext) -> str:
    """gm2's ReadS: skip characters <= ' ', then collect characters > ' '."""
    ch = read_char(ctx)
    while ch <= " " and state(ctx)["Done"]:
        ch = read_char(ctx)
    text = ""
    while ch > " ":
        text += ch
        ch = read_char(ctx)
    return text


def Read(ctx: NativeContext, ch: Ref) -> None:
    ch.set(read_char(ctx))


def ReadString(ctx: NativeContext, s: Ref) -> None:
    st = state(ctx)
    text = read_token(ctx)
    capacity = len(s.a) if hasattr(s, "a") else 1 << 30
    st["termCH"] = " "
    if len(text) > capacity:
        s.set(text[:capacity])
        st["Done"] = False
    else:
        s.set(text)
        st["Done"] = bool(text)


def parse_whole(text: str, signed: bool) -> int | None:
    body = text[1:] if text[:1] in ("+", "-") and (signed or text[0] == "+") else text
    digits = ""
    for c in body:
        if not c.isdigit():
            break
        digits += c
    if not text or text[0] not in "+-0123456789" or (text[0] == "-" and not signed):
        return None
    value = int(digits) if digits else 0
    return -value if text[0] == "-" else value


def read_whole(ctx: NativeContext, x: Ref, signed: bool) -> None:
    """ReadInt / ReadCard: the next token as a whole number, wrapped to 32 bits as gm2 does;
    Done tells whether the token was one."""
    value = parse_whole(read_token(ctx), signed)
    st = state(ctx)
    st["Done"] = value is not None
    if value is not None:
        x.set(((value + 2**31) % 2**32) - 2**31 if signed else value % 2**32)


def ReadInt(ctx: NativeContext, x: Ref) -> None:
    read_whole(ctx, x, True)


def ReadCard(ctx: NativeContext, x: Ref) -> None:
    read_whole(ctx, x, False)


def Write(ctx: NativeContext, ch: str) -> None:
    ctx.write(ch)


def WriteLn(ctx: NativeContext) -> None:
    ctx.write("\n")


def WriteString(ctx: NativeContext, s: str) -> None:
    ctx.write(s)


MAX_FIELD = 1 << 16  # the widest field a Write procedure pads to


def field(proc: str, n: int) -> int:
    """A field width, bounded: WriteInt(7, 2147483647) would build 2 GB of blanks."""
    if n > MAX_FIELD:
        raise RuntimeFault(f"{proc}: the field width {n} is too large (at most {MAX_FIELD})")
    return n


def WriteInt(ctx: NativeContext, x: int, n: int) -> None:
    ctx.write(str(x).rjust(field("WriteInt", n)))


def WriteCard(ctx: NativeContext, x: int, n: int) -> None:
    ctx.write(str(x).rjust(field("WriteCard", n)))


def WriteOct(ctx: NativeContext, x: int, n: int) -> None:
    ctx.write(format(x, "o").rjust(field("WriteOct", n)))


def WriteHex(ctx: NativeContext, x: int, n: int) -> None:
    ctx.write(format(x, "x").rjust(field("WriteHex", n)))


MODULE = NativeModule(
    name="InOut",
    interface=INTERFACE,
    procs={
        name: globals()[name]
        for name in (
            "Read",
            "ReadString",
            "ReadInt",
            "ReadCard",
            "Write",
            "WriteLn",
            "WriteString",
            "WriteInt",
            "WriteCard",
            "WriteOct",
            "WriteHex",
        )
    },
    variables={"Done": lambda ctx: state(ctx)["Done"], "termCH": lambda ctx: ord(state(ctx)["termCH"])},
)
