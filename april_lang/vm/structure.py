"""The control flow of one code object, as the structured translation needs it.

The compiler emits structured code (IF, WHILE, REPEAT, LOOP, FOR, CASE, short-circuit AND and OR
as jumps), so its flow graph is reducible: every loop is entered through its header. Given the
basic blocks, this finds the successors and predecessors of each block, a reverse postorder, the
dominator tree (Cooper, Harvey and Kennedy's iterative algorithm) and the natural loop of each
header. translator.py turns that into nested Python ``if``/``while`` statements in the manner of
Ramsey's "Beyond Relooper" (ICFP 2022): a block with one predecessor is written inline where it
is reached, a join is written after the code that dominates it, a loop is a ``while True``.
"""

from __future__ import annotations

from april_lang.chunk import Code
from april_lang.opcodes import JUMPS, TERMINATORS
from april_lang.record import field, record


@record
class Flow:
    starts: list[int]  # the first instruction of each block, in order
    end: dict[int, int]  # block -> the instruction after its last one
    succs: dict[int, list[int]]
    preds: dict[int, list[int]]  # forward predecessors only (not the back edges)
    rpo: list[int]  # reachable blocks in reverse postorder
    idom: dict[int, int]
    children: dict[int, list[int]]  # the dominator tree, children in reverse postorder
    loops: dict[int, set[int]] = field(default_factory=dict)  # header -> the blocks of its loop

    def is_join(self, b: int) -> bool:
        """Reached from more than one block by forward edges: written after its dominator's code."""
        return len(self.preds[b]) > 1


def successors(code: Code, start: int, end: int, case_targets: list[int] | None) -> list[int]:
    op, a, _ = code.instrs[end - 1]
    n = len(code.instrs)
    if op == "JUMP":
        return [a]
    if op in JUMPS:
        return list(dict.fromkeys([a, end])) if end < n else [a]
    if op == "CASE_JUMP":
        return list(dict.fromkeys(case_targets or []))
    if op in TERMINATORS or end >= n:
        return []
    return [end]


def analyse(code: Code, starts: list[int], case_targets: dict[int, list[int]]) -> Flow | None:
    """The flow of the code, or None when it is not reducible (then the flat translation is used)."""
    n = len(code.instrs)
    end = {b: (starts[k + 1] if k + 1 < len(starts) else n) for k, b in enumerate(starts)}
    succs = {b: successors(code, b, end[b], case_targets.get(b)) for b in starts}
    # depth-first order from the entry: postorder numbers and the retreating edges
    order: list[int] = []
    seen: set[int] = set()
    on_path: set[int] = set()
    retreating: list[tuple[int, int]] = []
    stack: list[tuple[int, int]] = [(0, 0)]
    seen.add(0)
    on_path.add(0)
    while stack:
        b, k = stack[-1]
        if k < len(succs[b]):
            stack[-1] = (b, k + 1)
            s = succs[b][k]
            if s in on_path:
                retreating.append((b, s))
            elif s not in seen:
                seen.add(s)
                on_path.add(s)
                stack.append((s, 0))
        else:
            stack.pop()
            on_path.discard(b)
            order.append(b)
    rpo = order[::-1]
    number = {b: i for i, b in enumerate(rpo)}
    all_preds: dict[int, list[int]] = {b: [] for b in rpo}
    for b in rpo:
        for s in succs[b]:
            all_preds[s].append(b)
    idom = dominators(rpo, number, all_preds)
    for b, h in retreating:
        if not dominates(idom, h, b):
            return None  # a loop entered other than through its header
    back = set(retreating)
    preds = {b: [p for p in all_preds[b] if (p, b) not in back] for b in rpo}
    children: dict[int, list[int]] = {b: [] for b in rpo}
    for b in rpo[1:]:
        children[idom[b]].append(b)
    loops: dict[int, set[int]] = {}
    for b, h in retreating:
        body = loops.setdefault(h, {h})
        todo = [b]
        while todo:
            x = todo.pop()
            if x not in body:
                body.add(x)
                todo += all_preds[x]
    return Flow(starts, end, succs, preds, rpo, idom, children, loops)


def dominators(rpo: list[int], number: dict[int, int], preds: dict[int, list[int]]) -> dict[int, int]:
    idom: dict[int, int] = {rpo[0]: rpo[0]}
    changed = True
    while changed:
        changed = False
        for b in rpo[1:]:
            done = [p for p in preds[b] if p in idom]
            new = done[0]
            for p in done[1:]:
                new = intersect(idom, number, p, new)
            if idom.get(b) != new:
                idom[b] = new
                changed = True
    return idom


def intersect(idom: dict[int, int], number: dict[int, int], a: int, b: int) -> int:
    while a != b:
        while number[a] > number[b]:
            a = idom[a]
        while number[b] > number[a]:
            b = idom[b]
    return a


def dominates(idom: dict[int, int], a: int, b: int) -> bool:
    while True:
        if a == b:
            return True
        if idom[b] == b:
            return False
        b = idom[b]
