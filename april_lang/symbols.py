"""Symbols and scopes of the checker (one Scope per module and per procedure)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from april_lang.ast import Pos
from april_lang.types import ProcType, Type


@dataclass(eq=False)
class Symbol:
    name: str
    pos: Pos | None


@dataclass(eq=False)
class ConstSym(Symbol):
    type: Type
    value: Any


@dataclass(eq=False)
class TypeSym(Symbol):
    type: Type


@dataclass(eq=False)
class VarSym(Symbol):
    type: Type
    level: int  # 0: module (global) variable; n: a local of a procedure at nesting depth n
    index: int  # slot in its frame
    is_param: bool = False
    is_var_param: bool = False
    # Set when a nested procedure uses it or it is passed as a VAR argument: the
    # variable must live in the frame array, not in a host local.
    addressed: bool = False
    written: bool = False
    native_module: str | None = None  # a read-only variable exported by a native module


@dataclass(eq=False)
class ProcSym(Symbol):
    type: ProcType
    level: int  # nesting depth of its body: 1 for procedures declared in the module
    qualname: str = ""
    decl: Any = None  # the ast.ProcDecl
    scope: Scope | None = None
    native_module: str | None = None  # set for procedures of native modules
    param_names: list[str] = field(default_factory=list)


@dataclass(eq=False)
class StdProcSym(Symbol):
    """A standard procedure (ABS, INC, NEW, ...): the checker handles each by name."""


@dataclass(eq=False)
class ModuleSym(Symbol):
    """An imported module, for qualified access M.x."""

    exports: dict[str, Symbol] = field(default_factory=dict)


@dataclass(eq=False)
class Scope:
    owner: str
    level: int
    parent: Scope | None = None
    symbols: dict[str, Symbol] = field(default_factory=dict)
    nvars: int = 0  # frame slots used

    def lookup(self, name: str) -> Symbol | None:
        scope: Scope | None = self
        while scope is not None:
            sym = scope.symbols.get(name)
            if sym is not None:
                return sym
            scope = scope.parent
        return None

    def new_slot(self) -> int:
        self.nvars += 1
        return self.nvars - 1
