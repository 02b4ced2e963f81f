"""Translation of the instructions that carry a Modula-2 runtime check (as gm2's -fsoft-check-all):
whole-number overflow, division by zero, array indices, subranges, set elements, NIL, TRUNC.

The check is an inline test on the fast path (``if t > 1073741823 or t < -1073741823: f_wide(...)``);
the function it calls when the test fails (vm/support.py) raises the runtime error. A check whose
operand is a constant known to pass is left out, and the overflow checks of a chain like ``r + c - 1``
whose result is an index are written in the failing branch of the index test, which implies them."""

from __future__ import annotations

from april_lang.ast import Pos
from april_lang.vm.emitter import Emitter, Pending
from april_lang.vm.support import RANGES

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

INFINITE = 2**63
FAST = 2**30 - 1  # the largest magnitude of a one-digit int of CPython


class CheckOps(Emitter):
    """Checked arithmetic, indexing, dereferencing and range checks."""

    def checked(self, expr: str, kind: str, side: str = "both", chained: Pending | None = None) -> None:
        """The result in a temporary, checked against the kind's range; side "high" or "low" when
        the result cannot leave it on the other side (its operands are in range). The check is held
        back (``self.pending``) for an index or range test that can stand for it; chained, the
        checks held back of this operation's operand, which this one continues."""
        if side == "none":
            self.push(f"({expr})")  # nothing to check: the expression itself, no temporary
            return
        t = self.temp(expr)
        if kind not in RANGES:
            self.push(t)
            return
        lo, hi = RANGES[kind]
        # the inline test admits |t| < 2**30 (one-digit ints: CPython's fast compare); f_wide looks
        # at what is past that window
        wlo, whi = max(lo, -FAST), min(hi, FAST)
        fail = f"f_wide({kind!r}, {t})" if (wlo, whi) != (lo, hi) else f"f_overflow({kind!r}, {t})"
        if side == "high":
            test = f"if {t} > {whi}: {fail}"
        elif side == "low":
            test = f"if {t} < {wlo}: {fail}"
        else:
            test = f"if {t} > {whi} or {t} < {wlo}: {fail}"
        own = (self.indent, test, self.pos)
        if chained is None:
            self.pending = Pending(t, [(kind, 0)], [own])
        else:
            self.pending = Pending(t, [*chained.values, (kind, 0)], [*chained.lines, own])
        self.push(t)

    def binop(self, sym: str, kind: str) -> None:
        y = self.pop()
        x = self.pop()
        if kind == "R":
            self.push(f"({x} {sym} {y})")
            return
        # With a literal operand n >= 0: x + n >= x and x - n <= x; a CARDINAL times n stays >= 0.
        side = "both"
        result = None
        held = self.pending is not None and self.pending.final == x  # x's own check not yet made
        if sym in "+-" and y.isdigit() and x in self.facts and kind in RANGES:
            lo, hi = self.facts[x]
            if not held:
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
        chained = None
        if side != "none" and sym in "+-" and y.isdigit() and held and self.pending is not None:
            # x's checks held back go on with this one: the result is x + n, x is the result - n
            chained, self.pending = self.pending, None
            d = int(y) if sym == "+" else -int(y)
            chained = Pending(x, [(k, v + d) for k, v in chained.values], chained.lines)
        self.checked(f"{x} {sym} {y}", kind, side, chained)
        if result is not None and side != "none":
            self.facts[self.stack[-1]] = result  # the exact value (before its check)

    def test_standing_for(self, e: str, lo: int, hi: int) -> list[tuple[int, str, Pos]] | None:
        """The checks held back of e when the test lo <= e <= hi implies them all: each value of the
        chain, e - d, then lies within its kind's range. They go into the failing branch of that
        test, in their order, before its own error: a failure is reported as before."""
        pending = self.pending
        if pending is None or pending.final != e:
            return None
        if any(not RANGES[k][0] <= lo - d or not hi - d <= RANGES[k][1] for k, d in pending.values):
            return None
        self.pending = None
        return pending.lines

    def guarded(self, test: str, fail: str, held: list[tuple[int, str, Pos]] | None) -> None:
        """``if test: fail``, or with checks held back, ``if test:`` and those checks then fail."""
        if held is None:
            self.line(f"if {test}: {fail}")
            return
        self.line(f"if {test}:")
        for indent, text, pos in held:
            self.lines.append("    " * (self.indent + 1 + indent - held[0][0]) + text)
            self.positions.append(pos)
        self.indent += 1
        self.line(fail)
        self.indent -= 1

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
        fail = f"f_index({i}, {lo}, {hi})"
        held = self.test_standing_for(i, max(lo, low), min(hi, high))
        if low < lo and high > hi:
            self.guarded(f"{i} < {lo} or {i} > {hi}", fail, held)
        elif low < lo:
            self.guarded(f"{i} < {lo}", fail, held)  # known not above hi
        elif high > hi:
            self.guarded(f"{i} > {hi}", fail, held)  # known not below lo
        elif held is not None:
            pass  # known within [lo..hi]: so are the values of the chain, their checks cannot fail
        return i if lo == 0 else f"{i} - {lo}" if lo > 0 else f"{i} + {-lo}"

    def open_index(self) -> tuple[str, str]:
        i = self.pop_atom()
        arr = self.pop_atom()
        high = self.high(arr)
        self.line(f"if {i} < 0 or {i} > {high}: f_index({i}, 0, {high})")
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
        self.line(f"if {e} < {a} or {e} > {b}: f_range({e}, {a}, {b})")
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
        low, high = self.facts.get(v, (-INFINITE, INFINITE))
        held = self.test_standing_for(v, max(a, low), min(b, high))
        if low < a or high > b:
            self.guarded(f"{v} < {a} or {v} > {b}", f"f_range({v}, {a}, {b})", held)
        self.push(v)

    def op_TRUNC(self, a: Any, b: Any) -> None:
        self.push(self.temp(f"trunc({self.pop()})"))
