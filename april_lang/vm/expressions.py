"""Translation of the instructions that compute a value with no check that can fail: constants,
loads and references to variables, fields, comparisons, Boolean and set operators, conversions."""

from __future__ import annotations

from april_lang.vm.emitter import Emitter

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any


class ExpressionOps(Emitter):
    """Each op_NAME pops the expressions of its operands and pushes the expression of its result."""

    def op_CONST(self, a: int, b: Any) -> None:
        self.push(self.const(a))

    def op_POP(self, a: Any, b: Any) -> None:
        self.pop()

    def op_DUP2(self, a: Any, b: Any) -> None:
        y = self.pop_atom()
        x = self.pop_atom()
        self.stack += [x, y, x, y]

    def op_LOAD_L(self, a: int, b: Any) -> None:
        name = self.local(a) if self.code.level else self.glob(a)
        self.push(self.constant_slots.get(name, name))

    def op_LOAD_G(self, a: int, b: Any) -> None:
        name = self.glob(a)
        self.push(self.constant_slots.get(name, name))

    def op_LOAD_UP(self, a: int, b: int) -> None:
        if (a, b) in self.fixed_ups:
            self.ups_used.add((a, b))
            self.push(f"u{a}_{b}")
            return
        self.push(f"{self.frame(a)}[{b + 1}]")

    def op_LOAD_VP(self, a: int, b: Any) -> None:
        self.push(f"c{a}[x{a}]")

    def op_LOAD_UPVP(self, a: int, b: int) -> None:
        r = self.temp(f"{self.frame(a)}[{b + 1}]")
        self.push(f"{r}[0][{r}[1]]")

    def op_REF_L(self, a: int, b: Any) -> None:
        if self.code.level == 0:
            self.op_REF_G(a, b)
            return
        self.push("L")
        self.push(str(a + 1))

    def op_REF_G(self, a: int, b: Any) -> None:
        self.uses_g = True
        self.push("G")
        self.push(str(a))

    def op_REF_UP(self, a: int, b: int) -> None:
        self.push(self.temp(self.frame(a)))
        self.push(str(b + 1))

    def op_REF_VP(self, a: int, b: Any) -> None:
        self.push(f"c{a}")
        self.push(f"x{a}")

    def op_REF_UPVP(self, a: int, b: int) -> None:
        r = self.temp(f"{self.frame(a)}[{b + 1}]")
        self.push(f"{r}[0]")
        self.push(f"{r}[1]")

    def op_ADDR_REF(self, a: int, b: Any) -> None:
        i = self.pop()
        c = self.pop()
        self.push(self.temp(f"AddrRef({c}, {i}, K[{a}])"))
        self.push("0")

    def op_CELL(self, a: Any, b: Any) -> None:
        i = self.pop()
        c = self.pop()
        self.push(self.temp(f"f_cell({c}, {i})"))

    def op_CELL_LIST(self, a: Any, b: Any) -> None:
        i = self.pop()
        c = self.pop()
        self.push(self.temp(f"f_cell_list({c}, {i})"))

    def op_LOAD_REF(self, a: Any, b: Any) -> None:
        i = self.pop()
        c = self.pop()
        self.push(f"{c}[{i}]")

    def op_FIELD(self, a: int, b: Any) -> None:
        self.push(f"{self.pop()}[{a}]")

    def op_REF_FIELD(self, a: int, b: Any) -> None:
        self.push(self.pop_atom())
        self.push(str(a))

    def op_HIGH(self, a: Any, b: Any) -> None:
        self.push(self.high(self.pop()))

    def op_STR_ARG(self, a: int, b: Any) -> None:
        self.push(self.temp(f"str_list(K[{a}])"))

    def op_TO_BYTES(self, a: int, b: Any) -> None:
        self.push(self.temp(f"to_bytes(K[{a}], {self.pop()})"))

    def op_NEW_AGG(self, a: int, b: Any) -> None:
        self.push(self.temp(self.fresh(a)))

    def compare(self, sym: str, a: Any) -> None:
        y = self.pop()
        x = self.pop()
        if a == "P":
            sym = {"==": "is", "!=": "is not"}[sym]
        self.push(f"({x} {sym} {y})")

    def op_EQ(self, a: Any, b: Any) -> None:
        self.compare("==", a)

    def op_NE(self, a: Any, b: Any) -> None:
        self.compare("!=", a)

    def op_LT(self, a: Any, b: Any) -> None:
        self.compare("<", a)

    def op_LE(self, a: Any, b: Any) -> None:
        self.compare("<=", a)

    def op_GT(self, a: Any, b: Any) -> None:
        self.compare(">", a)

    def op_GE(self, a: Any, b: Any) -> None:
        self.compare(">=", a)

    def op_NOT(self, a: Any, b: Any) -> None:
        self.push(f"(not {self.pop()})")

    def op_SET_OR(self, a: Any, b: Any) -> None:
        y, x = self.pop(), self.pop()
        self.push(f"({x} | {y})")

    def op_SET_DIFF(self, a: Any, b: Any) -> None:
        y, x = self.pop(), self.pop()
        self.push(f"({x} & ~{y})")

    def op_SET_AND(self, a: Any, b: Any) -> None:
        y, x = self.pop(), self.pop()
        self.push(f"({x} & {y})")

    def op_SET_XOR(self, a: Any, b: Any) -> None:
        y, x = self.pop(), self.pop()
        self.push(f"({x} ^ {y})")

    def op_SET_LE(self, a: Any, b: Any) -> None:
        y, x = self.pop(), self.pop()
        self.push(f"({x} & ~{y} == 0)")

    def op_SET_GE(self, a: Any, b: Any) -> None:
        y, x = self.pop(), self.pop()
        self.push(f"({y} & ~{x} == 0)")

    def op_IN(self, a: int, b: int) -> None:
        s = self.pop()
        e = self.pop_atom()
        off = e if a == 0 else f"({e} - {a})"
        self.push(f"(0 <= {off} < {b} and ({s} >> {off}) & 1 == 1)")

    def op_FLOAT(self, a: Any, b: Any) -> None:
        self.push(f"float({self.pop()})")

    def op_CAP(self, a: Any, b: Any) -> None:
        c = self.pop_atom()
        self.push(f"({c} - 32 if 97 <= {c} <= 122 else {c})")

    def op_ODD(self, a: Any, b: Any) -> None:
        self.push(f"({self.pop()} & 1 == 1)")

    def op_TO_BOOL(self, a: Any, b: Any) -> None:
        self.push(f"({self.pop()} != 0)")

    def op_TO_INT(self, a: Any, b: Any) -> None:
        self.push(f"int({self.pop()})")
