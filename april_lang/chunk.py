"""Compiled code: one Code object per procedure (and one for the module body).

A Code object is clox's chunk: the instructions, the source position of each
instruction (the line table), and what the VM needs to build a frame. The
constants and the native procedures are shared by all Code objects of a Program.
"""

from __future__ import annotations

from april_lang.position import Pos
from april_lang.record import field, record

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

    Instr = tuple[str, Any, Any]  # (named in annotations only)


@record
class Code:
    name: str  # qualified name: Outer.Inner
    level: int  # 0: the module body; 1: a procedure of the module; 2: one nested in it, ...
    # One entry per parameter, in order: "val" (a value), "agg" (an array or record passed
    # by value: copied on entry), "ref" (a VAR parameter of scalar type: container and index),
    # "aggref" (a VAR parameter of array or record type: the list itself).
    params: list[str] = field(default_factory=list)
    nslots: int = 0
    # Slots that must live in the frame array (used by nested procedures or passed as VAR).
    addressed: set[int] = field(default_factory=set)
    # Initial values of the local variables that are not parameters: slot -> shape constant
    # index for arrays and records (a fresh zero copy), or the scalar zero value.
    local_inits: dict[int, tuple[str, Any]] = field(default_factory=dict)
    is_function: bool = False
    has_nested: bool = False
    instrs: list[Instr] = field(default_factory=list)
    positions: list[Pos] = field(default_factory=list)
    end_pos: Pos = field(default_factory=lambda: Pos(0, 0))
    file: str | None = None  # the source file of an imported module's code (None: the program's)
    is_body: bool = False  # a module body (the program's is code 0; imported modules' run first)

    def emit(self, op: str, a: Any = 0, b: Any = 0, pos: Pos | None = None) -> int:
        self.instrs.append((op, a, b))
        self.positions.append(
            pos if pos is not None else (self.positions[-1] if self.positions else Pos(0, 0))
        )
        return len(self.instrs) - 1

    def patch(self, at: int, target: int) -> None:
        op, _, b = self.instrs[at]
        self.instrs[at] = (op, target, b)


@record
class NativeProc:
    module: str
    name: str
    impl: Any
    has_result: bool = False


@record
class Program:
    name: str
    filename: str
    source: str
    codes: list[Code] = field(default_factory=list)  # codes[0] is the module body
    constants: list[Any] = field(default_factory=list)
    natives: list[NativeProc] = field(default_factory=list)
    native_vars: list[tuple[str, str, Any]] = field(default_factory=list)  # (module, name, getter)
    nglobals: int = 0
    global_inits: dict[int, tuple[str, Any]] = field(default_factory=dict)
    modules: dict[str, Any] = field(default_factory=dict)  # the NativeModules the program imports
    sources: dict[str, str] = field(default_factory=dict)  # the text of each imported module's file

    def source_of(self, code: Code) -> str:
        return self.sources.get(code.file, "") if code.file is not None else self.source

    def constant(self, value: Any) -> int:
        for i, c in enumerate(self.constants):
            if type(c) is type(value) and c == value and not isinstance(c, list):
                return i
        self.constants.append(value)
        return len(self.constants) - 1
