"""The flat translation, used where the structured one does not fit (irreducible flow, or nesting
past the host's limits): every block behind a test of the block number ``pc`` in a ``while True``,
each loop of the bytecode (the stretch from the target of a backward jump to the jump) a nested
``while`` over its own blocks, so that a hot inner loop dispatches only among its own blocks.
"""

from __future__ import annotations

from april_lang.opcodes import JUMPS, TERMINATORS
from april_lang.vm.control import ControlOps


class FlatFlow(ControlOps):
    """Blocks dispatched on pc."""

    def flat_body(self) -> None:
        """Every block behind a test of the block number pc, loops as nested ``while`` regions."""
        self.regions = self.loop_regions()
        if self.multi:
            self.line("pc = 0")
            self.line("while True:")
            self.indent = 2
        self.blocks(self.starts, None)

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
        # the flat translation carries nothing between blocks
        self.flow_facts, self.flow_highs, self.flow_exprs = {}, {}, {}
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
        self.settle()  # checks held back stay within their block
        if not ended:
            if end >= len(self.code.instrs):
                self.line("return")
            else:
                self.goto(end)
        self.indent = base
