"""Translation of calls: an APRIL procedure is a host function ``P<code>`` called directly (with the
static link first when it is nested), a native procedure ``N<k>`` gets the native context and the
source position of the call, a procedure value is checked for NIL."""

from __future__ import annotations

import re

from april_lang.chunk import Code
from april_lang.vm.emitter import Emitter

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

NAMED_SLOT = re.compile(r"(g|v)(\d+)|G\[(\d+)\]|L\[(\d+)\]")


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
        # A variable of a library type (FRAME, FORCE, ENDCOND, ...) holds None until something is
        # assigned to it: the native procedure is not called with it.
        for n, arg in enumerate(args):
            if self.could_be_none(arg):
                self.line(f"if {arg} is None: f_novalue({n + 1}, {self.prog.natives[a].name!r})")
        self.line(f"ctx.line = {self.pos.line}; ctx.col = {self.pos.col}")
        text = f"N{a}({', '.join(['ctx'] + args)})"
        if self.prog.natives[a].has_result:
            self.push(self.temp(text))
        else:
            self.line(text)

    def could_be_none(self, e: str) -> bool:
        """An argument that may be a variable with no value yet: not a literal, an operation's result,
        nor a variable whose initial value is a number, a BOOLEAN, a CHAR or an array."""
        if e in ("True", "False") or e[0].isdigit() or e.startswith(("(", "-", "[", "K[")):
            return False
        if e.startswith(("chr(", "to_str(", "float(", "int(", "abs(")):
            return False
        m = NAMED_SLOT.fullmatch(e)
        if m is None:
            return True
        code = self.code
        if m.group(1) == "v" and code.level > 0:
            slot = int(m.group(2))
            init = code.local_inits.get(slot) if slot >= len(code.params) else None
        else:
            slot = int(m.group(2) or m.group(3) or 0) if m.group(4) is None else int(m.group(4)) - 1
            inits = self.prog.global_inits if m.group(4) is None or code.level == 0 else code.local_inits
            init = inits.get(slot)
        return init is None or init[1] is None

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
