"""What generated code calls at run time: the failing checks (``f_*``: they raise the runtime error
of docs/contract.md), Modula-2's DIV and MOD, TRUNC, sets, copies of arrays and records, strings, and
the references a native procedure receives for a VAR argument.

The fast paths of the checks are inline in the generated code (``if i < lo or i > hi: f_index(...)``);
these functions run only once a check has failed, or for operations that are rare.
"""

from __future__ import annotations

import math
import struct
import sys

from april_lang.errors import EXIT_RUNTIME, Halt
from april_lang.stdlib.native import Address

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

INT_MIN, INT_MAX, CARD_MAX = -(2**31), 2**31 - 1, 2**32 - 1
LONG_MIN, LONG_MAX = -(2**63), 2**63 - 1

RANGES = {"I": (INT_MIN, INT_MAX), "C": (0, CARD_MAX), "L": (LONG_MIN, LONG_MAX), "Z": (INT_MIN, CARD_MAX)}

KIND_NAMES = {"I": "INTEGER", "C": "CARDINAL", "L": "LONGINT", "Z": "whole number"}


class VMFault(Exception):
    """A runtime check of generated code failed; the position comes from the traceback."""

    def __init__(self, message: str, exit_status: int = EXIT_RUNTIME):
        super().__init__(message)
        self.message = message
        self.exit_status = exit_status


def f_overflow(kind: str, value: int) -> None:
    raise VMFault(f"{KIND_NAMES[kind]} overflow (result {value})")


def f_wide(kind: str, value: int) -> None:
    """A whole number past the window the inline test admits (``|value| < 2**30``: CPython compares
    ints of one 30-bit digit on a fast path, INTEGER's own bounds are two digits): the overflow if
    it is past the kind's range too, else nothing."""
    lo, hi = RANGES[kind]
    if not lo <= value <= hi:
        f_overflow(kind, value)


def f_to_addr(p: Any, key: int) -> Address | None:
    """A pointer (to a value of the type numbered key) as an ADDRESS."""
    return None if p is None else Address(p, key)


def f_from_addr(a: Address | None, k: tuple[int, Any, Any, int]) -> Any:
    """An ADDRESS as a pointer to the type numbered key (k: key, shape, zero value, size): NIL, what
    a pointer of that type gave, or an untyped block of ALLOCATE, which takes a zero value of the type
    now if the type fits in it; anything else is a runtime error, never a value read the wrong way."""
    if a is None:
        return None
    key, shape, zero, size = k
    if a.key is None:
        if size > a.size:
            raise VMFault(f"the ADDRESS is a block of {a.size} bytes; the pointer's type needs {size}")
        a.target, a.key = (deep_copy(shape, zero) if shape is not None else [zero]), key
    elif a.key != key:
        raise VMFault("the ADDRESS points to a value of another type than the pointer's")
    return a.target


def f_addr_obj(a: Address | None) -> Any:
    """What an ADDRESS is compared by: what it points to (an untyped block: the block)."""
    return a if a is None or a.target is None else a.target


def f_index(i: int, lo: int, hi: int) -> None:
    raise VMFault(f"array index {i} is out of range [{lo}..{hi}]")


def f_range(v: Any, lo: int, hi: int) -> None:
    raise VMFault(f"value {v} is out of range [{lo}..{hi}]")


def f_nil() -> None:
    raise VMFault("NIL pointer dereference")


def f_divzero() -> None:
    raise VMFault("division by zero")


def f_case(v: Any) -> None:
    raise VMFault(f"no CASE label matches the value {v} and there is no ELSE")


def f_noreturn() -> None:
    raise VMFault("function ended without RETURN")


def f_novalue(n: int, name: str) -> None:
    raise VMFault(f"argument {n} of {name} has no value: a variable used before it was assigned")


def f_halt() -> None:
    raise Halt()


def m2_div(a: int, b: int) -> int:
    return (a - a % abs(b)) // b


def m2_mod(a: int, b: int) -> int:
    return a % abs(b)


def trunc(x: float) -> int:
    if not math.isfinite(x) or not INT_MIN <= x < CARD_MAX + 1:
        raise VMFault(f"TRUNC({x}) is out of the range of whole numbers")
    return int(x)


def set_range(s: int, a: int, b: int, lo: int, hi: int) -> int:
    for v in (a, b):
        if not lo <= v <= hi:
            raise VMFault(f"set element {v} is out of range [{lo}..{hi}]")
    if a > b:
        return s
    return s | (((1 << (b - a + 1)) - 1) << (a - lo))


def deep_copy(shape: Any, v: list) -> list:
    """A copy of an array or record value; shape says which elements are themselves lists."""
    kind, inner = shape
    if kind == "A":
        if inner is None:
            return v[:]
        return [deep_copy(inner, e) for e in v]
    return [e if s is None else deep_copy(s, e) for s, e in zip(inner, v, strict=False)]


def cells(shape: Any, v: Any) -> int:
    """How many elements a NEW of this shape makes (nested arrays and records counted whole)."""
    if shape is None or not isinstance(v, list):
        return 1
    kind, inner = shape
    if kind == "A":
        return len(v) if inner is None or not v else len(v) * cells(inner, v[0])
    return sum(cells(s, e) for s, e in zip(inner, v, strict=False))


def is_flat(shape: Any) -> bool:
    kind, inner = shape
    return inner is None if kind == "A" else all(s is None for s in inner)


def str_list(s: str) -> list[int]:
    """A string constant as an ARRAY OF CHAR argument: gm2 adds a 0C unless it has one character."""
    if len(s) == 1:
        return [ord(s)]
    return [ord(c) for c in s] + [0]


def to_bytes(layout: Any, v: Any) -> list[int]:
    """The bytes of a value for an ARRAY OF BYTE formal (types.byte_layout describes layout)."""
    kind = layout[0]
    if kind == "i":
        n = layout[1]
        return list((int(v) & ((1 << (8 * n)) - 1)).to_bytes(n, "little"))
    if kind == "f":
        return list(struct.pack("<d", v)) if layout[1] == 8 else extended_bytes(v)
    if kind == "A":
        out: list[int] = []
        for x in v:
            out += to_bytes(layout[1], x)
        return out
    _, fields, offsets, size = layout
    rec = [0] * size
    for part, at, x in zip(fields, offsets, v, strict=True):
        for i, byte in enumerate(to_bytes(part, x), at):
            rec[i] |= byte  # the arms of a variant part overlap: an arm never written is zeros
    return rec


def extended_bytes(x: float) -> list[int]:
    """x as an x87 80-bit extended real in 16 bytes (gm2's LONGREAL on x86-64; zero-padded)."""
    sign = 0x8000 if math.copysign(1.0, x) < 0 else 0
    if x == 0:
        exp, mant = 0, 0
    elif math.isinf(x):
        exp, mant = 0x7FFF, 1 << 63
    elif math.isnan(x):
        exp, mant = 0x7FFF, 3 << 62
    else:
        m, e = math.frexp(abs(x))  # abs(x) = m * 2**e, 0.5 <= m < 1
        exp, mant = e - 1 + 16383, int(m * 2.0**64)
    return list(mant.to_bytes(8, "little") + (sign | exp).to_bytes(2, "little")) + [0] * 6


def str_copy(dst: list, s: str) -> None:
    n = len(dst)
    codes = [ord(c) for c in s[:n]]
    dst[:] = codes + [0] * (n - len(codes))


def to_str(a: list) -> str:
    """An ARRAY OF CHAR as a native procedure sees it: the characters up to the first 0C."""
    try:
        n = a.index(0)
    except ValueError:
        n = len(a)
    return "".join(map(chr, a[:n]))


def case_range(ranges: tuple, v: int, default: int) -> int:
    for lo, hi, target in ranges:
        if lo <= v <= hi:
            return target
    return default


class AddrRef:
    """A pointer variable passed to a VAR ADDRESS formal (PIM: an ADDRESS formal takes every
    pointer type): the procedure reads it as an ADDRESS of what it points to, and what it stores
    becomes a pointer of the variable's own type, checked as f_from_addr checks (k)."""

    __slots__ = ("c", "i", "k")

    def __init__(self, c: Any, i: Any, k: tuple[int, Any, Any, int]):
        self.c, self.i, self.k = c, i, k

    def __getitem__(self, _: int) -> Address | None:
        return f_to_addr(self.c[self.i], self.k[0])

    def __setitem__(self, _: int, a: Address | None) -> None:
        self.c[self.i] = f_from_addr(a, self.k)


class Cell:
    """What a pointer made from ADR of a scalar variable holds: the variable's cell, read and
    written as a pointer's target is (``p^`` is ``target[0]``)."""

    __slots__ = ("c", "i")

    def __init__(self, c: Any, i: Any):
        self.c, self.i = c, i

    def __getitem__(self, _: int) -> Any:
        return self.c[self.i]

    def __setitem__(self, _: int, value: Any) -> None:
        self.c[self.i] = value


CELLS: dict[tuple[int, Any], Cell] = {}  # one Cell a variable: pointers to it compare by identity
CELLS_LIMIT = [4096]


def f_cell(c: Any, i: Any) -> Cell:
    """The Cell of variable c[i], the same one for every ADR of it (pointers are compared by
    identity). Cells no pointer holds any more are let go when there are many."""
    key = (id(c), i)
    cell = CELLS.get(key)
    if cell is None or cell.c is not c:
        if len(CELLS) >= CELLS_LIMIT[0]:
            prune_cells()
        cell = CELLS[key] = Cell(c, i)
    return cell


def prune_cells() -> None:
    for key in list(CELLS):
        cell = CELLS[key]
        if sys.getrefcount(cell) <= 3:  # the dictionary's, cell's and getrefcount's argument's
            del CELLS[key]
    if len(CELLS) >= CELLS_LIMIT[0] // 2:
        CELLS_LIMIT[0] *= 2


class CellList(list):
    """A one-byte variable (BYTE, CHAR) given to a VAR ARRAY OF BYTE formal: a list of its one
    element that writes every store through to the variable's cell."""

    __slots__ = ("c", "i")
    c: Any  # the variable's container and index, as a reference holds them
    i: Any

    def __setitem__(self, k: Any, v: Any) -> None:
        list.__setitem__(self, k, v)
        self.c[self.i] = list.__getitem__(self, 0)


def f_cell_list(c: Any, i: Any) -> CellList:
    cells = CellList([c[i]])
    cells.c, cells.i = c, i
    return cells


class Ref:
    """A scalar VAR argument of a native procedure."""

    __slots__ = ("c", "i")

    def __init__(self, c: list, i: int):
        self.c, self.i = c, i

    def get(self) -> Any:
        return self.c[self.i]

    def set(self, value: Any) -> None:
        self.c[self.i] = value


class CharRef(Ref):
    """A VAR CHAR argument: natives see str, the VM keeps character codes."""

    def get(self) -> Any:
        return chr(self.c[self.i])

    def set(self, value: Any) -> None:
        self.c[self.i] = ord(value) if value else 0


class StrRef:
    """A VAR ARRAY OF CHAR argument: get() the string up to 0C, set() stores with 0C padding."""

    __slots__ = ("a",)

    def __init__(self, a: list):
        self.a = a

    def get(self) -> str:
        return to_str(self.a)

    def set(self, value: str) -> None:
        str_copy(self.a, value)


class ListRef:
    """A VAR array or record argument of a native procedure: the list, changed in place."""

    __slots__ = ("a",)

    def __init__(self, a: list):
        self.a = a

    def get(self) -> list:
        return self.a

    def set(self, value: list) -> None:
        # an array keeps its length: HIGH taken on entry and the translation's bounds rely on it
        if len(value) != len(self.a):
            raise VMFault(f"a library procedure gave {len(value)} elements for an array of {len(self.a)}")
        self.a[:] = value
