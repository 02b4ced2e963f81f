"""Translation of calls: an APRIL procedure is a host function ``P<code>`` called directly (with the
static link first when it is nested), a native procedure ``N<k>`` gets the native context and the
source position of the call, a procedure value is checked for NIL."""

from __future__ import annotations

from typing import Any

from april_lang.chunk import Code
from april_lang.vm.emitter import Emitter


class CallOps(Emitter):
    """Calls and the conversions of native arguments and results."""

    def call_args(self, argc: int) -> list[str]:
        args = self.stack[len(self.stack) - argc :] if argc else []
        del self.stack[len(self.stack) - argc :]
        self.flush()
        return args

    def static_link(self, callee: Code) -> list[str]:
        if callee.level < 2:
            return []
        hops = self.code.level - (callee.level - 1)
        if hops == 0:
            return ["L"]
        return [self.frame(hops)]

    def op_CALL(self, a: int, b: int) -> None:
        args = self.call_args(b)
        callee = self.prog.codes[a]
        text = f"{self.fname(a)}({', '.join(self.static_link(callee) + args)})"
        if callee.is_function:
            self.push(self.temp(text))
        else:
            self.line(text)

    def op_CALL_NATIVE(self, a: int, b: int) -> None:
        args = self.call_args(b)
        self.line(f"ctx.line = {self.pos.line}; ctx.col = {self.pos.col}")
        text = f"N{a}({', '.join(['ctx'] + args)})"
        if self.prog.natives[a].has_result:
            self.push(self.temp(text))
        else:
            self.line(text)

    def op_CALL_VALUE(self, a: int, b: int) -> None:
        args = self.call_args(a)
        p = self.pop_atom()
        self.line(f"if {p} is None: f_nil()")
        text = f"{p}({', '.join(args)})"
        if b:
            self.push(self.temp(text))
        else:
            self.line(text)

    def op_PROC(self, a: int, b: Any) -> None:
        self.push(self.fname(a))

    def op_NATIVE_VAR(self, a: int, b: Any) -> None:
        self.flush()
        self.push(self.temp(f"NV{a}(ctx)"))

    def op_TO_NATIVE(self, a: str, b: Any) -> None:
        if a == "char":
            self.push(f"chr({self.pop()})")
        elif a == "str":
            self.push(f"to_str({self.pop()})")
        elif a == "chararray":
            self.push(f"[{self.pop()}]")
        elif a in ("ref", "charref"):
            i = self.pop()
            c = self.pop()
            self.push(self.temp(f"{'CharRef' if a == 'charref' else 'Ref'}({c}, {i})"))
        elif a == "strref":
            self.push(self.temp(f"StrRef({self.pop()})"))
        elif a == "listref":
            self.push(self.temp(f"ListRef({self.pop()})"))

    def op_FROM_NATIVE(self, a: str, b: Any) -> None:
        self.push(self.temp(f"ord({self.pop()})"))
