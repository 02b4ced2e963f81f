"""What the flow tells of values, so that checks.py can leave out checks that cannot fail.

Only host locals that no other code can change are considered (a procedure's own locals that are
not addressed, the program body's private globals): a FOR limit given a literal once before its
loop reads as the literal, and a FOR counter stays between its start and its limit in the loop's
body (structured.py applies the header's test); a bound from a test on a parameter that is never
assigned holds in the code that test dominates.
"""

from __future__ import annotations

from april_lang.vm.emitter import Emitter, operands
from april_lang.vm.structure import Flow, dominates

INFINITE = 2**63
MAX_FLOW_BLOCKS = 400  # beyond this many blocks nothing is carried between blocks (the search is quadratic)


class FlowBounds(Emitter):
    """Constant slots and FOR counters of one code object."""

    # Set by the structured translator (structured.py) that this mixin serves.
    flow: Flow
    exit_facts: dict[int, tuple[dict, dict, dict]]
    edge_facts: dict[int, dict[str, tuple[int, int]]]
    flow_preds: dict[int, list[int]]
    stores: dict[int, set[str]]
    counters: dict[int, tuple[str, tuple[int, int]]]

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
            start = self.start_value(flow, flow.preds[h][0], counter)
            if start is not None:
                out[h] = (counter, (start, INFINITE) if k > 0 else (-INFINITE, start))
        return out

    def start_value(self, flow: Flow, pre: int, counter: str) -> int | None:
        """The literal the counter is given last in the block before the loop (after its check)."""
        instrs = self.code.instrs
        for i in range(flow.end[pre] - 1, pre, -1):
            op, a, _ = instrs[i]
            if op.startswith("STORE") and self.variable_of(op, a) == counter:
                j = i - 1 if instrs[i - 1][0] != "CHECK" else i - 2
                if j >= pre and instrs[j][0] == "CONST" and type(self.prog.constants[instrs[j][1]]) is int:
                    return int(self.prog.constants[instrs[j][1]])
                return None
        return None

    def block_stores(self, flow: Flow) -> dict[int, set[str]]:
        """Block -> the host locals its instructions store into."""
        instrs = self.code.instrs
        out: dict[int, set[str]] = {}
        for b in flow.rpo:
            names = (
                self.variable_of(op, a) for op, a, _ in instrs[b : flow.end[b]] if op[:4] in ("STOR", "REF_")
            )
            out[b] = {name for name in names if name is not None}
        return out

    @staticmethod
    def all_preds(flow: Flow) -> dict[int, list[int]]:
        """Block -> its predecessors, the back edges' too."""
        out: dict[int, list[int]] = {b: [] for b in flow.rpo}
        for b in flow.rpo:
            for s in flow.succs[b]:
                if s in out:
                    out[s].append(b)
        return out

    def inherited(self, x: int) -> tuple[dict, dict, dict]:
        """What the checks passed by the end of x's immediate dominator tell at x's start, and the
        operations computed there: every path to x comes through it, so what holds there holds at
        x for the host locals that no block on a way from there to x (not through the dominator
        again) stores into."""
        flow = self.flow
        if x == flow.rpo[0] or len(flow.rpo) > MAX_FLOW_BLOCKS:
            return {}, {}, {}
        d = flow.idom[x]
        if d not in self.exit_facts:
            return {}, {}, {}
        facts, highs, exprs = self.exit_facts[d]
        killed = self.stored_between(d, x)
        facts = {name: v for name, v in facts.items() if name not in killed}
        highs = {name: v for name, v in highs.items() if name not in killed}
        exprs = {e: t for e, t in exprs.items() if not operands(e) & killed}
        for name, (lo, hi) in self.edge_facts.get(x, {}).items():
            known_lo, known_hi = facts.get(name, (-INFINITE, INFINITE))
            facts[name] = (max(lo, known_lo), min(hi, known_hi))
        return facts, highs, exprs

    def stored_between(self, d: int, x: int) -> set[str]:
        """The host locals stored into on a way from the end of block d to the start of block x
        that does not pass through d again: the blocks both reachable from d and reaching x."""
        flow = self.flow
        after: set[int] = set()
        todo = [s for s in flow.succs[d] if s != d]
        while todo:
            b = todo.pop()
            if b not in after:
                after.add(b)
                todo += [s for s in flow.succs[b] if s != d]
        before: set[int] = set()
        todo = [p for p in self.flow_preds[x] if p != d]
        while todo:
            b = todo.pop()
            if b not in before:
                before.add(b)
                todo += [p for p in self.flow_preds[b] if p != d]
        out: set[str] = set()
        for b in after & before:
            out |= self.stores[b]
        return out

    def range_loops(self, flow: Flow) -> dict[int, tuple[str, str, int, int, int]]:
        """The FOR loops (of for_counters) that a host ``for counter in range(...)`` can run: a step
        of 1 or -1, a limit that is a literal or a host local the loop does not store into, and
        the compiler's last-pass test (counter = limit) just before the step. Header -> (counter,
        limit, step, the step's block, the loop's exit). The counter ends as it would: at the
        limit, or at its start when the loop does not run."""
        instrs = self.code.instrs
        out = {}
        for h, (counter, _) in self.counters.items():
            (_, _, _), (op1, a1, _), _, (_, exit_, _) = instrs[h : h + 4]
            limit = self.variable_of(op1, a1) if op1.startswith("LOAD") else None
            stores = [
                i for b in flow.loops[h] for i in range(b, flow.end[b]) if instrs[i][0].startswith("STORE")
            ]
            step = [i for i in stores if self.variable_of(*instrs[i][:2]) == counter]
            if limit is None or len(step) != 1 or any(limit in self.stores[b] for b in flow.loops[h]):
                continue
            s2 = step[0] - 3  # LOAD counter, CONST step, ADD, STORE counter, JUMP header
            k = self.prog.constants[instrs[s2 + 1][1]]
            if k not in (1, -1) or s2 not in flow.end or flow.end[s2] != s2 + 5 or s2 < h + 8:
                continue
            test = instrs[s2 - 4 : s2]
            if [op for op, _, _ in test] != [instrs[h][0], op1, "EQ", "JUMP_IF_TRUE"]:
                continue
            if test[0][1] != instrs[h][1] or test[1][1] != a1 or test[3][1] != exit_:
                continue
            out[h] = (counter, self.constant_slots.get(limit, limit), k, s2, exit_)
        return out
