"""Translation of control flow: jumps, CASE, RETURN and HALT.

A jump ends a basic block. In the structured translation (structured.py) the jump only says where
control goes (``self.exit``) and the block's writer turns it into nested statements; in the flat
one (flat.py) it sets the block number ``pc`` and goes on, loops or leaves (``action``).
"""

from __future__ import annotations

from april_lang.vm.emitter import Emitter

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any


class ControlOps(Emitter):
    """Jumps, CASE, RETURN, HALT."""

    def case_targets(self, k: int) -> list[int]:
        table, ranges, default = self.prog.constants[k]
        return [*table.values(), *(t for _, _, t in ranges), default]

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
        if self.structured:
            self.exit = ("jump", target)
            return
        self.line(f"pc = {target}")
        act = self.action(target)
        if target <= self.at:
            self.charge(self.at - target + 1)
        if act != "fall":
            self.line(act)

    def op_JUMP(self, a: int, b: Any) -> None:
        self.goto(a)

    def cond_jump(self, i: int, a: int, negate: bool) -> None:
        """A conditional jump ends its block: to a when the condition holds, else to i + 1."""
        c = self.pop()
        if self.stack:
            c = c if self.atom(c) else self.temp(c)
            self.spill()
        n = i + 1
        self.entry_depth[a] = self.entry_depth[n] = len(self.stack)
        if self.structured:
            self.exit = ("cond", c, n, a) if negate else ("cond", c, a, n)
            return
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
        if a <= i:
            self.charge(i - a + 1)
        self.line(act_a)
        self.indent -= 1
        self.line(f"pc = {n}")
        if n <= i:
            self.charge(i - n + 1)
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
        if self.structured:
            self.exit = ("case", list(dict.fromkeys(targets)))
            return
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
