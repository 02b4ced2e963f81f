"""The structured translation: the blocks as nested Python ``if`` and ``while`` statements, from the
dominator tree of structure.py, in the manner of Ramsey's "Beyond Relooper" (ICFP 2022).

A block reached from one block only is written inline where it is reached; a join (reached from
several) is written after the code of the block that dominates it, and is tested for (``if pc ==
j``) only where control may also be going somewhere else; a loop is a ``while True`` whose back
edge is ``continue`` and whose exits are ``break`` with pc set to where they go, the blocks after
it written after the ``while``. Whatever does not fit raises Unstructured (the flat translation
is used instead).
"""

from __future__ import annotations

import re

from april_lang.opcodes import TERMINATORS
from april_lang.vm.bounds import INFINITE, FlowBounds
from april_lang.vm.control import ControlOps
from april_lang.vm.structure import Flow

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

# A long body is written as several host functions of about this many lines, each ending in a tail
# call of the next: the host compiler's memory grows with the size of one function (a 200,000-line
# function takes it past 600 MB), so it stays bounded per part.
PART_LINES = 2000
MAX_LOOP_NESTING = 16  # the host allows 20 statically nested blocks
MAX_INDENT = 80  # and 100 levels of indentation

LITERAL_INT = re.compile(r"\d+|\(-\d+\)")
BOUND = re.compile(r"\(([vg]\d+) (<|<=|>|>=|==|!=) (-?\d+|[vg]\d+)\)")


class Unstructured(Exception):
    """The flow does not fit nested if/while statements: the code is translated flat."""


class StructuredFlow(ControlOps, FlowBounds):
    """Blocks as nested if/while."""

    def structured_body(self, flow: Flow) -> None:
        self.structured = True
        self.flow = flow
        self.loop_stack: list[int] = []  # headers of the enclosing while loops, innermost last
        self.loop_exits: list[set[int]] = []  # the targets each leaves to with break
        # header -> blocks dominated from inside its loop but outside it, written after its while
        self.deferred: dict[int, list[int]] = {}
        self.placed: set[int] = set()  # blocks with no successor written inline inside a loop
        self.constant_slots = self.slots_set_once(flow)
        self.counters = self.for_counters(flow)  # loop header -> (counter name, (lowest, highest))
        self.bounded: set[str] = set()  # counters of the loops being written: facts may be known
        # what the checks passed at the end of each block written tell (flow_facts, flow_highs)
        self.exit_facts: dict[int, tuple[dict, dict, dict]] = {}
        self.edge_facts: dict[int, dict[str, tuple[int, int]]] = {}  # a branch's test, on its only way in
        self.stores = self.block_stores(flow)
        self.flow_preds = self.all_preds(flow)
        # FOR loops written as host for loops (not under --max-instructions, which charges a pass
        # where the while loop's back edge is)
        self.ranges = self.range_loops(flow) if not self.budget else {}
        self.range_steps = {s2: h for h, (_, _, _, s2, _) in self.ranges.items()}
        if self.tree(0):
            raise Unstructured("control falls off the function")

    def tree(self, x: int) -> set[int]:
        """Write block x and the blocks it dominates; returns the blocks control may go on to
        after the written code (with pc set to the one it goes to)."""
        flow = self.flow
        if x not in flow.loops:
            return self.node_within(x, [c for c in flow.children[x] if flow.is_join(c)])
        body = flow.loops[x]
        if len(self.loop_stack) >= MAX_LOOP_NESTING:
            raise Unstructured("loops nested too deep for the host")
        self.pos = self.code.positions[x]
        saved_facts, saved_bounded = dict(self.facts), set(self.bounded)
        if x in self.counters:
            # the counter stays within [start, limit] all through its loop (its test is in the header)
            counter, bounds = self.counters[x]
            self.bounded.add(counter)
            self.facts[counter] = bounds
        if x in self.ranges:
            counter, limit, k, _, _ = self.ranges[x]
            self.line(
                f"for {counter} in range({counter}, {limit} + 1):"
                if k > 0
                else f"for {counter} in range({counter}, {limit} - 1, -1):"
            )
            # the header's test, which the range makes: the counter is not past the limit
            lo, hi = (
                (int(limit.strip("()")), int(limit.strip("()")))
                if LITERAL_INT.fullmatch(limit)
                else self.inherited(x)[0].get(limit, (-INFINITE, INFINITE))
            )
            start_lo, start_hi = self.facts[counter]
            self.facts[counter] = (start_lo, min(start_hi, hi)) if k > 0 else (max(start_lo, lo), start_hi)
        else:
            self.line("while True:")
        self.indent += 1
        self.loop_stack.append(x)
        self.loop_exits.append(set())
        fall = self.node_within(x, [c for c in flow.children[x] if c in body and flow.is_join(c)])
        if any(t in body and t != x for t in fall):
            raise Unstructured("a block of the loop is not placed")
        out = fall - {x}  # falling off the body's end is back to the header: the while does it
        if out:
            self.line(f"if pc != {x}: break" if x in fall else "break")
        exits = self.loop_exits.pop() | out
        self.loop_stack.pop()
        self.facts, self.bounded = saved_facts, saved_bounded
        self.indent -= 1
        if x in self.ranges:
            exit_ = self.ranges[x][4]
            self.line("else:")  # the range has run out: where the header's or the last pass's test goes
            self.line(f"    pc = {exit_}")
            exits.add(exit_)
        after = [c for c in flow.children[x] if c not in body] + self.deferred.pop(x, [])
        return self.sequence(exits, sorted(dict.fromkeys(after), key=flow.rpo.index))

    def node_within(self, x: int, joins: list[int]) -> set[int]:
        return self.sequence(self.block_code(x), joins)

    def sequence(self, fall: set[int], joins: list[int]) -> set[int]:
        """Write the joins (in reverse postorder) after code that goes on to the blocks fall: a join
        is tested for (``if pc == j``) unless it is the only place control can go."""
        joins = list(joins)
        while joins:
            y = joins.pop(0)
            if y in self.placed:
                continue
            outer = next((h for h in self.loop_stack if y not in self.flow.loops[h]), None)
            if outer is not None:
                self.deferred.setdefault(outer, []).append(y)  # reached by break, after that loop
                continue
            if y not in fall:
                raise Unstructured(f"block {y} is not reached where it is placed")
            self.pos = self.code.positions[y]
            if fall == {y} and not joins and y not in self.flow.loops:
                if self.indent == 1 and not self.loop_stack and self.entry_depth.get(y, 0) == 0:
                    if len(self.lines) - (self.cuts[-1] if self.cuts else 0) >= PART_LINES:
                        self.cuts.append(len(self.lines))  # a new part of the function starts here
                # the last join, and control can only go there: write it here and go on with its
                # own joins (a long run of IF statements is a chain of joins: no recursion)
                fall = self.block_code(y)
                joins = [c for c in self.flow.children[y] if self.flow.is_join(c)]
                continue
            if fall == {y}:
                fall = self.tree(y)
                continue
            self.line(f"if pc == {y}:")
            self.indent += 1
            fall = (fall - {y}) | self.tree(y)
            self.indent -= 1
        return fall

    def block_code(self, x: int) -> set[int]:
        flow = self.flow
        if self.indent > MAX_INDENT:
            raise Unstructured("nested too deep for the host")
        self.stack = [f"s{i}" for i in range(self.entry_depth.get(x, 0))]
        self.flow_facts, self.flow_highs, self.flow_exprs = self.inherited(x)
        self.current = x
        self.exit: tuple[Any, ...] | None = None
        end = flow.end[x]
        if x in self.ranges or x in self.range_steps:
            # a FOR loop's header test and its step: the host's for statement does both
            self.exit_facts[x] = (self.flow_facts, self.flow_highs, self.flow_exprs)
            return self.branch(x, x + 4 if x in self.ranges else self.range_steps[x])
        last_pass = end in self.range_steps
        if last_pass:
            end -= 4  # the last-pass test (counter = limit): the range ends there
        for i in range(x, end):
            op, a, b = self.code.instrs[i]
            self.pos = self.code.positions[i]
            self.instr(i, op, a, b)
        self.settle()  # checks held back stay within their block
        self.exit_facts[x] = (self.flow_facts, self.flow_highs, self.flow_exprs)
        exit_, self.exit = self.exit, None
        if last_pass:
            if self.stack:
                raise Unstructured("a value on the stack at a FOR loop's step")
            return self.branch(x, end + 4)
        if exit_ is None:
            if self.code.instrs[end - 1][0] in TERMINATORS:
                return set()
            if end >= len(self.code.instrs):
                self.line("return")
                return set()
            self.spill()
            self.entry_depth[end] = len(self.stack)
            return self.branch(x, end)
        if exit_[0] == "jump":
            return self.branch(x, exit_[1])
        if exit_[0] == "cond":
            _, cond, yes, no = exit_
            if yes == no:
                return self.branch(x, yes)
            self.line(f"if {cond}:")
            self.indent += 1
            fall = self.branch_knowing(x, yes, cond, True)
            self.indent -= 1
            if not fall:
                # the if's branch never goes on (break, continue, return): no else needed
                return self.branch_knowing(x, no, cond, False)
            self.line("else:")
            self.indent += 1
            start = len(self.lines)
            fall |= self.branch_knowing(x, no, cond, False)
            self.indent -= 1
            self.as_elif(start)
            return fall
        fall = set()
        for n, t in enumerate(exit_[1]):
            self.line(f"{'if' if n == 0 else 'elif'} pc == {t}:")
            self.indent += 1
            fall |= self.branch(x, t)
            self.indent -= 1
        return fall

    def as_elif(self, start: int) -> None:
        """``else:`` followed by nothing but one if statement becomes ``elif`` (an ELSIF chain stays
        flat instead of nesting one level per arm)."""
        inner = "    " * (self.indent + 1)
        own = [i for i in range(start, len(self.lines)) if not self.lines[i].startswith(inner + " ")]
        if not own or not self.lines[start].startswith(inner + "if "):
            return
        if any(not self.lines[i].startswith((inner + "elif ", inner + "else:")) for i in own[1:]):
            return
        del self.lines[start - 1], self.positions[start - 1]
        for i in range(start - 1, len(self.lines)):
            self.lines[i] = self.lines[i][4:]
        head = self.lines[start - 1]
        self.lines[start - 1] = head.replace("if ", "elif ", 1)

    def branch_knowing(self, x: int, t: int, cond: str, holds: bool) -> set[int]:
        """branch(x, t) where cond is known to hold (or not): a bound on a host local against a
        literal or another host local of known bounds (``IF n < 2 THEN RETURN n END`` gives n >= 2
        below; ``k > limit`` false gives k <= the highest limit can be), which lets the checks of
        the code that only this branch reaches be left out (checks.py). For a local no instruction
        changes (or a FOR counter) it holds in all the code the branch leads to; for another, at the
        start of t when x is its only way in (then what the flow carries takes it on)."""
        m = BOUND.fullmatch(cond)
        if m is None:
            return self.branch(x, t)
        name, op, other = m.group(1), m.group(2), m.group(3)
        scoped = name in self.fixed or name in self.bounded
        alone = t not in self.flow.loops and self.flow.preds.get(t) == [x]
        if not scoped and not alone:
            return self.branch(x, t)
        if not holds:
            op = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "==": "!=", "!=": "=="}[op]
        k_lo, k_hi = (int(other), int(other)) if other[0] != "v" and other[0] != "g" else self.known(other)
        lo, hi = self.known(name) if not scoped else self.facts.get(name, (-INFINITE, INFINITE))
        lo, hi = {
            "<": (lo, min(hi, k_hi - 1)),
            "<=": (lo, min(hi, k_hi)),
            ">": (max(lo, k_lo + 1), hi),
            ">=": (max(lo, k_lo), hi),
            "==": (max(lo, k_lo), min(hi, k_hi)),
            "!=": (lo, hi),
        }[op]
        if not scoped:
            self.edge_facts[t] = {name: (lo, hi)}
            return self.branch(x, t)
        saved = dict(self.facts)
        self.facts[name] = (lo, hi)
        try:
            return self.branch(x, t)
        finally:
            self.facts = saved

    def branch(self, x: int, t: int) -> set[int]:
        """Control goes from block x to block t."""
        flow = self.flow
        if not flow.is_join(t) and flow.idom[t] == x and not flow.succs[t]:
            self.placed.add(t)
            return self.tree(t)  # a block that ends the function (RETURN) is written where it is reached
        if self.loop_stack:
            inner = self.loop_stack[-1]
            if t not in flow.loops[inner]:
                if t in self.loop_stack:
                    self.charge(flow.end[x] - t)  # back to the header of an outer loop
                self.line(f"pc = {t}")
                self.line("break")
                self.loop_exits[-1].add(t)
                if not flow.is_join(t):  # no join list holds it: written after the loop it leaves
                    outer = next(h for h in self.loop_stack if t not in flow.loops[h])
                    self.deferred.setdefault(outer, []).append(t)
                return set()
            if t == inner:
                self.charge(flow.end[x] - t)
                self.line("continue")
                return set()
        if not flow.is_join(t) and flow.idom[t] == x:
            return self.tree(t)
        self.line(f"pc = {t}")
        return {t}
