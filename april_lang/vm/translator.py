"""The translator: the bytecode of one Code object -> the source of one Python function.

The instructions are cut into basic blocks. A function of one block is straight-line code; one of
several blocks runs them in a ``while True`` loop over a block number ``pc``, and each loop of the
bytecode (the stretch from the target of a backward jump to the jump) becomes a nested ``while``
over its own blocks, so that a hot inner loop dispatches only among its own blocks.

What each instruction becomes is said by the op_NAME methods, by concern: expressions.py (values),
checks.py (what can fail: overflow, indices, ranges, NIL), statements.py (stores and copies),
calls.py; control flow (jumps, CASE, RETURN, HALT) is here.
"""

from __future__ import annotations

from typing import Any

from april_lang.opcodes import JUMPS, TERMINATORS
from april_lang.vm.calls import CallOps
from april_lang.vm.checks import CheckOps
from april_lang.vm.emitter import is_atom
from april_lang.vm.expressions import ExpressionOps
from april_lang.vm.statements import StatementOps
from april_lang.vm.support import is_flat


class Translator(ExpressionOps, CheckOps, StatementOps, CallOps):
    """Bytecode of one Code object -> the source of one Python function."""

    def translate(self) -> str:
        code = self.code
        leaders = {0}
        for i, (op, a, _) in enumerate(code.instrs):
            if op in JUMPS:
                leaders.add(a)
                leaders.add(i + 1)
            elif op in TERMINATORS:
                leaders.add(i + 1)
            elif op == "CASE_JUMP":
                leaders.update(self.case_targets(a))
        leaders = {x for x in leaders if x < len(code.instrs)}
        self.starts = sorted(leaders)
        self.reachable = self.reachable_blocks()
        self.multi = len(self.starts) > 1
        self.entry_depth: dict[int, int] = {0: 0}
        self.regions = self.loop_regions()
        body_start = len(self.lines)
        if self.multi:
            self.line("pc = 0")
            self.line("while True:")
            self.indent = 2
        self.blocks(self.starts, None)
        body = self.lines[body_start:]
        body_pos = self.positions[body_start:]
        self.lines, self.positions = self.lines[:body_start], self.positions[:body_start]
        self.indent = 1
        self.prologue()
        self.lines += body
        self.positions += body_pos
        return "\n".join(self.lines) + "\n"

    def reachable_blocks(self) -> set[int]:
        """The blocks control can reach from the entry (code after a RETURN is not translated)."""
        instrs = self.code.instrs
        end_of = {
            b: (self.starts[n + 1] if n + 1 < len(self.starts) else len(instrs))
            for n, b in enumerate(self.starts)
        }
        seen: set[int] = set()
        todo = [0]
        while todo:
            b = todo.pop()
            if b in seen or b not in end_of:
                continue
            seen.add(b)
            op, a, _ = instrs[end_of[b] - 1]
            if op in JUMPS:
                todo.append(a)
            elif op == "CASE_JUMP":
                todo += self.case_targets(a)
            if op not in TERMINATORS:
                todo.append(end_of[b])
        return seen

    def case_targets(self, k: int) -> list[int]:
        table, ranges, default = self.prog.constants[k]
        return [*table.values(), *(t for _, _, t in ranges), default]

    def loop_regions(self) -> list[tuple[int, int]]:
        """The loops of the code as (first, last) instruction ranges, outer before inner.

        A loop is the stretch from the target of a backward jump to the jump. Each becomes a
        nested ``while`` over its own blocks, so that a hot inner loop dispatches only among
        its own blocks. The compiler's code is structured, so loops nest; if they did not (or
        nest too deep for the host), the code stays one flat dispatch loop."""
        ends: dict[int, int] = {}
        for i, (op, a, _) in enumerate(self.code.instrs):
            if op in JUMPS and a <= i:
                ends[a] = max(ends.get(a, i), i)
        regions = sorted(ends.items(), key=lambda r: (r[0], -r[1]))
        stack: list[tuple[int, int]] = []
        for r in regions:
            while stack and stack[-1][1] < r[0]:
                stack.pop()
            if stack and r[1] > stack[-1][1]:
                return []  # overlapping loops: not structured
            stack.append(r)
            if len(stack) > 8:
                return []  # the host allows only 20 nested blocks
        return regions

    def blocks(self, starts: list[int], region: tuple[int, int] | None) -> None:
        """Emit the blocks of one region (None: the whole function), nested loops inside."""
        n = 0
        while n < len(starts):
            b = starts[n]
            child = next(
                (r for r in self.regions if r[0] == b and r != region and self.inside(r, region)), None
            )
            if child is None:
                end = self.starts[self.starts.index(b) + 1] if b != self.starts[-1] else len(self.code.instrs)
                if b in self.reachable:
                    self.block(b, end, region)
                n += 1
                continue
            inner = [x for x in starts if child[0] <= x <= child[1]]
            self.pos = self.code.positions[b]
            self.line(f"if {child[0]} <= pc <= {child[1]}:")
            self.indent += 1
            self.line("while True:")
            self.indent += 1
            self.blocks(inner, child)
            self.line("break")
            self.indent -= 1
            self.line(f"if pc < {child[0]}: continue")
            self.indent -= 1
            n += len(inner)

    @staticmethod
    def inside(r: tuple[int, int], region: tuple[int, int] | None) -> bool:
        return region is None or (region[0] <= r[0] and r[1] <= region[1])

    def block(self, start: int, end: int, region: tuple[int, int] | None) -> None:
        depth = self.entry_depth.get(start, 0)
        self.stack = [f"s{i}" for i in range(depth)]
        self.current = start
        self.region = region
        base = self.indent
        if self.multi:
            self.pos = self.code.positions[start]
            self.line(f"if pc == {start}:")
            self.indent += 1
        ended = False
        for i in range(start, end):
            op, a, b = self.code.instrs[i]
            self.pos = self.code.positions[i]
            self.instr(i, op, a, b)
            if op in TERMINATORS or (op in JUMPS and op != "JUMP"):
                ended = True
        if not ended:
            if end >= len(self.code.instrs):
                self.line("return")
            else:
                self.goto(end)
        self.indent = base

    def action(self, target: int) -> str:
        """What reaching target from the current block takes: 'fall' (a later block of the same
        loop: the following tests find it), 'continue' (an earlier one) or 'break' (leave the loop)."""
        r = self.region
        if r is not None and not r[0] <= target <= r[1]:
            return "break"
        return "fall" if target > self.current else "continue"

    def goto(self, target: int) -> None:
        self.spill()
        self.entry_depth[target] = len(self.stack)
        self.line(f"pc = {target}")
        act = self.action(target)
        if act != "fall":
            self.line(act)

    def prologue(self) -> None:
        code = self.code
        self.pos = code.end_pos
        args = []
        if code.level >= 2:
            args.append("S")
        for slot, kind in enumerate(code.params):
            if kind == "ref":
                args += [f"c{slot}", f"x{slot}"]
            else:
                args.append(f"v{slot}")
        self.lines.insert(0, f"def {self.fname(self.index)}({', '.join(args)}):")
        self.positions.insert(0, self.pos)
        if self.uses_g or code.level == 0:
            self.line("G = GLOBALS")
        needs_frame = code.level >= 1 and (code.addressed or code.has_nested)
        if needs_frame:
            self.line(f"L = [{'S' if code.level >= 2 else 'None'}] + [None] * {code.nslots}")
        for slot, kind in enumerate(code.params):
            if kind == "agg" and code.local_inits.get(slot):
                _, k = code.local_inits[slot]
                shape = self.prog.constants[k][0]
                copy = f"v{slot}[:]" if is_flat(shape) else f"deep_copy(K[{k}][0], v{slot})"
                self.line(f"v{slot} = {copy}")
            if slot in code.addressed:
                self.line(
                    f"L[{slot + 1}] = (c{slot}, x{slot})" if kind == "ref" else f"L[{slot + 1}] = v{slot}"
                )
        if code.level >= 1:
            for slot, (kind, v) in code.local_inits.items():
                if slot < len(code.params):
                    continue
                if kind == "agg":
                    value = self.fresh(v)
                else:
                    value = repr(v)
                self.line(f"{self.local(slot)} = {value}")

    def instr(self, i: int, op: str, a: Any, b: Any) -> None:
        self.at = i
        handler = getattr(self, "op_" + op)
        handler(a, b)

    def op_JUMP(self, a: int, b: Any) -> None:
        self.goto(a)

    def cond_jump(self, i: int, a: int, negate: bool) -> None:
        """A conditional jump ends its block: to a when the condition holds, else to i + 1."""
        c = self.pop()
        if self.stack:
            c = c if is_atom(c) else self.temp(c)
            self.spill()
        n = i + 1
        self.entry_depth[a] = self.entry_depth[n] = len(self.stack)
        cond = f"not {c}" if negate else c
        act_a, act_n = self.action(a), self.action(n)
        if act_a == "fall" and act_n == "fall":
            self.line(f"pc = {a} if {cond} else {n}")
            return
        if act_a == "fall":
            # invert, so that the branch that leaves is the one in the if
            cond, a, n, act_a, act_n = (c if negate else f"not {c}"), n, a, act_n, act_a
        self.line(f"if {cond}:")
        self.indent += 1
        self.line(f"pc = {a}")
        self.line(act_a)
        self.indent -= 1
        self.line(f"pc = {n}")
        if act_n != "fall":
            self.line(act_n)

    def op_JUMP_IF_FALSE(self, a: int, b: Any) -> None:
        self.cond_jump(self.at, a, True)

    def op_JUMP_IF_TRUE(self, a: int, b: Any) -> None:
        self.cond_jump(self.at, a, False)

    def op_CASE_JUMP(self, a: int, b: Any) -> None:
        v = self.pop_atom()
        self.spill()
        table, ranges, default = self.prog.constants[a]
        targets = self.case_targets(a)
        for t in targets:
            self.entry_depth[t] = len(self.stack)
        self.line(f"pc = K[{a}][0].get({v})")
        fallback = f"case_range(K[{a}][1], {v}, {default})" if ranges else str(default)
        self.line(f"if pc is None: pc = {fallback}")
        self.line(f"case_value = {v}")
        if any(self.action(t) != "fall" for t in targets):
            self.line("continue")

    def op_CASE_FAIL(self, a: Any, b: Any) -> None:
        self.line("f_case(case_value)")

    def op_RETURN(self, a: Any, b: Any) -> None:
        self.line("return")

    def op_RETURN_VALUE(self, a: Any, b: Any) -> None:
        self.line(f"return {self.pop()}")

    def op_NO_RETURN(self, a: Any, b: Any) -> None:
        self.line("f_noreturn()")

    def op_HALT(self, a: Any, b: Any) -> None:
        self.line("f_halt()")
