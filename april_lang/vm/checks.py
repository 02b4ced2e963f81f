"""Translation of the instructions that carry a Modula-2 runtime check (as gm2's -fsoft-check-all):
whole-number overflow, division by zero, array indices, subranges, set elements, NIL, TRUNC.

The check is an inline test on the fast path (``if not lo <= t <= hi: f_overflow(...)``); the
function it calls when the test fails (vm/support.py) raises the runtime error. A check whose
operand is a constant known to pass is left out."""

from __future__ import annotations

from april_lang.vm.emitter import Emitter
from april_lang.vm.support import RANGES

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

INFINITE = 2**63


class CheckOps(Emitter):
    """Checked arithmetic, indexing, dereferencing and range checks."""

    def checked(self, expr: str, kind: str, side: str = "both") -> None:
        """The result in a temporary, checked against the kind's range; side "high" or "low" when
        the result cannot leave it on the other side (its operands are in range)."""
        if side == "none":
            self.push(f"({expr})")  # nothing to check: the expression itself, no temporary
            return
        t = self.temp(expr)
        if kind in RANGES:
            lo, hi = RANGES[kind]
            if side == "high":
                self.line(f"if {t} > {hi}: f_overflow({kind!r}, {t})")
            elif side == "low":
                self.line(f"if {t} < {lo}: f_overflow({kind!r}, {t})")
            else:
                self.line(f"if not {lo} <= {t} <= {hi}: f_overflow({kind!r}, {t})")
        self.push(t)

    def binop(self, sym: str, kind: str) -> None:
        y = self.pop()
        x = self.pop()
        if kind == "R":
            self.push(f"({x} {sym} {y})")
            return
        # With a literal operand n >= 0: x + n >= x and x - n <= x; a CARDINAL times n stays >= 0.
        side = "both"
        if sym in "+-" and y.isdigit() and x in self.facts and kind in RANGES:
            lo, hi = self.facts[x]
            lo, hi = max(lo, RANGES[kind][0]), min(hi, RANGES[kind][1])  # x itself is in range
            result = (lo + int(y), hi + int(y)) if sym == "+" else (lo - int(y), hi - int(y))
            if RANGES[kind][0] <= result[0] and result[1] <= RANGES[kind][1]:
                side = "none"  # the bounds known of x say it cannot overflow
        if side == "none":
            pass
        elif sym == "+" and (y.isdigit() or x.isdigit()):
            side = "high"
        elif sym == "-" and y.isdigit():
            side = "low"
        elif sym == "*" and kind == "C" and (y.isdigit() or x.isdigit()):
            side = "high"
        self.checked(f"{x} {sym} {y}", kind, side)

    def op_ADD(self, a: str, b: Any) -> None:
        self.binop("+", a)

    def op_SUB(self, a: str, b: Any) -> None:
        self.binop("-", a)

    def op_MUL(self, a: str, b: Any) -> None:
        self.binop("*", a)

    def divisor(self) -> tuple[str, bool]:
        y = self.pop_atom()
        positive = y.isdigit() and int(y) > 0
        if not positive:
            self.line(f"if {y} == 0: f_divzero()")
        return y, positive

    def op_DIV(self, a: str, b: Any) -> None:
        y, positive = self.divisor()
        x = self.pop()
        if positive:
            self.push(self.temp(f"{x} // {y}"))
        else:
            x = x if self.atom(x) else self.temp(x)
            self.checked(f"{x} // {y} if {y} > 0 else m2_div({x}, {y})", a)

    def op_MOD(self, a: str, b: Any) -> None:
        y, positive = self.divisor()
        x = self.pop()
        self.push(self.temp(f"{x} % {y}" if positive else f"{x} % abs({y})"))

    def op_RDIV(self, a: Any, b: Any) -> None:
        y = self.pop_atom()
        x = self.pop()
        self.line(f"if {y} == 0: f_divzero()")
        self.push(f"({x} / {y})")

    def op_NEG(self, a: str, b: Any) -> None:
        x = self.pop()
        if a == "R":
            self.push(f"(-{x})")
        else:
            self.checked(f"-{x}", a)

    def op_ABS(self, a: str, b: Any) -> None:
        x = self.pop()
        if a == "R":
            self.push(f"abs({x})")
        else:
            self.checked(f"abs({x})", a)

    def checked_index(self, lo: int, hi: int) -> str:
        i = self.pop_atom()
        if i.lstrip("-").isdigit() and lo <= int(i) <= hi:
            return str(int(i) - lo)
        low, high = self.facts.get(i, (-INFINITE, INFINITE))
        if low < lo and high > hi:
            self.line(f"if not {lo} <= {i} <= {hi}: f_index({i}, {lo}, {hi})")
        elif low < lo:
            self.line(f"if {i} < {lo}: f_index({i}, {lo}, {hi})")  # known not above hi
        elif high > hi:
            self.line(f"if {i} > {hi}: f_index({i}, {lo}, {hi})")  # known not below lo
        return i if lo == 0 else f"{i} - {lo}" if lo > 0 else f"{i} + {-lo}"

    def open_index(self) -> tuple[str, str]:
        i = self.pop_atom()
        arr = self.pop_atom()
        high = self.high(arr)
        self.line(f"if not 0 <= {i} <= {high}: f_index({i}, 0, {high})")
        return arr, i

    def op_INDEX(self, a: int, b: int) -> None:
        i = self.checked_index(a, b)
        arr = self.pop()
        self.push(f"{arr}[{i}]")

    def op_INDEX_OPEN(self, a: Any, b: Any) -> None:
        arr, i = self.open_index()
        self.push(f"{arr}[{i}]")

    def op_REF_INDEX(self, a: int, b: int) -> None:
        i = self.checked_index(a, b)
        arr = self.pop_atom()
        self.push(arr)
        self.push(i if self.atom(i) else self.temp(i))

    def op_REF_INDEX_OPEN(self, a: Any, b: Any) -> None:
        arr, i = self.open_index()
        self.push(arr)
        self.push(i)

    def op_DEREF(self, a: Any, b: Any) -> None:
        p = self.pop_atom()
        self.line(f"if {p} is None: f_nil()")
        self.push(p)

    def op_REF_DEREF(self, a: Any, b: Any) -> None:
        self.op_DEREF(a, b)
        self.push("0")

    def set_elem(self, a: int, b: int) -> tuple[str, str]:
        e = self.pop_atom()
        s = self.pop()
        self.line(f"if not {a} <= {e} <= {b}: f_range({e}, {a}, {b})")
        return s, (e if a == 0 else f"({e} - {a})")

    def op_INCL(self, a: int, b: int) -> None:
        s, off = self.set_elem(a, b)
        self.push(f"({s} | (1 << {off}))")

    def op_EXCL(self, a: int, b: int) -> None:
        s, off = self.set_elem(a, b)
        self.push(f"({s} & ~(1 << {off}))")

    def op_SET_RANGE(self, a: int, b: int) -> None:
        hi = self.pop()
        lo = self.pop()
        s = self.pop()
        self.push(self.temp(f"set_range({s}, {lo}, {hi}, {a}, {b})"))

    def op_CHECK(self, a: int, b: int) -> None:
        v = self.pop_atom()
        if v.lstrip("-").isdigit() and a <= int(v) <= b:
            self.push(v)
            return
        self.line(f"if not {a} <= {v} <= {b}: f_range({v}, {a}, {b})")
        self.push(v)

    def op_TRUNC(self, a: Any, b: Any) -> None:
        self.push(self.temp(f"trunc({self.pop()})"))
