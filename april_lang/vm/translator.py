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

import re
from typing import Any

from april_lang.ast import Pos
from april_lang.opcodes import JUMPS, TERMINATORS
from april_lang.vm.calls import CallOps
from april_lang.vm.checks import CheckOps
from april_lang.vm.expressions import ExpressionOps
from april_lang.vm.statements import StatementOps
from april_lang.vm.structure import Flow, analyse, dominates
from april_lang.vm.support import is_flat

# A long body is written as several host functions of about this many lines, each ending in a tail
# call of the next: the host compiler's memory grows with the size of one function (a 200,000-line
# function takes it past 600 MB), so it stays bounded per part.
PART_LINES = 2000
MAX_LOOP_NESTING = 16  # the host allows 20 statically nested blocks
MAX_INDENT = 80  # and 100 levels of indentation


BOUND = re.compile(r"\(([vg]\d+) (<|<=|>|>=|==|!=) (-?\d+)\)")
INFINITE = 2**63


class Unstructured(Exception):
    """The flow does not fit nested if/while statements: the code is translated flat."""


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
        self.structured = False
        self.cuts: list[int] = []  # body lines where a new part starts (PART_LINES)
        body_start = len(self.lines)
        flow = analyse(code, self.starts, self.case_targets_of_blocks()) if self.multi else None
        if flow is not None:
            try:
                self.structured_body(flow)
            except (Unstructured, RecursionError):
                del self.lines[body_start:], self.positions[body_start:]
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
        if code.level >= 1:
            names += [f"v{s}" for s in range(len(code.params), code.nslots) if s not in code.addressed]
        return list(dict.fromkeys(names))

    def flat_body(self) -> None:
        """Every block behind a test of the block number pc, loops as nested ``while`` regions."""
        self.regions = self.loop_regions()
        if self.multi:
            self.line("pc = 0")
            self.line("while True:")
            self.indent = 2
        self.blocks(self.starts, None)

    def case_targets_of_blocks(self) -> dict[int, list[int]]:
        """Block -> the targets of the CASE_JUMP that ends it."""
        out = {}
        for n, b in enumerate(self.starts):
            end = self.starts[n + 1] if n + 1 < len(self.starts) else len(self.code.instrs)
            op, a, _ = self.code.instrs[end - 1]
            if op == "CASE_JUMP":
                out[b] = self.case_targets(a)
        return out

    # -------- structured translation: nested if/while (structure.py)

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
        if self.tree(0):
            raise Unstructured("control falls off the function")

    # -------- what the structure tells of values (checks.py leaves out the checks it makes needless)

    def variable_of(self, op: str, a: int) -> str | None:
        """The host local an instruction loads or stores, when it is one no other code can touch."""
        if self.code.level == 0:
            return f"g{a}" if op[-2:] in ("_G", "_L") and a in self.private else None
        return f"v{a}" if op[-2:] == "_L" and a not in self.code.addressed else None

    def slots_set_once(self, flow: Flow) -> dict[str, str]:
        """Host locals given a literal by one store that comes before every load (FOR limits):
        their loads are the literal."""
        instrs = self.code.instrs
        stores: dict[str, list[int]] = {}
        loads: dict[str, list[int]] = {}
        for i, (op, a, _) in enumerate(instrs):
            name = self.variable_of(op, a) if op[:4] in ("STOR", "LOAD", "REF_") else None
            if name is None:
                continue
            (loads if op.startswith("LOAD") else stores).setdefault(name, []).append(i)
        block_of = {}
        for b in flow.rpo:
            for i in range(b, flow.end[b]):
                block_of[i] = b
        out = {}
        for name, at in stores.items():
            if len(at) != 1 or at[0] == 0 or instrs[at[0]][0] not in ("STORE_L", "STORE_G"):
                continue
            op, k, _ = instrs[at[0] - 1]
            if op != "CONST" or type(self.prog.constants[k]) is not int or at[0] not in block_of:
                continue
            s = at[0]
            if all(
                i in block_of
                and dominates(flow.idom, block_of[s], block_of[i])
                and (block_of[i] != block_of[s] or i > s)
                for i in loads.get(name, [])
            ):
                out[name] = self.const(k)
        return out

    def for_counters(self, flow: Flow) -> dict[int, tuple[str, tuple[int, int]]]:
        """The FOR loops' counters: a header that tests counter > limit (or <), the counter stored
        inside the loop only by its step (a literal of the test's sign) just before the jump back,
        and given a literal just before the loop: all through the loop it is not below that literal
        (not above, counting down); the header's test bounds it on the other side in the body."""
        instrs = self.code.instrs
        out = {}
        for h, body in flow.loops.items():
            if flow.end[h] - h != 4 or len(flow.preds[h]) != 1:
                continue
            (op0, a0, _), (op1, a1, _), (op2, _, _), (op3, _, _) = instrs[h : h + 4]
            counter = self.variable_of(op0, a0) if op0.startswith("LOAD") else None
            if counter is None or op2 not in ("GT", "LT") or op3 != "JUMP_IF_TRUE":
                continue
            touch = [
                i
                for b in body
                for i in range(b, flow.end[b])
                if instrs[i][0][:4] in ("STOR", "REF_")
                and self.variable_of(instrs[i][0], instrs[i][1]) == counter
            ]
            if len(touch) != 1 or not instrs[touch[0]][0].startswith("STORE"):
                continue
            s = touch[0]
            if s < 3 or s + 1 >= len(instrs) or instrs[s - 1][0] != "ADD" or instrs[s - 2][0] != "CONST":
                continue
            if instrs[s + 1][:2] != ("JUMP", h) or self.variable_of(*instrs[s - 3][:2]) != counter:
                continue
            k = self.prog.constants[instrs[s - 2][1]]
            if type(k) is not int or k == 0 or (k > 0) != (op2 == "GT"):
                continue
            start = self.start_value(flow.preds[h][0], counter)
            if start is not None:
                out[h] = (counter, (start, INFINITE) if k > 0 else (-INFINITE, start))
        return out

    def start_value(self, pre: int, counter: str) -> int | None:
        """The literal the counter is given last in the block before the loop (after its check)."""
        instrs = self.code.instrs
        for i in range(self.flow.end[pre] - 1, pre, -1):
            op, a, _ = instrs[i]
            if op.startswith("STORE") and self.variable_of(op, a) == counter:
                j = i - 1 if instrs[i - 1][0] != "CHECK" else i - 2
                if j >= pre and instrs[j][0] == "CONST" and type(self.prog.constants[instrs[j][1]]) is int:
                    return int(self.prog.constants[instrs[j][1]])
                return None
        return None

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
        self.line("while True:")
        self.indent += 1
        saved_facts, saved_bounded = dict(self.facts), set(self.bounded)
        if x in self.counters:
            # the counter stays within [start, limit] all through its loop (its test is in the header)
            counter, bounds = self.counters[x]
            self.bounded.add(counter)
            self.facts[counter] = bounds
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
        self.current = x
        self.exit: tuple[Any, ...] | None = None
        end = flow.end[x]
        for i in range(x, end):
            op, a, b = self.code.instrs[i]
            self.pos = self.code.positions[i]
            self.instr(i, op, a, b)
        exit_, self.exit = self.exit, None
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
        """branch(x, t) where cond is known to hold (or not): a bound on a host local that no
        instruction changes (``IF n < 2 THEN RETURN n END`` gives n >= 2 below), which lets the
        checks of the code that only this branch reaches be left out (checks.py)."""
        m = BOUND.fullmatch(cond)
        if m is None or (m.group(1) not in self.fixed and m.group(1) not in self.bounded):
            return self.branch(x, t)
        name, op, k = m.group(1), m.group(2), int(m.group(3))
        if not holds:
            op = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "==": "!=", "!=": "=="}[op]
        lo, hi = self.facts.get(name, (-INFINITE, INFINITE))
        lo, hi = {
            "<": (lo, min(hi, k - 1)),
            "<=": (lo, min(hi, k)),
            ">": (max(lo, k + 1), hi),
            ">=": (max(lo, k), hi),
            "==": (max(lo, k), min(hi, k)),
            "!=": (lo, hi),
        }[op]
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
        if self.structured:
            self.exit = ("jump", target)
            return
        self.line(f"pc = {target}")
        act = self.action(target)
        if target <= self.at:
            self.charge(self.at - target + 1)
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
