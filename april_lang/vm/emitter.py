"""The translator's working state: the generated lines with the APRIL position of each, and the
operand stack simulated at translation time.

Each entry of the symbolic stack is a Python expression (``v3``, ``G[2]``, ``(t4 + 1)``); a load
pushes an expression and an operator combines the expressions it pops, so that a statement becomes
one line of host code. Expressions that a store could change are evaluated into temporaries
(``flush``) before the store; at the end of a basic block the stack is spilled into ``s0``, ``s1``,
... where the next block expects it.
"""

from __future__ import annotations

import math
import re

from april_lang.chunk import Code, Program
from april_lang.position import Pos
from april_lang.record import record
from april_lang.vm.support import is_flat

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any


# the host locals only the code being translated stores into: its own locals and the body's
# private globals
HOST_LOCAL = re.compile(r"[vg]\d+")
TEMP = re.compile(r"t\d+")
NAME = re.compile(r"[A-Za-z_]\w*")


def operands(expr: str) -> set[str]:
    """The names an expression reads."""
    return set(NAME.findall(expr))


# an expression that reads no memory, given it has no "[": names, literals, operators, conversions
PURE = re.compile(r"[\w\s.+\-*/%<>=!&|^~(),]*")
CALL = re.compile(r"(\w+)\(")
PURE_FUNCTIONS = frozenset(["float", "int", "chr", "abs", "ord"])  # (to_str and len read a list)


UNKNOWN = (-(2**63), 2**63)
# host locals given their value on entry and never changed: an open array's HIGH, an enclosing
# procedure's array or record, a VAR parameter's list and index
FIXED_ON_ENTRY = re.compile(r"h\d+|u\d+_\d+|[cx]\d+")


def array_length(k: Any) -> int:
    """The longest list a constant makes an array of: a string argument (its characters and 0C),
    a template (shape, value) of an array or a record, and the arrays nested in it."""
    if isinstance(k, str):
        return len(k) + 1
    if not (isinstance(k, tuple) and len(k) == 2 and isinstance(k[0], tuple) and isinstance(k[1], list)):
        return 0
    return nested_length(k[0], k[1])


def nested_length(shape: Any, value: Any) -> int:
    if shape is None or not isinstance(value, list):
        return 0
    kind, inner = shape
    if kind == "A":
        return max(len(value), nested_length(inner, value[0]) if inner is not None and value else 0)
    return max([0, *(nested_length(s, v) for s, v in zip(inner, value, strict=False))])


def is_atom(e: str) -> bool:
    """Entries of the symbolic stack that no store can change: temporaries and literals."""
    if e[0] == "t" and e[1:].isdigit():
        return True
    if e[0] == "s" and e[1:].isdigit():
        return True
    if FIXED_ON_ENTRY.fullmatch(e):
        return True
    if e in ("None", "True", "False", "L", "G", "S"):
        return True
    try:
        float(e)
        return True
    except ValueError:
        return e.startswith("K[") and e.endswith("]") and e[2:-1].isdigit()


def fixed_enclosing_aggregates(prog: Program, code: Code) -> set[tuple[int, int]]:
    """(depth, slot) of the arrays and records of the procedures enclosing code that no instruction
    stores into as a whole (a value array parameter, a VAR one, a local array or record)."""
    out: set[tuple[int, int]] = set()
    outer: Code | None = code
    for depth in range(1, code.level):
        assert outer is not None
        name, level = outer.name.rpartition(".")[0], outer.level - 1
        outer = next((c for c in prog.codes if c.name == name and c.level == level), None)
        if outer is None or outer.level < 1:
            break
        stored = {a for op, a, _ in outer.instrs if op in ("STORE_L", "REF_L")}
        for slot in range(outer.nslots):
            kind = outer.params[slot] if slot < len(outer.params) else None
            aggregate = kind in ("agg", "aggref") or outer.local_inits.get(slot, ("", None))[0] == "agg"
            if aggregate and slot not in stored:
                out.add((depth, slot))
    # nested procedures may store into an enclosing variable too
    for other in prog.codes:
        for op, a, b in other.instrs:
            if op in ("STORE_UP", "REF_UP"):
                out.discard((a - (other.level - code.level), b))
    return out


@record
class Pending:
    """The overflow checks of a chain of whole-number operations, held back so that the test of the
    index (or subrange) the chain's result goes into can stand for them: ``t1 = r - c; t2 = t1 + 9``
    then ``a[t2]`` of an ARRAY [0..18]. values are (kind, d): a result of the chain, final - d, that
    must lie in the kind's range; lines are the checks as (indent, text, position), in their order."""

    final: str
    values: list[tuple[str, int]]
    lines: list[tuple[int, str, Pos]]


class Emitter:
    """Lines of one generated function, and the symbolic operand stack."""

    def __init__(
        self,
        prog: Program,
        index: int,
        filename: str,
        private: frozenset[int] = frozenset(),
        budget: bool = False,
    ):
        self.prog = prog
        # --max-instructions: each loop pass and each call charges its instructions to BUDGET
        self.budget = budget
        # globals only this code uses, never by reference: held in host locals g<slot> (the
        # program's body, whose variables are globals no procedure may touch)
        self.private = private
        self.private_used: set[int] = set()
        self.index = index
        self.code: Code = prog.codes[index]
        self.filename = filename
        self.lines: list[str] = []
        self.positions: list[Pos | None] = []  # per generated line (0-based)
        self.stack: list[str] = []
        self.ntemps = 0
        self.indent = 1
        self.pos: Pos = self.code.end_pos
        self.uses_g = False
        # host locals no instruction of the code stores into (parameters that are never assigned,
        # arrays and records passed by reference): as unchangeable as temporaries
        stored = {a for op, a, _ in self.code.instrs if op in ("STORE_L", "REF_L")}
        self.fixed = {f"v{slot}" for slot in range(self.code.nslots) if slot not in stored}
        # open arrays passed in parameters: their HIGH, computed once on entry
        self.highs = {
            f"v{slot}": f"h{slot}"
            for slot, kind in enumerate(self.code.params)
            if kind in ("agg", "aggref") and f"v{slot}" in self.fixed and slot not in self.code.addressed
        }
        self.highs_used: set[str] = set()
        # arrays and records of enclosing procedures: the list a slot holds never changes once the
        # procedure has begun (assignment copies into it), so it is fetched once on entry
        self.fixed_ups = fixed_enclosing_aggregates(prog, self.code)
        self.ups_used: set[tuple[int, int]] = set()
        # bounds known where the code being written runs: fixed host local -> (lowest, highest)
        self.facts: dict[str, tuple[int, int]] = {}
        # bounds learnt by the checks the code being written has passed, of host locals the code
        # stores into (a store forgets them; structured.py carries them from block to block where
        # no store can come between): name -> (lowest, highest), and the open arrays whose HIGH
        # bounds the name (an index check of v[i] passed: 0 <= i <= HIGH(v))
        self.flow_facts: dict[str, tuple[int, int]] = {}
        self.flow_highs: dict[str, frozenset[str]] = {}
        # whole-number operations already computed into a temporary, whose operands have not changed
        # since: "v0 + v1" -> ("t2", the part of the function it is in); a store forgets those it
        # changes
        self.flow_exprs: dict[str, tuple[str, int]] = {}
        self.constant_slots: dict[str, str] = {}  # host locals whose loads are a literal
        self.pending: Pending | None = None  # checks not yet written (checks.py)
        self.longest: int | None = None  # longest_array, once asked
        # where the translation is: the instruction, the block, the stack depth each block expects
        self.at = 0
        self.current = 0
        self.starts: list[int] = []
        self.multi = False  # more than one block
        self.reachable: set[int] = set()  # the blocks control can reach
        self.cuts: list[int] = []  # body lines where a new part of a long function starts
        self.entry_depth: dict[int, int] = {0: 0}
        self.structured = False  # nested if/while (structured.py), else flat (flat.py)
        self.exit: tuple[Any, ...] | None = None  # where the block's jump goes (structured)
        self.region: tuple[int, int] | None = None  # the loop being written (flat)

    def instr(self, i: int, op: str, a: Any, b: Any) -> None:
        self.at = i
        handler = getattr(self, "op_" + op)
        handler(a, b)

    def atom(self, e: str) -> bool:
        """An entry of the symbolic stack that no store can change."""
        return is_atom(e) or e in self.fixed

    def high(self, arr: str) -> str:
        """HIGH of an open array: a host local for a parameter, else from its length."""
        if arr in self.highs:
            self.highs_used.add(arr)
            return self.highs[arr]
        return f"(len({arr}) - 1)"

    def charge(self, n: int) -> None:
        """Count n instructions against --max-instructions (only written when it is given)."""
        if self.budget:
            self.line(f"BUDGET -= {max(n, 1)}")
            self.line("if BUDGET < 0: f_budget()")

    def line(self, text: str) -> None:
        if self.pending is not None:
            self.settle()
        self.lines.append("    " * self.indent + text)
        self.positions.append(self.pos)

    def settle(self) -> None:
        """Write the checks held back: each where it was made (right after its operation, nothing
        has been written since but the chain's own operations, which cannot fail)."""
        pending, self.pending = self.pending, None
        for indent, text, pos in pending.lines if pending is not None else ():
            self.lines.append("    " * indent + text)
            self.positions.append(pos)

    def temp(self, expr: str) -> str:
        self.ntemps += 1
        name = f"t{self.ntemps}"
        known = self.known(expr)
        if known != UNKNOWN:
            self.facts[name] = known  # what is known of a variable holds for its copy
        self.line(f"{name} = {expr}")
        return name

    def known(self, e: str) -> tuple[int, int]:
        """The bounds known of the value of e where the code being written runs."""
        lo, hi = self.facts.get(e, UNKNOWN)
        if e in self.flow_facts:
            flo, fhi = self.flow_facts[e]
            lo, hi = max(lo, flo), min(hi, fhi)
        return lo, hi

    def learn(self, name: str, bounds: tuple[int, int], highs: frozenset[str] = frozenset()) -> None:
        """A check on a host local has passed (or a value of known bounds was stored in it)."""
        if HOST_LOCAL.fullmatch(name) is None and TEMP.fullmatch(name) is None:
            return
        lo, hi = self.flow_facts.get(name, UNKNOWN)
        self.flow_facts[name] = (max(lo, bounds[0]), min(hi, bounds[1]))
        if highs:
            self.flow_highs[name] = self.flow_highs.get(name, frozenset()) | highs

    def forget(self, name: str) -> None:
        self.flow_facts.pop(name, None)
        self.flow_highs.pop(name, None)
        for expr in [e for e in self.flow_exprs if name in operands(e)]:
            del self.flow_exprs[expr]

    def longest_array(self) -> int:
        """The most elements an array of the program can have: every array is a copy of a template
        of its constants or a string constant's characters (and 0C); copies keep the length."""
        if self.longest is None:
            self.longest = max([2, *(array_length(k) for k in self.prog.constants)])
        return self.longest

    def push(self, e: str) -> None:
        if len(e) > 240:
            e = self.temp(e)  # keep generated expressions well inside the host parser's nesting limit
        self.stack.append(e)

    def pop(self) -> str:
        return self.stack.pop()

    def pop_atom(self) -> str:
        """The top entry as something that can be read more than once: a host local of this code
        stays itself (only its own stores change it, and they flush the stack first)."""
        e = self.stack.pop()
        return e if self.atom(e) or HOST_LOCAL.fullmatch(e) else self.temp(e)

    def flush(self, stored: str | None = None) -> None:
        """Evaluate pending loads now, before a statement that may store: the entries that read the
        host local stored (its name), or for a store elsewhere or a call (stored None) the entries
        that read memory (a list, the frame, the globals); an expression of host locals and
        literals only is left as it is."""
        for i, e in enumerate(self.stack):
            if self.atom(e):
                continue
            if stored is None:
                calls = CALL.findall(e)
                changed = "[" in e or not PURE.fullmatch(e) or any(f not in PURE_FUNCTIONS for f in calls)
            else:
                changed = re.search(rf"\b{stored}\b", e) is not None
            if changed:
                self.stack[i] = self.temp(e)

    def spill(self) -> None:
        """At a block's end: the stack goes into s0, s1, ... where the next block expects it."""
        for i, e in enumerate(self.stack):
            if e != f"s{i}":
                self.line(f"s{i} = {e}")
        self.stack = [f"s{i}" for i in range(len(self.stack))]

    def const(self, k: int) -> str:
        v = self.prog.constants[k]
        if v is None or isinstance(v, bool):
            return repr(v)
        if isinstance(v, int):
            return repr(v) if v >= 0 else f"({v})"
        if isinstance(v, float) and math.isfinite(v):
            return repr(v) if v >= 0 else f"({v!r})"
        return f"K[{k}]"

    def local(self, slot: int) -> str:
        if slot in self.code.addressed or self.code.level == 0:
            return f"L[{slot + 1}]" if self.code.level else f"G[{slot}]"
        return f"v{slot}"

    def frame(self, depth: int) -> str:
        return "S" + "[0]" * (depth - 1)

    def glob(self, slot: int) -> str:
        self.uses_g = True
        if slot in self.private:
            self.private_used.add(slot)
            return f"g{slot}"
        return f"G[{slot}]"

    def fresh(self, k: int) -> str:
        shape, _ = self.prog.constants[k]
        return f"K[{k}][1][:]" if is_flat(shape) else f"deep_copy(K[{k}][0], K[{k}][1])"

    def fname(self, index: int) -> str:
        return f"P{index}"
