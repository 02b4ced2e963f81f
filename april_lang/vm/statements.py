"""Translation of the instructions that store: assignments to variables and through references,
copies of arrays, records and strings, NEW and DISPOSE. Each becomes a line of host code, after
the pending loads it could change have been evaluated (``flush``)."""

from __future__ import annotations

from april_lang.vm.emitter import HOST_LOCAL, UNKNOWN, Emitter
from april_lang.vm.support import cells, is_flat

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any


class StatementOps(Emitter):
    """Stores, copies and the heap."""

    def op_STORE_L(self, a: int, b: Any) -> None:
        self.store_variable(self.local(a) if self.code.level else self.glob(a))

    def op_STORE_G(self, a: int, b: Any) -> None:
        self.store_variable(self.glob(a))

    def store_variable(self, name: str) -> None:
        v = self.pop()
        self.flush(name if HOST_LOCAL.fullmatch(name) else None)
        self.line(f"{name} = {v}")
        bounds, highs = self.known(v), self.flow_highs.get(v, frozenset())
        self.forget(name)
        if bounds != UNKNOWN or highs:
            self.learn(name, bounds, highs)  # what is known of the value stored

    def op_STORE_UP(self, a: int, b: int) -> None:
        v = self.pop()
        self.flush()
        self.line(f"{self.frame(a)}[{b + 1}] = {v}")

    def op_STORE_VP(self, a: int, b: Any) -> None:
        v = self.pop()
        self.flush()
        self.line(f"c{a}[x{a}] = {v}")

    def op_STORE_UPVP(self, a: int, b: int) -> None:
        v = self.pop()
        self.flush()
        r = self.temp(f"{self.frame(a)}[{b + 1}]")
        self.line(f"{r}[0][{r}[1]] = {v}")

    def op_STORE_REF(self, a: Any, b: Any) -> None:
        v = self.pop()
        i = self.pop()
        c = self.pop()
        self.flush()
        self.line(f"{c}[{i}] = {v}")

    def op_COPY(self, a: int, b: Any) -> None:
        src = self.pop()
        dst = self.pop()
        self.flush()
        shape = self.prog.constants[a]
        if is_flat(shape):
            self.line(f"{dst}[:] = {src}")
        else:
            self.line(f"{dst}[:] = deep_copy(K[{a}], {src})")

    def op_COPY_STR(self, a: Any, b: Any) -> None:
        s = self.pop()
        dst = self.pop()
        self.flush()
        self.line(f"str_copy({dst}, {s})")

    def op_NEW(self, a: int, b: Any) -> None:
        shape, zero = self.prog.constants[a]
        self.line(f"f_heap({cells(shape, zero)})")
        self.push(self.temp(self.fresh(a) if shape is not None else f"[{zero!r}]"))

    def op_DISPOSE(self, a: Any, b: Any) -> None:
        self.push("None")
