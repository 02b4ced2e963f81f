"""The translator: the bytecode of one Code object -> the source of one Python function.

The instructions are cut into basic blocks; a function of one block is straight-line code. Several
blocks are written as nested if/while statements (structured.py, from the flow of structure.py),
or, where that does not fit, flat, behind a block number (flat.py). A long body becomes several
functions, each calling the next (``split``).

What each instruction becomes is said by the op_NAME methods, by concern: expressions.py (values),
checks.py (what can fail: overflow, indices, ranges, NIL), statements.py (stores and copies),
calls.py, control.py (jumps, CASE, RETURN, HALT); bounds.py finds what the flow tells of values.
"""

from __future__ import annotations

from april_lang.ast import Pos
from april_lang.opcodes import JUMPS, TERMINATORS
from april_lang.vm.calls import CallOps
from april_lang.vm.checks import CheckOps
from april_lang.vm.expressions import ExpressionOps
from april_lang.vm.flat import FlatFlow
from april_lang.vm.statements import StatementOps
from april_lang.vm.structure import analyse
from april_lang.vm.structured import StructuredFlow, Unstructured
from april_lang.vm.support import is_flat


class Translator(StructuredFlow, FlatFlow, ExpressionOps, CheckOps, StatementOps, CallOps):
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
        self.structured = False
        self.cuts: list[int] = []  # body lines where a new part starts (PART_LINES)
        body_start = len(self.lines)
        flow = analyse(code, self.starts, self.case_targets_of_blocks()) if self.multi else None
        if flow is not None:
            try:
                self.structured_body(flow)
            except (Unstructured, RecursionError):
                del self.lines[body_start:], self.positions[body_start:]
                self.pending = None
                self.entry_depth, self.indent, self.structured = {0: 0}, 1, False
                self.cuts = []
        if not self.structured:
            self.flat_body()
        body = self.lines[body_start:]
        body_pos = self.positions[body_start:]
        self.lines, self.positions = self.lines[:body_start], self.positions[:body_start]
        self.indent = 1
        self.prologue()
        self.parts = self.split(body, body_pos)
        self.lines = [line for text, _ in self.parts for line in text.splitlines()]
        self.positions = [p for _, positions in self.parts for p in positions]
        return "".join(text for text, _ in self.parts)

    def split(self, body: list[str], body_pos: list[Pos | None]) -> list[tuple[str, list[Pos | None]]]:
        """The function as host source, one (text, positions) per part: the whole function, or for a
        long body, parts cut between top-level statements, each calling the next with the host
        locals (the cuts are where nothing else is live: no stack entry, no pending block number)."""
        head, head_pos = self.lines, self.positions
        if not self.cuts:
            lines = head + body
            return [("\n".join(lines) + "\n", head_pos + body_pos)]
        names = self.frame_names()
        bounds = [0, *self.cuts, len(body)]
        parts = []
        for k in range(len(bounds) - 1):
            lines = body[bounds[k] : bounds[k + 1]]
            positions = body_pos[bounds[k] : bounds[k + 1]]
            if k + 1 < len(bounds) - 1:
                lines = lines + [f"    return {self.fname(self.index)}_{k + 1}({', '.join(names)})"]
                positions = positions + [body_pos[bounds[k + 1]]]
            if k == 0:
                lines, positions = head + lines, head_pos + positions
            else:
                head_k = [f"def {self.fname(self.index)}_{k}({', '.join(names)}):"]
                head_k += ["    global BUDGET"] if self.budget else []
                lines = [*head_k, *lines]
                positions = [positions[0]] * len(head_k) + positions
            parts.append(("\n".join(lines) + "\n", positions))
        return parts

    def frame_names(self) -> list[str]:
        """The host locals a part hands on to the next: parameters, the frame, locals, G and the
        hoisted values (every local slot is given a value in the prologue of a split function)."""
        code = self.code
        names = ["S"] if code.level >= 2 else []
        for slot, kind in enumerate(code.params):
            names += [f"c{slot}", f"x{slot}"] if kind == "ref" else [f"v{slot}"]
        names.append("G")
        if code.level >= 1 and (code.addressed or code.has_nested):
            names.append("L")
        names += [f"g{slot}" for slot in sorted(self.private_used)]
        names += [self.highs[arr] for arr in sorted(self.highs_used)]
        names += [f"u{a}_{b}" for a, b in sorted(self.ups_used)]
        if code.level >= 1:
            names += [f"v{s}" for s in range(len(code.params), code.nslots) if s not in code.addressed]
        return list(dict.fromkeys(names))

    def case_targets_of_blocks(self) -> dict[int, list[int]]:
        """Block -> the targets of the CASE_JUMP that ends it."""
        out = {}
        for n, b in enumerate(self.starts):
            end = self.starts[n + 1] if n + 1 < len(self.starts) else len(self.code.instrs)
            op, a, _ = self.code.instrs[end - 1]
            if op == "CASE_JUMP":
                out[b] = self.case_targets(a)
        return out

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
        if self.budget:
            self.line("global BUDGET")
        if code.level >= 1 and code.positions:
            self.pos = code.positions[0]
            self.charge(self.starts[1] if len(self.starts) > 1 else len(code.instrs))
        if self.uses_g or code.level == 0 or self.cuts:
            self.line("G = GLOBALS")
        for slot in sorted(self.private_used):
            self.line(f"g{slot} = G[{slot}]")
        for arr in sorted(self.highs_used):
            self.line(f"{self.highs[arr]} = len({arr}) - 1")
        for a, b in sorted(self.ups_used):
            self.line(f"u{a}_{b} = {self.frame(a)}[{b + 1}]")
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
            if self.cuts:  # every local is handed on to the next part: give the others a value too
                for slot in range(len(code.params), code.nslots):
                    if slot not in code.local_inits and slot not in code.addressed:
                        self.line(f"v{slot} = None")
