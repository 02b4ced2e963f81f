"""The checker: names, types and constants of a program module (Oberon ORB/ORP style).

It walks the AST once, resolves every name through a chain of scopes, computes the
type of every expression, folds constant expressions, and records what the compiler
needs in the tree's annotation fields (``type``, ``symbol``, ``const_value``) and in a
few more (ast.py lists them all: the checker -> compiler contract). Errors are collected, several
per file; an expression whose type is wrong gets the type ERROR, which is compatible
with everything, so one mistake reports once.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping

from april_lang import ast as A
from april_lang import types as T
from april_lang.errors import CompileErrors, Diagnostic
from april_lang.gc_pause import collector_paused
from april_lang.loader import ModuleLoader
from april_lang.record import field, record
from april_lang.standard import STANDARD
from april_lang.stdlib.native import ArgInfo, NativeModule
from april_lang.suggest import interface_names, unexported_name_hint, unknown_name_hint
from april_lang.symbols import (
    ConstSym,
    ModuleSym,
    ProcSym,
    Scope,
    StdProcSym,
    Symbol,
    TypeSym,
    VarSym,
)
from april_lang.types import ERROR, WHOLE, is_char_like, type_name, type_size

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

# Resource limits (a program beyond them is a compile error rather than a run that eats the
# machine's memory): the size of one type (arrays are Python lists of their elements, about
# twice this in memory), and the magnitude of a whole-number constant.
MAX_TYPE_SIZE = 64 << 20  # bytes, as type_size counts them (INTEGER 4, REAL 8)
MAX_WHOLE = 2**64 - 1
# The elements of a set type (a set is a Python int of that many bits; gm2 allows large sets too).
MAX_SET_ELEMENTS = 1 << 16


@record
class WithField:
    """A Name that denotes a field of the record of an enclosing WITH."""

    slot: VarSym  # the hidden variable holding the record
    field: T.RecordField


@record
class UnitInfo:
    """A user module the program imports (its implementation): its body runs before the program's."""

    name: str
    file: str
    source: str
    module: A.Module


@record
class ModuleInfo:
    """What the checker hands to the compiler besides the annotated tree."""

    name: str
    scope: Scope
    procs: list[ProcSym] = field(default_factory=list)
    natives: dict[str, NativeModule] = field(default_factory=dict)
    # The imported user modules in the order their bodies run (PIM and gm2: a module after
    # the modules it imports, in import order).
    units: list[UnitInfo] = field(default_factory=list)


@record
class _FileContext:
    """What the checker is in the middle of when it turns to another module's file."""

    scope: Scope
    proc: ProcSym | None
    file: str | None
    source: str | None
    loop_depth: int
    withs: list
    prefix: str
    implementing: str | None
    pending_pointers: list
    local_stack: list


def universe() -> Scope:
    scope = Scope("universe", -1)
    for t in (T.INTEGER, T.CARDINAL, T.REAL, T.LONGREAL, T.BOOLEAN, T.CHAR, T.BITSET, T.PROC, T.LONGINT):
        scope.symbols[t.name] = TypeSym(t.name, None, t)
    scope.symbols["TRUE"] = ConstSym("TRUE", None, T.BOOLEAN, True)
    scope.symbols["FALSE"] = ConstSym("FALSE", None, T.BOOLEAN, False)
    scope.symbols["NIL"] = ConstSym("NIL", None, T.NILTYPE, None)
    for name, std in STANDARD.items():
        if std.pervasive:
            scope.symbols[name] = StdProcSym(name, None)
    return scope


SYSTEM_NAMES = ("ADDRESS", "ADR", "TSIZE", "WORD", "BYTE")  # what only an import from SYSTEM declares


def system_module(universe: Scope) -> ModuleSym:
    """PIM's module SYSTEM, as far as it can be given safely: ADDRESS (a pointer compatible with every
    pointer type, never a number), WORD and BYTE, ADR (of arrays and records), TSIZE and the type
    transfers (checker.call). It is part of the language: no definition module, no native code."""
    exports: dict[str, Symbol] = {t.name: TypeSym(t.name, None, t) for t in (T.ADDRESS, T.WORD, T.BYTE)}
    for name in ("ADR", "TSIZE"):
        exports[name] = StdProcSym(name, None)
    exports["SIZE"] = universe.symbols["SIZE"]  # (SYSTEM's in PIM's third edition; gm2 has it there too)
    return ModuleSym("SYSTEM", None, exports)


# Parsed interfaces of native modules, by module name (parsing them is the slow part).
_interface_cache: dict[str, A.DefinitionModule] = {}


def parse_interface(mod: NativeModule) -> A.DefinitionModule:
    tree = _interface_cache.get(mod.name)
    if tree is None:
        from april_lang.parser import parse_definition

        tree = parse_definition(mod.interface, f"<{mod.name}.def>")
        _interface_cache[mod.name] = tree
    return tree


def m2_div(a: int, b: int) -> int:
    """DIV as gm2 computes it: the quotient of the Euclidean division (MOD is never negative)."""
    return (a - m2_mod(a, b)) // b


def m2_mod(a: int, b: int) -> int:
    return a % abs(b)


def is_empty_string(t: T.Type) -> bool:
    return isinstance(t, T.StringType) and t.length == 0


class Checker:
    def __init__(self, natives: Mapping[str, NativeModule] | None = None, loader: ModuleLoader | None = None):
        if natives is None:
            from april_lang.stdlib import registry

            natives = registry()
        self.natives: Mapping[str, NativeModule] = natives
        self.errors: list[Diagnostic] = []
        self.warnings: list[Diagnostic] = []  # never stop a compile; the CLI prints them
        self.universe = universe()
        self.modules: dict[str, ModuleSym] = {}
        self.info: ModuleInfo | None = None
        self.scope: Scope = self.universe
        self.proc: ProcSym | None = None  # the procedure whose body is being checked
        self.loop_depth = 0
        self.withs: list[tuple[T.Record, VarSym]] = []
        self.imported_storage: set[str] = set()
        self.pending_pointers: list[tuple[T.Pointer, A.TypeExpr, Scope]] = []
        # Separate modules: where user modules are found, the file being checked (None: the
        # program's own), the definitions being read (an import cycle among them is an error),
        # the module whose implementation is being checked, and the opaque types it reveals.
        self.loader = loader
        self.file: str | None = None
        self.source: str | None = None
        self.defining: list[str] = []
        self.implementing: str | None = None
        self.opaque_types: list[tuple[T.Opaque, T.Type]] = []  # revealed in the implementation checked
        self.all_opaque_types: list[tuple[T.Opaque, T.Type]] = []  # every one declared, for the compiler
        self.with_implementations = True
        self.definitions: dict[str, Scope] = {}  # the scope of each user definition module read
        self.prefix = ""  # of procedure names: "Stacks." in module Stacks, "Inner." in a local module
        self.scope_prefixes: dict[int, str] = {}  # the prefix in a scope that declares local modules
        self.local_in_progress: set[tuple[int, str]] = set()  # local modules being checked, by scope
        self.local_stack: list[tuple[A.LocalModule, Scope]] = []  # and the scopes around them
        self.in_module_body: str | None = None  # the local module whose body is being checked
        # The constant and type declarations being checked, as (scope, name): a use of one of
        # them inside its own declaration is a cycle (CONST a = b; b = a).
        self.in_progress: set[tuple[int, str]] = set()

    # ------------------------------------------------------------ errors

    def error(self, pos: A.Pos, message: str) -> None:
        if any(d.pos == pos and d.message == message and d.file == self.file for d in self.errors):
            return
        self.errors.append(Diagnostic(pos, message, self.file, self.source))

    def warning(self, pos: A.Pos, message: str) -> None:
        if any(d.pos == pos and d.message == message and d.file == self.file for d in self.warnings):
            return
        self.warnings.append(Diagnostic(pos, message, self.file, self.source))

    def und_comparison(self, e: A.Binary) -> None:
        """A comparison with Und (a NaN constant) has a fixed result: warn, pointing at IsUnd."""
        for side, other in ((e.right, e.left), (e.left, e.right)):
            value = side.const_value
            if isinstance(value, float) and math.isnan(value) and other.const_value is None:
                what = describe_expr(other)
                what = what if what != "expression" else "x"
                always, use = ("TRUE", f"NOT IsUnd({what})") if e.op == "#" else ("FALSE", f"IsUnd({what})")
                self.warning(
                    e.pos,
                    f"{what} {e.op} Und is always {always} (Und equals no value, not even Und): "
                    f"use {use} (FROM Robot IMPORT IsUnd)",
                )
                return

    # ------------------------------------------------------------ modules

    @collector_paused
    def check_module(self, mod: A.Module) -> ModuleInfo:
        self.scope = Scope(mod.name.name, 0, self.universe)
        self.info = ModuleInfo(mod.name.name, self.scope)
        if mod.end_name.name != mod.name.name:
            self.error(
                mod.end_name.pos, f"module name at END is {mod.end_name.name}, expected {mod.name.name}"
            )
        if mod.implementation:
            self.error(mod.pos, "an implementation module is not a program: run the program that imports it")
        for imp in mod.imports:
            self.import_(imp)
        self.declarations(mod.decls)
        if mod.body:
            self.statements(mod.body)
        if self.errors:
            raise CompileErrors(self.errors)
        self.reveal_all()
        return self.info

    @collector_paused
    def check_definition(self, tree: A.DefinitionModule) -> ModuleInfo:
        """`april check Name.def`: the definition module alone (and the definitions it imports)."""
        self.begin_session(tree.name.name)
        self.with_implementations = False
        self.defining.append(tree.name.name)
        self.definition_body(tree)
        if self.errors:
            raise CompileErrors(self.errors)
        assert self.info is not None
        return self.info

    @collector_paused
    def check_implementation(self, tree: A.Module, filename: str) -> ModuleInfo:
        """`april check Name.mod` of an implementation module: it against its definition (and
        the modules they import), as a program importing Name would have them checked."""
        name = tree.name.name
        self.begin_session(f"<check {name}>")
        definition = self.loader.find_definition(name) if self.loader is not None else None
        if definition is None:
            self.file, self.source = None, None
            self.error(tree.name.pos, f"no definition module {name}.def for implementation module {name}")
        else:
            self.load_user_module(name, definition, tree.name.pos)
            assert self.info is not None
            checked = [u.file for u in self.info.units if u.name == name]
            if checked and os.path.abspath(checked[0]) != os.path.abspath(filename):
                self.error(tree.name.pos, f"the implementation of {name} found first is {checked[0]}")
        if self.errors:
            raise CompileErrors(self.errors)
        assert self.info is not None
        return self.info

    def begin_session(self, name: str = "REPL") -> ModuleInfo:
        """For the REPL: an empty module scope that later inputs extend."""
        self.scope = Scope(name, 0, self.universe)
        self.info = ModuleInfo(name, self.scope)
        return self.info

    def load_module(self, name: str, pos: A.Pos) -> ModuleSym | None:
        if name in self.modules:
            return self.modules[name]
        if name == "SYSTEM":
            self.modules[name] = system_module(self.universe)
            return self.modules[name]
        if name in self.defining:
            cycle = " -> ".join([*self.defining[self.defining.index(name) :], name])
            self.error(pos, f"import cycle among definition modules: {cycle}")
            return None
        path = self.loader.find_definition(name) if self.loader is not None else None
        if path is not None:
            return self.load_user_module(name, path, pos)
        native = self.natives.get(name)
        if native is None:
            where = f" (no {name}.def beside the program, along -I or APRIL_PATH)" if self.loader else ""
            self.error(pos, f"unknown module {name}{where}")
            return None
        try:
            tree = parse_interface(native)
        except CompileErrors as e:
            self.error(pos, f"interface of module {name} does not compile: {e}")
            return None
        modsym = ModuleSym(name, pos)
        saved_scope, saved_proc = self.scope, self.proc
        # The interface is checked in its own scope; its errors are the library's fault.
        self.scope = Scope(name, 0, self.universe)
        self.proc = None
        for imp in tree.imports:
            self.import_(imp)
        for decl in tree.decls:
            if isinstance(decl, A.TypeDecl) and decl.typ is None:
                members = native.unions.get(decl.name.name, ())
                t = T.Opaque(decl.name.name, name, tuple(members))
                self.scope.symbols[decl.name.name] = TypeSym(decl.name.name, decl.pos, t)
            elif isinstance(decl, A.ProcForward):
                ptype = self.proc_heading_type(decl.heading)
                sym = ProcSym(decl.heading.name.name, decl.pos, ptype, 1, f"{name}.{decl.heading.name.name}")
                sym.native_module = name
                sym.param_names = [n.name for fp in decl.heading.params for n in fp.names]
                if sym.name not in native.procs:
                    self.error(pos, f"module {name} does not implement {sym.name}")
                self.scope.symbols[sym.name] = sym
            elif isinstance(decl, A.VarDecl):
                vt = self.type_expr(decl.typ)
                for n in decl.names:
                    v = VarSym(n.name, n.pos, vt, 0, -1, native_module=name)
                    self.scope.symbols[n.name] = v
            else:
                self.declaration(decl)
        for cname, (value, tname) in native.constants.items():
            tsym = self.scope.symbols.get(tname) or self.universe.symbols.get(tname)
            ctype = tsym.type if isinstance(tsym, TypeSym) else ERROR
            self.scope.symbols[cname] = ConstSym(cname, None, ctype, value)
        # Union types: resolve member names to the opaque types now that all are declared.
        for union in self.scope.symbols.values():
            if isinstance(union, TypeSym) and isinstance(union.type, T.Opaque) and union.type.members:
                union.type.member_types = [
                    type_of(self.scope.symbols[m]) for m in union.type.members if m in self.scope.symbols
                ]
        modsym.exports = {
            k: v for k, v in self.scope.symbols.items() if v.pos is not None or k in native.constants
        }
        for k, exported in self.scope.symbols.items():
            if isinstance(exported, TypeSym | ConstSym | ProcSym | VarSym):
                modsym.exports[k] = exported
        self.scope, self.proc = saved_scope, saved_proc
        self.modules[name] = modsym
        assert self.info is not None
        self.info.natives[name] = native
        return modsym

    def import_(self, imp: A.Import, outside: Scope | None = None) -> None:
        """An import of a module, or (outside: the scope around a local module) of a local module."""
        if imp.module is None:
            for n in imp.names:
                sym = self.find_in(outside, n.name) if outside is not None else None
                if outside is not None and sym is None and not self.is_module_name(n.name):
                    self.error(n.pos, f"{n.name} is not declared outside module {self.scope.owner}")
                    continue
                sym = sym or self.load_module(n.name, n.pos)
                if sym is not None:
                    self.declare(n.name, sym, n.pos)
                    if isinstance(sym, TypeSym) and isinstance(sym.type, T.Enum) and outside is not None:
                        self.import_enum_constants(sym.type, outside.lookup)
            return
        modsym = outside.lookup(imp.module.name) if outside is not None else None
        later = outside.pending.get(imp.module.name) if outside is not None else None
        if not isinstance(modsym, ModuleSym) and isinstance(later, A.LocalModule) and outside is not None:
            self.declare_on_demand(outside, later)  # a local module declared further down (gm2)
            modsym = outside.lookup(imp.module.name)
        if outside is not None and (id(outside), imp.module.name) in self.local_in_progress:
            self.error(
                imp.module.pos,
                f"local modules {imp.module.name} and {self.scope.owner} import from each other "
                "(APRIL checks one of them before the other)",
            )
            return
        if not isinstance(modsym, ModuleSym):
            modsym = self.load_module(imp.module.name, imp.module.pos)
        if modsym is None:
            return
        for n in imp.names:
            sym = modsym.exports.get(n.name)
            if sym is None:
                hint = unexported_name_hint(n.name, modsym.exports)
                self.error(n.pos, f"module {imp.module.name} does not export {n.name}{hint}")
                continue
            self.declare(n.name, sym, n.pos)
            if imp.module.name == "Storage":
                self.imported_storage.add(n.name)
            if isinstance(sym, TypeSym) and isinstance(sym.type, T.Enum):
                self.import_enum_constants(sym.type, modsym.exports.get)

    def import_enum_constants(self, enum: T.Enum, find: Any) -> None:
        """Importing (or exporting) an enumeration type brings its constants along (PIM, gm2)."""
        for i, v in enumerate(enum.values):
            c = find(v)
            if not (isinstance(c, ConstSym) and c.type is enum):
                # the type re-exported under another module's name (TYPE C = Colors.C): its
                # constants are the type's, whatever that module exports
                c = ConstSym(v, None, enum, i)
            if v not in self.scope.symbols:
                self.scope.symbols[v] = c

    def is_module_name(self, name: str) -> bool:
        """Whether a module of that name is loaded, built in, or on the search path."""
        if name in self.modules or name in self.natives:
            return True
        return self.loader is not None and self.loader.find_definition(name) is not None

    # ------------------------------------------------------------ separate modules

    def enter_file(self, file: str, source: str, scope: Scope) -> _FileContext:
        """Turn to another module's file: its names in scope, its variables among the globals."""
        saved = _FileContext(
            self.scope,
            self.proc,
            self.file,
            self.source,
            self.loop_depth,
            self.withs,
            self.prefix,
            self.implementing,
            self.pending_pointers,
            self.local_stack,
        )
        assert self.info is not None
        scope.share_frame(self.info.scope)
        self.scope, self.proc, self.file, self.source = scope, None, file, source
        self.loop_depth, self.withs, self.prefix, self.implementing = 0, [], "", None
        self.pending_pointers, self.local_stack = [], []
        return saved

    def leave_file(self, saved: _FileContext) -> None:
        self.scope, self.proc, self.file, self.source = saved.scope, saved.proc, saved.file, saved.source
        self.loop_depth, self.withs, self.prefix = saved.loop_depth, saved.withs, saved.prefix
        self.implementing, self.pending_pointers = saved.implementing, saved.pending_pointers
        self.local_stack = saved.local_stack

    def adopt(self, failure: CompileErrors, file: str, source: str) -> None:
        """The errors found parsing another file, under that file's name."""
        for d in failure.diagnostics:
            self.errors.append(Diagnostic(d.pos, d.message, file, source))

    def read_module_file(self, path: str, pos: A.Pos) -> Any:
        assert self.loader is not None
        found = self.loader.read(path)
        if isinstance(found, str):
            self.error(pos, found)
            return None
        return found

    def load_user_module(self, name: str, path: str, pos: A.Pos) -> ModuleSym | None:
        """A user module: check its definition, then (running a program) its implementation."""
        from april_lang.parser import parse_definition

        found = self.read_module_file(path, pos)
        if found is None:
            return None
        try:
            tree = parse_definition(found.text, path)
        except CompileErrors as e:
            self.adopt(e, path, found.text)
            return None
        saved = self.enter_file(path, found.text, Scope(name, 0, self.universe))
        if tree.name.name != name:
            self.error(tree.name.pos, f"{path} holds definition module {tree.name.name}, expected {name}")
        self.defining.append(name)
        modsym = self.definition_body(tree)
        modsym.file = path
        self.defining.pop()
        definition_scope = self.scope
        self.definitions[name] = definition_scope
        self.leave_file(saved)
        self.modules[name] = modsym
        if self.with_implementations:
            self.load_implementation(name, path, definition_scope, pos)
        return modsym

    def definition_body(self, tree: A.DefinitionModule) -> ModuleSym:
        """The declarations of a definition module in self.scope: what it exports."""
        name = tree.name.name
        for imp in tree.imports:
            self.import_(imp)
        imported = set(self.scope.symbols)
        self.expect_declarations(tree.decls)
        for decl in tree.decls:
            if id(decl) in self.scope.early:
                continue  # declared on demand, by a use before it
            if isinstance(decl, A.TypeDecl) and decl.typ is None:
                opaque = T.Opaque(decl.name.name, name, pointer=True)
                self.declare(decl.name.name, TypeSym(decl.name.name, decl.name.pos, opaque), decl.name.pos)
            elif isinstance(decl, A.ProcForward):
                h = decl.heading
                sym = ProcSym(h.name.name, h.name.pos, self.proc_heading_type(h), 1, f"{name}.{h.name.name}")
                sym.param_names = [n.name for fp in h.params for n in fp.names]
                sym.defined_in = name
                self.declare(h.name.name, sym, h.name.pos)
            else:
                self.declaration(decl)
        self.resolve_pointers()
        self.scope.pending, self.scope.early = {}, set()
        exports = {k: v for k, v in self.scope.symbols.items() if k not in imported}
        return ModuleSym(name, tree.name.pos, exports)

    def load_implementation(self, name: str, definition: str, definition_scope: Scope, pos: A.Pos) -> None:
        from april_lang.parser import parse_module

        assert self.loader is not None and self.info is not None
        path = self.loader.find_implementation(name, definition)
        if path is None:
            self.error(pos, f"module {name} has no implementation: no {name}.mod or {name}.april")
            return
        found = self.read_module_file(path, pos)
        if found is None:
            return
        try:
            tree = parse_module(found.text, path)
        except CompileErrors as e:
            self.adopt(e, path, found.text)
            return
        saved = self.enter_file(path, found.text, Scope(name, 0, self.universe))
        if not tree.implementation or tree.name.name != name:
            self.error(tree.name.pos, f"{path} must hold IMPLEMENTATION MODULE {name}")
            self.leave_file(saved)
            return
        hidden = self.hide_opaque_types()  # an importer's implementation keeps its secrets
        self.scope.symbols.update(definition_scope.symbols)  # what the definition declares and imports
        self.implementing, self.prefix = name, f"{name}."
        self.undeclared_opaque_types(name, definition_scope, tree)
        for imp in tree.imports:
            self.import_(imp)
        self.declarations(tree.decls)
        self.check_implemented(name, definition_scope, tree)
        if tree.body:
            self.statements(tree.body)
        self.hide_opaque_types()
        self.reveal_opaque_types(hidden)
        self.info.units.append(UnitInfo(name, path, found.text, tree))
        self.leave_file(saved)

    def check_implemented(self, name: str, definition_scope: Scope, tree: A.Module) -> None:
        """Every procedure the definition declares has a body, every opaque type a declaration."""
        for sym in definition_scope.symbols.values():
            if isinstance(sym, ProcSym) and sym.defined_in == name and sym.decl is None:
                message = f"procedure {sym.name} of definition module {name} is not implemented"
                self.error(tree.end_name.pos, message)

    def undeclared_opaque_types(self, name: str, definition_scope: Scope, tree: A.Module) -> None:
        """An opaque type the implementation does not declare is an error (at its END, where gm2
        reports it); its uses there are then not errors of their own."""
        declared = {d.name.name for d in tree.decls if isinstance(d, A.TypeDecl)}
        for sym in definition_scope.symbols.values():
            opaque = sym.type if isinstance(sym, TypeSym) else None
            if isinstance(opaque, T.Opaque) and opaque.module == name and sym.name not in declared:
                self.error(tree.end_name.pos, f"opaque type {sym.name} of module {name} is not declared here")
                opaque.full = ERROR
                self.opaque_types.append((opaque, ERROR))

    def reveal_opaque(self, d: A.TypeDecl, opaque: T.Opaque) -> None:
        """TYPE T = ... in the implementation of T's module: T is that type there (and for the compiler)."""
        assert d.typ is not None  # an implementation module's TYPE T = ... (opaque only in a definition)
        full = self.type_expr(d.typ, d.name.name)
        if full is ERROR:
            return
        if not isinstance(T.base_of(full), T.Pointer) and T.base_of(full) is not T.ADDRESS:
            self.error(d.typ.pos, f"opaque type {d.name.name} must be declared as a pointer type")
            opaque.full = ERROR  # reported: its uses here are not errors of their own
            self.opaque_types.append((opaque, ERROR))
            return
        opaque.full = full
        self.opaque_types.append((opaque, full))
        self.all_opaque_types.append((opaque, full))

    def hide_opaque_types(self) -> list[tuple[T.Opaque, T.Type]]:
        """Make the revealed opaque types opaque again (while a client is checked)."""
        for opaque, _ in self.opaque_types:
            opaque.full = None
        hidden, self.opaque_types = self.opaque_types, []
        return hidden

    def reveal_opaque_types(self, hidden: list[tuple[T.Opaque, T.Type]]) -> None:
        """Reveal the hidden ones again (back in their implementation)."""
        self.opaque_types = hidden
        for opaque, full in hidden:
            opaque.full = full

    def reveal_all(self) -> None:
        """After checking: the compiler sees every opaque type as its full type."""
        for opaque, full in self.all_opaque_types:
            opaque.full = full

    def hide_all(self) -> None:
        """Before checking more input (the REPL): opaque types are opaque again."""
        for opaque, _ in self.all_opaque_types:
            opaque.full = None

    def implements(self, d: A.ProcDecl) -> ProcSym | None:
        """The procedure of the definition module that the declaration d gives a body: declared
        in the implementation itself, or in a local module of it that exports the name (gm2)."""
        name = d.heading.name.name
        scope = self.scope
        for m, outside in reversed(self.local_stack):
            if m.qualified or name not in {n.name for n in m.exports}:
                break
            scope = outside  # exported unqualified into the scope around the local module
        old = scope.symbols.get(name)
        if self.proc is None and isinstance(old, ProcSym) and old.decl is None:
            if self.implementing is not None and old.defined_in == self.implementing:
                return old
        return None

    def match_heading(self, sym: ProcSym, d: A.ProcDecl, impl: T.ProcType) -> None:
        """The implementation's heading must say what the definition's says."""
        where = f"definition module {self.implementing}"
        h = d.heading
        params = [(n, fp) for fp in h.params for n in fp.names]
        if len(params) != len(sym.type.params):
            self.error(
                h.name.pos,
                f"procedure {sym.name} has {len(params)} parameters here, "
                f"{len(sym.type.params)} in its {where}",
            )
            return
        for i, ((n, fp), p, q) in enumerate(zip(params, sym.type.params, impl.params, strict=True), 1):
            if p.is_var != q.is_var:
                said = "a VAR parameter" if p.is_var else "a value parameter"
                self.error(n.pos, f"parameter {i} ({n.name}) of {sym.name} is {said} in its {where}")
            elif not self.same(p.type, q.type):
                self.error(
                    fp.typ.pos,
                    f"parameter {i} ({n.name}) of {sym.name} has type "
                    f"{type_name(q.type)} here, {type_name(p.type)} in its {where}",
                )
        a, b = sym.type.result, impl.result
        if (a is None) != (b is None) or (a is not None and b is not None and not self.same(a, b)):
            pos = h.result.pos if h.result is not None else h.name.pos
            self.error(pos, f"result of {sym.name} is {type_name(b)} here, {type_name(a)} in its {where}")

    # ------------------------------------------------------------ local modules

    def local_module(self, m: A.LocalModule) -> None:
        """A local module: only what it imports is visible inside, only what it exports outside."""
        outside = self.scope
        self.scope_prefixes[id(outside)] = self.prefix  # (a later local module it imports from)
        self.local_in_progress.add((id(outside), m.name.name))
        self.local_stack.append((m, outside))
        scope = Scope(f"{m.name.name}", outside.level, self.universe)
        scope.share_frame(outside)
        saved = (self.scope, self.prefix, self.loop_depth, self.withs, self.pending_pointers)
        self.scope, self.prefix = scope, f"{self.prefix}{m.name.name}."
        for imp in m.imports:
            self.import_(imp, outside)
        self.declarations(m.decls)
        if m.body:
            self.loop_depth, self.withs = 0, []
            saved_body, self.in_module_body = self.in_module_body, m.name.name
            self.statements(m.body)
            self.in_module_body = saved_body
        modsym = ModuleSym(m.name.name, m.name.pos)
        for n in m.exports:
            sym = scope.symbols.get(n.name)
            if sym is None:
                self.error(n.pos, f"module {m.name.name} exports {n.name}, which it does not declare")
                continue
            modsym.exports[n.name] = sym
        self.scope, self.prefix, self.loop_depth, self.withs, self.pending_pointers = saved
        self.local_in_progress.discard((id(outside), m.name.name))
        self.local_stack.pop()
        self.declare(m.name.name, modsym, m.name.pos)
        if not m.qualified:
            for n in m.exports:
                sym = modsym.exports.get(n.name)
                if sym is not None:
                    self.declare(n.name, sym, n.pos)
                    if isinstance(sym, TypeSym) and isinstance(sym.type, T.Enum):
                        self.import_enum_constants(sym.type, scope.symbols.get)

    def declare(self, name: str, sym: Symbol, pos: A.Pos) -> None:
        if name in self.scope.symbols and self.scope.level >= 0:
            old = self.scope.symbols[name]
            if self.scope.level == 0 and self.scope.owner == "REPL":
                pass  # the REPL lets a declaration replace an earlier one
            elif old is not sym:
                definition = self.definitions.get(self.implementing or "")
                if definition is not None and definition.symbols.get(name) is old and self.proc is None:
                    self.error(pos, f"{name} is already declared in definition module {self.implementing}")
                else:
                    self.error(pos, f"{name} is already declared in this scope")
                return
        self.scope.symbols[name] = sym

    # ------------------------------------------------------------ declarations

    def declarations(self, decls: list[A.Decl]) -> None:
        self.pending_pointers = []
        self.expect_declarations(decls)
        for i, d in enumerate(decls):
            if id(d) in self.scope.early:
                continue  # declared on demand, by a use before it
            if isinstance(d, A.LocalModule):
                # Procedures declared before the module that it imports: name them first (only
                # those: another one's heading may name a type the module exports).
                self.resolve_pointers()
                imported = {n.name for imp in d.imports if imp.module is None for n in imp.names}
                for earlier in decls[:i]:
                    if isinstance(earlier, A.ProcDecl) and earlier.heading.name.name in imported:
                        self.proc_decl_heading(earlier)
                if self.scope.pending.get(d.name.name) is d:
                    del self.scope.pending[d.name.name]
                self.local_module(d)
            elif not isinstance(d, A.ProcDecl):
                self.declaration(d)
        self.resolve_pointers()
        self.scope.pending, self.scope.early = {}, set()
        procs = [d for d in decls if isinstance(d, A.ProcDecl)]
        for d in decls:
            if isinstance(d, A.ProcDecl):
                self.proc_decl_heading(d)
        for d in procs:
            self.proc_body(d)

    def expect_declarations(self, decls: list[A.Decl]) -> None:
        """The names a declaration section's constants and types declare, and enumerations'
        constants, as pending: a use before the declaration declares it then (gm2 resolves names
        over the whole block)."""
        pending = self.scope.pending
        for d in decls:
            if isinstance(d, A.ConstDecl) or (isinstance(d, A.TypeDecl) and d.typ is not None):
                for name in declared_names(d):
                    pending.setdefault(name, d)
            elif isinstance(d, A.LocalModule):
                pending.setdefault(d.name.name, d)  # (for an earlier local module importing from it)

    def declare_on_demand(self, scope: Scope, decl: A.Decl) -> None:
        """A pending declaration of scope, checked now because a name it declares is used."""
        scope.early.add(id(decl))
        saved = self.scope
        self.scope = scope
        self.declaration(decl)
        self.scope = saved

    def find(self, name: str, pos: A.Pos | None, resolve: bool = True) -> Symbol | None:
        """The symbol a name denotes here; a constant or type declared further down the section is
        declared first (resolve; not for a pointer's target, which may be declared after it)."""
        scope: Scope | None = self.scope
        while scope is not None:
            sym = scope.symbols.get(name)
            if sym is None and resolve and name in scope.pending:
                self.declare_on_demand(scope, scope.pending[name])
                sym = scope.symbols.get(name)
            cycle = (id(scope), name) in self.in_progress
            if cycle and resolve and (sym is None or (isinstance(sym, TypeSym) and sym.type is ERROR)):
                if pos is not None:
                    self.error(pos, f"{name} is declared in terms of itself (a cycle of declarations)")
                return sym or ConstSym(name, None, ERROR, None)  # (of type ERROR: reported once)
            if sym is not None:
                return sym
            scope = scope.parent
        return None

    def find_in(self, scope: Scope, name: str) -> Symbol | None:
        """find, from another scope (what a local module imports from the scope around it)."""
        saved = self.scope
        self.scope = scope
        try:
            return self.find(name, None)
        finally:
            self.scope = saved

    def declaration(self, d: A.Decl) -> None:
        if isinstance(d, A.LocalModule):  # declared on demand: FROM M IMPORT in an earlier one
            if self.scope.pending.get(d.name.name) is d:
                del self.scope.pending[d.name.name]
            saved, self.prefix = self.prefix, self.scope_prefixes.get(id(self.scope), self.prefix)
            self.local_module(d)
            self.prefix = saved
            return
        if isinstance(d, A.ConstDecl | A.TypeDecl):
            pending = self.scope.pending
            for name in declared_names(d):
                if pending.get(name) is d:
                    del pending[name]
            key = (id(self.scope), d.name.name)
            self.in_progress.add(key)
            try:
                self.declaration_of(d)
            finally:
                self.in_progress.discard(key)
            return
        self.declaration_of(d)

    def declaration_of(self, d: A.Decl) -> None:
        if isinstance(d, A.ConstDecl):
            t = self.value_expr(d.value)
            if d.value.const_value is None and not is_nil(d.value) and t is not ERROR:
                self.error(d.value.pos, "constant expression expected")
            self.declare(d.name.name, ConstSym(d.name.name, d.name.pos, t, d.value.const_value), d.name.pos)
        elif isinstance(d, A.TypeDecl):
            if d.typ is None:
                self.error(d.pos, "opaque types are allowed only in definition modules")
                return
            old = self.scope.symbols.get(d.name.name)
            if (
                isinstance(old, TypeSym)
                and isinstance(old.type, T.Opaque)
                and old.type.module == self.implementing
                and old.type.full is None
            ):
                self.reveal_opaque(d, old.type)
                return
            sym = TypeSym(d.name.name, d.name.pos, ERROR)
            self.declare(d.name.name, sym, d.name.pos)
            if isinstance(d.typ, A.PointerType) and not isinstance(d.typ.target, A.NamedType):
                # POINTER TO RECORD next: List END: the pointer is the type while its target is
                # checked, so that the target may name it (no cycle: a pointer is one word)
                ptr = T.Pointer(d.name.name, None)
                sym.type = d.typ.type = ptr
                self.pending_pointers.append((ptr, d.typ.target, self.scope))
                return
            t = self.type_expr(d.typ, d.name.name)
            sym.type = t
            if not t.name:
                t.name = d.name.name
        elif isinstance(d, A.VarDecl):
            t = self.type_expr(d.typ)
            for n in d.names:
                v = VarSym(n.name, n.pos, t, self.scope.level, self.scope.new_slot())
                self.declare(n.name, v, n.pos)
        elif isinstance(d, A.ProcDecl):
            self.proc_decl_heading(d)
            self.proc_body(d)
        elif isinstance(d, A.ProcForward):
            self.error(d.pos, "a procedure heading without body belongs in a definition module")

    def resolve_pointers(self) -> None:
        """The targets of the section's pointer types: named ones looked up, inline ones checked
        (in the scope of the pointer's declaration; they may declare pointers in turn)."""
        while self.pending_pointers:
            pending, self.pending_pointers = self.pending_pointers, []
            for ptr, target, scope in pending:
                if isinstance(target, A.NamedType):
                    self.named_target(ptr, target, scope)
                else:
                    saved, self.scope = self.scope, scope
                    ptr.target = self.type_expr(target)
                    self.scope = saved

    def named_target(self, ptr: T.Pointer, named: A.NamedType, scope: Scope) -> None:
        sym = self.lookup_qual(named.name, scope)
        if isinstance(sym, TypeSym):
            ptr.target = sym.type
            named.type = sym.type
        else:
            self.error(named.pos, f"undeclared type {'.'.join(named.name.parts)}")
            ptr.target = ERROR

    def unknown_name_hint(self, name: str) -> str:
        """ "; did you mean ...?" or which library module exports name (april_lang/suggest.py)."""
        if name in SYSTEM_NAMES:
            return f" (module SYSTEM exports it: FROM SYSTEM IMPORT {name})"
        in_scope = [n for r, _ in self.withs for n in r.fields]
        scope: Scope | None = self.scope
        while scope is not None:
            in_scope.extend(scope.symbols)
            scope = scope.parent
        library = {}
        for module, native in self.natives.items():
            try:
                library[module] = interface_names(parse_interface(native))
            except CompileErrors:
                continue  # reported where the module is imported
        return unknown_name_hint(name, in_scope, library)

    def lookup_qual(self, q: A.QualIdent, scope: Scope | None = None, resolve: bool = True) -> Symbol | None:
        sym = scope.lookup(q.parts[0]) if scope is not None else self.find(q.parts[0], q.pos, resolve)
        for part in q.parts[1:]:
            if isinstance(sym, ModuleSym):
                sym = sym.exports.get(part)
            else:
                return None
        return sym

    def named_type(self, q: A.QualIdent) -> T.Type:
        sym = self.lookup_qual(q)
        if sym is None:
            hint = self.unknown_name_hint(q.parts[0]) if q.parts[0] in SYSTEM_NAMES else ""
            self.error(q.pos, f"undeclared type {'.'.join(q.parts)}{hint}")
            return ERROR
        if not isinstance(sym, TypeSym):
            self.error(q.pos, f"{'.'.join(q.parts)} is not a type")
            return ERROR
        if isinstance(sym.type, T.Opaque) and sym.type.full is ERROR:
            return ERROR  # an opaque type its implementation forgot to declare (reported)
        return sym.type

    def const_int(self, e: A.Expr) -> int | None:
        t = self.value_expr(e)
        v = e.const_value
        if t is ERROR:
            return None
        if v is None:
            self.error(e.pos, "constant expression expected")
            return None
        if isinstance(v, str) and len(v) == 1:
            return ord(v)
        if isinstance(v, bool | int):
            return int(v)
        self.error(e.pos, "constant of an ordinal type expected")
        return None

    def type_expr(self, te: A.TypeExpr | A.FormalType, name: str = "") -> T.Type:
        t = self._type_expr(te, name)
        if isinstance(te, A.TypeExpr):
            te.type = t
        return t

    def _type_expr(self, te: Any, name: str) -> T.Type:
        if isinstance(te, A.NamedType):
            return self.named_type(te.name)
        if isinstance(te, A.EnumType):
            t = T.Enum(name, [n.name for n in te.names])
            for i, n in enumerate(te.names):
                self.declare(n.name, ConstSym(n.name, n.pos, t, i), n.pos)
            return t
        if isinstance(te, A.SubrangeType):
            base = self.named_type(te.base) if te.base is not None else None
            lo_t = self.value_expr(te.lo)
            self.value_expr(te.hi)
            lo, hi = self.const_int(te.lo), self.const_int(te.hi)
            if lo is None or hi is None:
                return ERROR
            if lo > hi:
                self.error(te.pos, f"empty subrange [{lo}..{hi}]")
            if base is None:
                b = T.base_of(lo_t)
                if b is T.CHAR or (isinstance(lo_t, T.StringType) and lo_t.length == 1):
                    base = T.CHAR
                elif isinstance(b, T.Enum):
                    base = b
                else:
                    base = WHOLE
            return T.Subrange(name, base, lo, hi)
        if isinstance(te, A.ArrayType):
            elem = self.type_expr(te.elem)
            for ix in reversed(te.index_types):
                it = self.type_expr(ix)
                if it is ERROR:
                    elem = ERROR
                    continue
                whole = not isinstance(it, T.Subrange) and T.base_of(it) in (T.INTEGER, T.CARDINAL, T.LONGINT)
                if not T.is_ordinal(it) or whole:  # (INTEGER[-1..2] is a subrange: an index type)
                    self.error(ix.pos, "array index type must be a subrange, an enumeration, CHAR or BOOLEAN")
                    elem = ERROR
                    continue
                lo, hi = T.ordinal_range(it)
                elem = T.Array("", it, elem, lo, hi - lo + 1)
                if type_size(elem) > MAX_TYPE_SIZE:
                    return self.too_large(te, elem)
            if elem is not ERROR:
                elem.name = name
            return elem
        if isinstance(te, A.RecordType):
            rec = T.Record(name)
            self.record_fields(te.fields, rec)
            if type_size(rec) > MAX_TYPE_SIZE:
                return self.too_large(te, rec)
            return rec
        if isinstance(te, A.SetType):
            base = self.type_expr(te.base)
            if base is ERROR:
                return ERROR
            if not T.is_ordinal(base):
                self.error(te.base.pos, "set base type must be an ordinal type")
                return ERROR
            lo, hi = T.ordinal_range(base)
            if lo < 0 or hi - lo + 1 > MAX_SET_ELEMENTS:
                self.error(
                    te.base.pos,
                    f"set base type has too many elements ({hi - lo + 1}; the limit is {MAX_SET_ELEMENTS})",
                )
                return ERROR
            return T.SetType(name, base, lo, hi)
        if isinstance(te, A.PointerType):
            ptr = T.Pointer(name, None)
            if isinstance(te.target, A.NamedType):
                sym = self.lookup_qual(te.target.name, resolve=False)
                if isinstance(sym, TypeSym) and sym.type is not ERROR:
                    ptr.target = sym.type
                else:
                    # A forward reference: resolved at the end of the declaration section.
                    self.pending_pointers.append((ptr, te.target, self.scope))
            else:
                # checked at the end of the declaration section too: it may name types declared
                # after it, or types being declared (a = ARRAY [0..2] OF p; p = POINTER TO
                # RECORD f: a END: no cycle, a pointer is one word)
                self.pending_pointers.append((ptr, te.target, self.scope))
            return ptr
        if isinstance(te, A.ProcType):
            params = [T.Param(is_var, self.formal_type(ft)) for is_var, ft in te.params]
            result = self.named_type(te.result) if te.result else None
            return T.ProcType(name, params, result)
        if isinstance(te, A.FormalType):
            return self.formal_type(te)
        return ERROR

    def too_large(self, te: A.TypeExpr, t: T.Type) -> T.Type:
        self.error(
            te.pos, f"the type is too large ({type_size(t)} bytes; the limit is {MAX_TYPE_SIZE >> 20} MiB)"
        )
        return ERROR

    def record_fields(self, fields: list, rec: T.Record, layout: list | None = None) -> None:
        """Declares the fields of a field list sequence in rec (variant parts flattened) and
        lays them out in layout (rec's own by default: names, and variant parts as T.Variants)."""
        items = rec.layout if layout is None else layout
        for fl in fields:
            if isinstance(fl, A.FieldList):
                t = self.type_expr(fl.typ)
                for n in fl.names:
                    if n.name in rec.fields:
                        self.error(n.pos, f"field {n.name} is declared twice")
                        continue
                    rec.fields[n.name] = T.RecordField(n.name, t, len(rec.fields))
                    items.append(n.name)
            elif isinstance(fl, A.VariantPart):
                self.variant_part(fl, rec, items)

    def variant_part(self, fl: A.VariantPart, rec: T.Record, items: list[str | T.Variants]) -> None:
        tag_t = self.named_type(fl.tag_type)
        if fl.tag is not None:
            rec.fields[fl.tag.name] = T.RecordField(fl.tag.name, tag_t, len(rec.fields))
            items.append(fl.tag.name)
        union = T.Variants()
        items.append(union)
        for labels, flist in fl.variants:
            for lab in labels:
                self.value_expr(lab.lo)
                if lab.hi is not None:
                    self.value_expr(lab.hi)
            union.arms.append([])
            self.record_fields(flist, rec, union.arms[-1])
        if fl.else_fields:
            union.arms.append([])
            self.record_fields(fl.else_fields, rec, union.arms[-1])

    def formal_type(self, ft: A.FormalType) -> T.Type:
        t = self.named_type(ft.name)
        if ft.open_array:
            return T.OpenArray("", t)
        return t

    def proc_heading_type(self, h: A.ProcHeading) -> T.ProcType:
        params: list[T.Param] = []
        for fp in h.params:
            t = self.formal_type(fp.typ)
            for _ in fp.names:
                params.append(T.Param(fp.is_var, t))
        result = self.named_type(h.result) if h.result else None
        if result is not None and T.is_aggregate(result):
            pass  # gm2 allows structured results; so do we
        return T.ProcType("", params, result)

    def proc_decl_heading(self, d: A.ProcDecl) -> None:
        if d.symbol is not None:
            return
        h = d.heading
        ptype = self.proc_heading_type(h)
        defined = self.implements(d)
        if defined is not None:
            # The body of a procedure of the definition module: clients call the same symbol.
            self.match_heading(defined, d, ptype)
            defined.decl, d.symbol, defined.file = d, defined, self.file
            self.scope.symbols.setdefault(h.name.name, defined)  # (a local module's, to export)
            d.impl_type = ptype  # the parameters as the implementation names them
            assert self.info is not None
            self.info.procs.append(defined)
            return
        level = self.scope.level + 1
        qual = self.prefix + h.name.name if self.proc is None else f"{self.proc.qualname}.{h.name.name}"
        sym = ProcSym(h.name.name, h.name.pos, ptype, level, qual, d)
        sym.file = self.file
        sym.param_names = [n.name for fp in h.params for n in fp.names]
        d.symbol = sym
        self.declare(h.name.name, sym, h.name.pos)
        if d.end_name.name != h.name.name:
            self.error(d.end_name.pos, f"procedure name at END is {d.end_name.name}, expected {h.name.name}")
        assert self.info is not None
        self.info.procs.append(sym)

    def proc_body(self, d: A.ProcDecl) -> None:
        sym = d.symbol
        assert sym is not None  # declared with the procedure
        if sym.scope is not None:
            return
        scope = Scope(sym.qualname, sym.level, self.scope)
        sym.scope = scope
        saved = (self.scope, self.proc, self.loop_depth, self.withs)
        self.scope, self.proc, self.loop_depth, self.withs = scope, sym, 0, []
        i = 0
        ptype = d.impl_type or sym.type
        for fp in d.heading.params:
            for n in fp.names:
                if i >= len(ptype.params):
                    break
                p = ptype.params[i]
                v = VarSym(n.name, n.pos, p.type, sym.level, scope.new_slot(), True, p.is_var)
                self.declare(n.name, v, n.pos)
                i += 1
        self.declarations(d.decls)
        if d.body:
            self.statements(d.body)
        self.scope, self.proc, self.loop_depth, self.withs = saved

    # ------------------------------------------------------------ compatibility

    def same(self, a: T.Type, b: T.Type) -> bool:
        if isinstance(a, T.Opaque) and a.full is not None:
            a = a.full
        if isinstance(b, T.Opaque) and b.full is not None:
            b = b.full
        if a is b or a is ERROR or b is ERROR:
            return True
        if isinstance(a, T.OpenArray) and isinstance(b, T.OpenArray):
            return self.same(a.elem, b.elem)
        if isinstance(a, T.Array) and isinstance(b, T.Array):
            return same_shape(a, b) and self.same(a.elem, b.elem)
        return False

    def expr_compatible(self, a: T.Type, b: T.Type) -> T.Type | None:
        """The common type of two operands, or None when they do not mix."""
        ba, bb = T.base_of(a), T.base_of(b)
        if ba is ERROR or bb is ERROR:
            return ERROR
        if self.same(ba, bb):
            return ba
        ka = ba.kind if isinstance(ba, T.Basic) else ""
        kb = bb.kind if isinstance(bb, T.Basic) else ""
        if ka == "zz" and kb in ("int", "card", "long"):
            return bb
        if kb == "zz" and ka in ("int", "card", "long"):
            return ba
        if ka == "zz" and kb == "zz":
            return WHOLE if (a is WHOLE or b is WHOLE or ba is WHOLE or bb is WHOLE) else T.ZZ
        if ka == "rr" and kb == "real":
            return bb
        if kb == "rr" and ka == "real":
            return ba
        if ka == "rr" and kb == "rr":
            return T.RR
        # The APRIL rule: an integer constant where a REAL is expected.
        if ka == "zz" and kb in ("real", "rr") and ba is T.ZZ:
            return bb
        if kb == "zz" and ka in ("real", "rr") and bb is T.ZZ:
            return ba
        if (is_char_like(a) or is_empty_string(a)) and (is_char_like(b) or is_empty_string(b)):
            return T.CHAR  # ch = "" compares with 0C (gm2), as ch := "" assigns it
        if isinstance(ba, T.ProcType) and isinstance(bb, T.ProcType) and self.proc_types_match(ba, bb):
            return ba
        if (ba is T.ADDRESS or bb is T.ADDRESS) and T.is_pointer(ba) and T.is_pointer(bb):
            return T.ADDRESS
        if ba is T.NILTYPE and (isinstance(bb, T.Pointer | T.ProcType) or is_pointer_opaque(bb)):
            return bb
        if bb is T.NILTYPE and (isinstance(ba, T.Pointer | T.ProcType) or is_pointer_opaque(ba)):
            return ba
        return None

    def assignable(self, target: T.Type, value: T.Type, expr: A.Expr | None = None) -> bool:
        if target is ERROR or value is ERROR:
            return True
        bt, bv = T.base_of(target), T.base_of(value)
        if self.same(target, value) or self.same(bt, bv):
            return True
        kt = bt.kind if isinstance(bt, T.Basic) else ""
        kv = bv.kind if isinstance(bv, T.Basic) else ""
        if kt in ("int", "card", "long", "zz") and kv in ("int", "card", "long", "zz"):
            return True  # INTEGER, CARDINAL and LONGINT are assignment compatible (PIM, gm2)
        if kt == "real" and kv in ("rr", "real"):
            return True  # REAL and LONGREAL are assignment compatible, not the same type (gm2)
        if kt == "real" and bv is T.ZZ and expr is not None and expr.const_value is not None:
            return True  # the APRIL rule
        if bt is T.CHAR and isinstance(value, T.StringType) and value.length <= 1:
            return True
        if isinstance(value, T.StringType):
            n = T.char_array_length(bt)
            if n is not None:
                return value.length <= n
        if bv is T.NILTYPE and (isinstance(bt, T.Pointer | T.ProcType) or is_pointer_opaque(bt)):
            return True
        if (bt is T.ADDRESS or bv is T.ADDRESS) and T.is_pointer(bt) and T.is_pointer(bv):
            return True  # ADDRESS and every pointer type, both ways (PIM)
        if (bt is T.WORD or bt is T.BYTE) and T.as_bits(bv) == 8 * type_size(bt):
            return True  # a WORD takes any value of its size (PIM)
        if isinstance(bt, T.ProcType) and isinstance(bv, T.ProcType):
            return self.proc_types_match(bt, bv)
        if isinstance(bt, T.Opaque) and bt.members:
            return any(self.same(m, value) for m in bt.member_types)
        return False

    def proc_types_match(self, a: T.ProcType, b: T.ProcType) -> bool:
        if len(a.params) != len(b.params):
            return False
        if (a.result is None) != (b.result is None):
            return False
        if a.result is not None and b.result is not None and not self.same(a.result, b.result):
            return False
        return all(
            p.is_var == q.is_var and self.same(p.type, q.type)
            for p, q in zip(a.params, b.params, strict=False)
        )

    def coerce(self, e: A.Expr, target: T.Type) -> None:
        """Convert a constant to the representation of the type it is used as."""
        v = e.const_value
        if v is None:
            return
        bt = T.base_of(target)
        if T.is_real(bt) and isinstance(v, int) and not isinstance(v, bool):
            e.const_value = float(v)
            e.type = T.REAL
        elif bt is T.CHAR and isinstance(v, str):
            e.const_value = ord(v) if v else 0
            e.type = T.CHAR
        if isinstance(target, T.Subrange) and isinstance(e.const_value, int):
            if not target.lo <= e.const_value <= target.hi:
                base, v = T.base_of(target), e.const_value
                shown = str(v)
                if isinstance(base, T.Enum) and 0 <= v < len(base.values):
                    shown = base.values[v]  # A, not 0, for an enumeration's subrange
                self.error(e.pos, f"constant {shown} is out of the range of {target}")
        elif (
            kind_of(bt) in ("card", "int", "long")
            and isinstance(e.const_value, int)
            and not isinstance(e.const_value, bool)
        ):
            lo, hi = T.ordinal_range(bt)
            if not lo <= e.const_value <= hi:
                self.error(e.pos, f"constant {e.const_value} is out of the range of {bt} (overflow)")

    def check_assign(self, target: T.Type, e: A.Expr, what: str) -> None:
        vt = e.type
        if not self.assignable(target, vt, e):
            self.error(e.pos, f"type mismatch: {what} {type_name(target)}, found {type_name(vt)}")
            return
        self.coerce(e, target)

    # ------------------------------------------------------------ expressions

    def expr(self, e: A.Expr) -> T.Type:
        t = self._expr(e)
        e.type = t
        return t

    def _expr(self, e: A.Expr) -> T.Type:
        # (the commonest kinds first: names and selectors, operators)
        if isinstance(e, _DESIGNATORS):
            return self.designator(e)
        if isinstance(e, A.Binary):
            return self.binary(e)
        if isinstance(e, A.IntLit):
            if abs(e.value) > MAX_WHOLE:
                self.error(e.pos, "the whole number is too large (the limit is 2^64 - 1)")
                return ERROR
            e.const_value = e.value
            return T.ZZ
        if isinstance(e, A.RealLit):
            e.const_value = e.value
            return T.RR
        if isinstance(e, A.CharLit):
            e.const_value = ord(e.value) if isinstance(e.value, str) else int(e.value)
            return T.CHAR
        if isinstance(e, A.StringLit):
            e.const_value = e.value
            return T.StringType("", len(e.value))
        if isinstance(e, A.Call):
            return self.call(e, e.func, e.args, want_value=True)
        if isinstance(e, A.Unary):
            return self.unary(e)
        if isinstance(e, A.SetLit):
            return self.set_lit(e)
        self.error(e.pos, "expression expected")
        return ERROR

    def value_expr(self, e: A.Expr) -> T.Type:
        """An expression used as a value: a type or a module is not one."""
        t = self.expr(e)
        sym = getattr(e, "symbol", None)
        if isinstance(sym, TypeSym | ModuleSym) or (isinstance(sym, StdProcSym) and t is ERROR):
            self.error(e.pos, f"{describe_sym(sym)} is not a value")
            return ERROR
        return t

    def designator(self, e: A.Expr) -> T.Type:
        if isinstance(e, A.Name):
            for rec, slot in reversed(self.withs):
                f = rec.fields.get(e.name)
                if f is not None:
                    e.symbol = WithField(slot, f)
                    return f.type
            sym = self.find(e.name, e.pos)
            if sym is None:
                self.error(e.pos, f"undeclared identifier {e.name}{self.unknown_name_hint(e.name)}")
                e.symbol = None
                return ERROR
            return self.symbol_use(e, sym)
        if isinstance(e, A.Field):
            if (
                isinstance(e.base, A.Name)
                and isinstance(self.scope.lookup(e.base.name), ModuleSym)
                and not any(e.base.name in r.fields for r, _ in self.withs)
            ):
                modsym = self.scope.lookup(e.base.name)
                assert isinstance(modsym, ModuleSym)  # as tested above
                e.base.symbol = modsym
                sym = modsym.exports.get(e.name)
                if sym is None:
                    hint = unexported_name_hint(e.name, modsym.exports)
                    self.error(e.pos, f"module {e.base.name} does not export {e.name}{hint}")
                    return ERROR
                return self.symbol_use(e, sym)
            bt = self.value_expr(e.base)
            if bt is ERROR:
                return ERROR
            selected = T.base_of(bt)
            if isinstance(selected, T.Pointer) and isinstance(selected.target, T.Record):
                self.error(e.pos, f"{e.name}: a pointer must be dereferenced with ^ before selecting a field")
                return ERROR
            if not isinstance(selected, T.Record):
                self.error(
                    e.pos, f"field selection .{e.name} on a value of type {type_name(bt)}, not a record"
                )
                return ERROR
            f = selected.fields.get(e.name)
            if f is None:
                self.error(e.pos, f"record has no field {e.name}")
                return ERROR
            e.symbol = f
            return f.type
        if isinstance(e, A.Index):
            t = self.value_expr(e.base)
            for ix in e.indices:
                it = self.value_expr(ix)
                if t is ERROR:
                    continue
                bt = T.base_of(t)
                if isinstance(bt, T.Array):
                    if it is not ERROR and not self.assignable(bt.index, it, ix):
                        self.error(
                            ix.pos,
                            f"type mismatch: index of type {type_name(bt.index)} expected, "
                            f"found {type_name(it)}",
                        )
                    elif isinstance(ix.const_value, int):
                        self.coerce(ix, bt.index)
                        if (
                            isinstance(ix.const_value, int)
                            and not bt.lo <= ix.const_value < bt.lo + bt.length
                        ):
                            self.error(
                                ix.pos,
                                f"index {ix.const_value} is out of range [{bt.lo}..{bt.lo + bt.length - 1}]",
                            )
                    elif isinstance(ix.const_value, str):
                        self.coerce(ix, T.CHAR)
                    t = bt.elem
                elif isinstance(bt, T.OpenArray):
                    if it is not ERROR and not T.is_integer(it):
                        self.error(
                            ix.pos, f"type mismatch: index of type CARDINAL expected, found {type_name(it)}"
                        )
                    t = bt.elem
                else:
                    self.error(e.pos, f"indexing a value of type {type_name(t)}, not an array")
                    t = ERROR
            return t
        if isinstance(e, A.Deref):
            t = self.value_expr(e.base)
            if t is ERROR:
                return ERROR
            bt = T.base_of(t)
            if not isinstance(bt, T.Pointer):
                self.error(e.pos, f"^ applied to a value of type {type_name(t)}, not a pointer")
                return ERROR
            return bt.target or ERROR
        return ERROR

    def symbol_use(self, e: A.Name | A.Field, sym: Symbol) -> T.Type:
        e.symbol = sym
        if isinstance(sym, ConstSym):
            e.const_value = sym.value
            return sym.type
        if isinstance(sym, VarSym):
            if self.proc is not None and 0 < sym.level < self.scope.level:
                sym.addressed = True  # a nested procedure uses it: keep it in the frame array
            return sym.type
        if isinstance(sym, ProcSym):
            return sym.type
        if isinstance(sym, TypeSym):
            return sym.type
        return ERROR

    def unary(self, e: A.Unary) -> T.Type:
        t = self.value_expr(e.operand)
        v = e.operand.const_value
        if t is ERROR:
            return ERROR
        if e.op == "NOT":
            if T.base_of(t) is not T.BOOLEAN:
                self.error(e.pos, f"NOT needs a BOOLEAN operand, found {type_name(t)}")
                return ERROR
            if v is not None:
                e.const_value = not v
            return T.BOOLEAN
        bt = T.base_of(t)
        if not (T.is_integer(bt) or T.is_real(bt)):
            self.error(e.pos, f"unary {e.op} needs a number, found {type_name(t)}")
            return ERROR
        if e.op == "-" and kind_of(bt) == "card":
            self.error(e.pos, "unary minus applied to a CARDINAL")
            return ERROR
        if v is not None:
            e.const_value = -v if e.op == "-" else v
        return bt

    def binary(self, e: A.Binary) -> T.Type:
        lt = self.value_expr(e.left)
        rt = self.value_expr(e.right)
        if lt is ERROR or rt is ERROR:
            return ERROR
        op = e.op
        if op in ("AND", "OR"):
            for side, t in ((e.left, lt), (e.right, rt)):
                if T.base_of(t) is not T.BOOLEAN:
                    self.error(side.pos, f"{op} needs BOOLEAN operands, found {type_name(t)}")
                    return ERROR
            lv, rv = e.left.const_value, e.right.const_value
            if lv is not None and rv is not None:
                e.const_value = (lv and rv) if op == "AND" else (lv or rv)
            return T.BOOLEAN
        if op == "IN":
            st = T.base_of(rt)
            if not isinstance(st, T.SetType):
                self.error(e.right.pos, f"IN needs a set on the right, found {type_name(rt)}")
                return ERROR
            if st.base is not None and not self.assignable(st.base, lt, e.left):
                self.error(
                    e.left.pos,
                    f"type mismatch: element of {type_name(st.base)} expected, found {type_name(lt)}",
                )
                return ERROR
            if st.base is None and not T.is_integer(lt):
                self.error(e.left.pos, f"type mismatch: element of BITSET expected, found {type_name(lt)}")
                return ERROR
            self.coerce(e.left, st.base or T.CARDINAL)
            lv, rv = e.left.const_value, e.right.const_value
            if lv is not None and rv is not None:
                e.const_value = bool((rv >> (lv - st.lo)) & 1) if lv >= st.lo else False
            return T.BOOLEAN
        common = self.expr_compatible(lt, rt)
        if common is None and op in ("=", "#") and T.is_real(lt) and T.is_real(rt):
            common = T.base_of(lt)  # REAL and LONGREAL are compared by = and # (gm2), no more
        if common is None:
            self.error(
                e.pos, f"type mismatch: operands of {op} have types {type_name(lt)} and {type_name(rt)}"
            )
            return ERROR
        if common is ERROR:
            return ERROR
        self.coerce(e.left, common)
        self.coerce(e.right, common)
        e.operand_type = common  # the type both operands are computed in
        if op in ("=", "#", "<", "<=", ">", ">="):
            self.und_comparison(e)
        result = self.binary_result(e, op, common)
        if result is ERROR:
            return ERROR
        lv, rv = e.left.const_value, e.right.const_value
        if lv is not None and rv is not None:
            self.fold(e, op, lv, rv, common)
        return result

    def binary_result(self, e: A.Binary, op: str, t: T.Type) -> T.Type:
        k = kind_of(t)
        numeric = k in ("int", "card", "long", "zz", "real", "rr")
        if op in ("=", "#"):
            if isinstance(t, T.Array | T.Record | T.OpenArray | T.StringType):
                self.error(e.pos, f"{op} cannot compare values of type {type_name(t)}")
                return ERROR
            if isinstance(t, T.Opaque) and not t.pointer:  # a library's FRAME, FORCE, ...: REALs inside
                self.error(e.pos, f"{op} cannot compare values of type {type_name(t)} (compare their parts)")
                return ERROR
            return T.BOOLEAN
        if op in ("<", "<=", ">", ">="):
            if numeric or T.is_ordinal(t) or (isinstance(t, T.SetType) and op in ("<=", ">=")):
                return T.BOOLEAN
            self.error(e.pos, f"{op} cannot compare values of type {type_name(t)}")
            return ERROR
        if isinstance(t, T.SetType):
            if op in ("+", "-", "*", "/"):
                return t
            self.error(e.pos, f"{op} is not a set operator")
            return ERROR
        if op == "/":
            if k in ("real", "rr"):
                return t
            self.error(e.pos, f"/ needs REAL operands, found {type_name(t)} (use DIV for whole numbers)")
            return ERROR
        if op in ("DIV", "MOD"):
            if k in ("int", "card", "long", "zz"):
                return t
            self.error(e.pos, f"{op} needs whole-number operands, found {type_name(t)}")
            return ERROR
        if op in ("+", "-", "*"):
            if numeric:
                return t
            self.error(e.pos, f"{op} needs numbers, found {type_name(t)}")
            return ERROR
        self.error(e.pos, f"unknown operator {op}")
        return ERROR

    def fold(self, e: A.Binary, op: str, a: Any, b: Any, t: T.Type) -> None:
        if isinstance(a, str):
            a = ord(a) if a else 0
        if isinstance(b, str):
            b = ord(b) if b else 0
        try:
            if isinstance(t, T.SetType):
                mask = (1 << (t.hi - t.lo + 1)) - 1
                v = {"+": a | b, "-": a & ~b & mask, "*": a & b, "/": a ^ b}.get(op)
                if v is None:
                    v = {"=": a == b, "#": a != b, "<=": a & ~b == 0, ">=": b & ~a == 0}[op]
                e.const_value = v
                return
            if op == "DIV" or op == "MOD":
                if b == 0:
                    self.error(e.right.pos, "division by zero")
                    return
                e.const_value = m2_div(a, b) if op == "DIV" else m2_mod(a, b)
                return
            if op == "/":
                if b == 0:
                    self.error(e.right.pos, "division by zero")
                    return
                e.const_value = a / b
                return
            e.const_value = {
                "+": lambda: a + b,
                "-": lambda: a - b,
                "*": lambda: a * b,
                "=": lambda: a == b,
                "#": lambda: a != b,
                "<": lambda: a < b,
                "<=": lambda: a <= b,
                ">": lambda: a > b,
                ">=": lambda: a >= b,
            }[op]()
            v = e.const_value
            if isinstance(v, int) and not isinstance(v, bool) and abs(v) > MAX_WHOLE:
                self.error(e.pos, "the constant overflows (the limit is 2^64 - 1)")
                e.const_value = None
        except (TypeError, KeyError, OverflowError):
            e.const_value = None

    def set_lit(self, e: A.SetLit) -> T.Type:
        if e.type_name is not None:
            st = self.named_type(e.type_name)
            if st is ERROR:
                return ERROR
            if not isinstance(st, T.SetType):
                self.error(e.pos, f"{'.'.join(e.type_name.parts)} is not a set type")
                return ERROR
        else:
            st = T.BITSET
        mask = 0
        const = True
        for el in e.elements:
            for part in (el.lo, el.hi):
                if part is None:
                    continue
                pt = self.value_expr(part)
                if pt is ERROR:
                    const = False
                    continue
                ok = self.assignable(st.base, pt, part) if st.base is not None else T.is_integer(pt)
                if not ok:
                    self.error(
                        part.pos,
                        f"type mismatch: set element of {type_name(st.base or T.CARDINAL)} "
                        f"expected, found {type_name(pt)}",
                    )
                    const = False
                    continue
                self.coerce(part, st.base or T.CARDINAL)
                v = part.const_value
                if v is None:
                    const = False
                elif not st.lo <= v <= st.hi:
                    self.error(part.pos, f"set element {v} is out of range [{st.lo}..{st.hi}]")
                    const = False
            if const:
                lo = el.lo.const_value
                hi = el.hi.const_value if el.hi is not None else lo
                for x in range(lo, hi + 1):
                    mask |= 1 << (x - st.lo)
        if const:
            e.const_value = mask
        return st

    # ------------------------------------------------------------ calls

    def call(
        self, node: A.Call | A.ProcCall, func: A.Expr, args: list[A.Expr] | None, want_value: bool
    ) -> T.Type:
        """A call in an expression (want_value) or as a statement. Sets node.call_kind."""
        args = args or []
        ft = self.expr(func)
        sym = getattr(func, "symbol", None)
        if isinstance(sym, StdProcSym):
            node.call_kind = "std"
            node.std_name = sym.name
            return self.std_call(node, sym.name, args, want_value)
        if isinstance(sym, TypeSym):
            node.call_kind = "transfer"
            if len(args) != 1:
                self.error(node.pos, f"type transfer {sym.name}(...) takes one argument")
                return ERROR
            return self.transfer(node, sym.type, args[0])
        if isinstance(sym, ModuleSym):  # (its type is ERROR, with no error said yet)
            self.error(func.pos, f"{describe_sym(sym)} is not a procedure")
            ft = ERROR
        if ft is ERROR:
            for a in args:
                self.expr(a)
            return ERROR
        bt = T.base_of(ft)
        if not isinstance(bt, T.ProcType):
            self.error(func.pos, f"{describe_expr(func)} is not a procedure")
            for a in args:
                self.expr(a)
            return ERROR
        if isinstance(sym, ProcSym):
            node.call_kind = "native" if sym.native_module else "proc"
            if sym.native_module == "Storage" and sym.name in ("ALLOCATE", "DEALLOCATE") and len(args) == 2:
                if self.storage_of_pointer(node, sym.name, args):
                    return ERROR
        else:
            node.call_kind = "value"
        name = describe_expr(func)
        if len(args) != len(bt.params):
            self.error(
                node.pos,
                f"{name} takes {len(bt.params)} argument{'s' if len(bt.params) != 1 else ''}, "
                f"found {len(args)}",
            )
            for a in args:
                self.expr(a)
            return bt.result or ERROR
        infos: list[ArgInfo] = []
        nerrors = len(self.errors)
        for i, (a, p) in enumerate(zip(args, bt.params, strict=False)):
            self.argument(a, p, name, i + 1)
            infos.append(ArgInfo(type_name(a.type), a.const_value, a.const_value is not None))
        if isinstance(sym, ProcSym) and sym.native_module and len(self.errors) == nerrors:
            check = self.natives[sym.native_module].checks.get(sym.name)
            if check is not None:
                for idx, msg in check(infos):
                    pos = args[idx].pos if 0 <= idx < len(args) else node.pos
                    self.error(pos, msg)
        if want_value and bt.result is None:
            self.error(node.pos, f"{name} is a proper procedure and returns no value")
            return ERROR
        if not want_value and bt.result is not None:
            self.error(node.pos, f"the result of function {name} is not used")
        return bt.result or ERROR

    def transfer(self, node: A.Call | A.ProcCall, dst: T.Type, arg: A.Expr) -> T.Type:
        """dst(arg), a type name used as a function: T.transfer_kind says what it may do."""
        at = self.value_expr(arg)
        if at is ERROR:
            return ERROR
        if isinstance(at, T.StringType) and at.length == 1:
            at = T.CHAR  # BYTE('z'): a one-character string is a CHAR
        kind = T.transfer_kind(dst, at)
        if kind is None:
            self.error(node.pos, f"cannot convert {type_name(at)} to {type_name(dst)}")
            return ERROR
        if kind == "nil":
            return dst  # P(NIL): NIL as a P (a constant too; bar^ of CONST bar = P(NIL) compiles)
        v = arg.const_value
        if kind == "value" and v is None and type_size(dst) != type_size(at):
            self.error(  # a cast keeps the bits (gm2: "can only CAST objects of the same size")
                node.pos,
                f"the type transfer {type_name(dst)}(x) needs x of its size: {type_name(at)} is "
                f"{type_size(at)} bytes, {type_name(dst)} {type_size(dst)} (VAL converts)",
            )
            return ERROR
        if isinstance(v, str) and len(v) == 1:
            v = ord(v)
        if isinstance(v, int) and isinstance(node, A.Call):
            if kind == "bits":
                bits = T.as_bits(dst) or 32
                v &= (1 << bits) - 1
                if T.kind_of_basic(dst) in ("int", "long") and v >> (bits - 1):
                    v -= 1 << bits
            elif T.kind_of_basic(dst) == "card" and T.kind_of_basic(at) == "zz" and -(2**31) <= v < 0:
                v += 2**32  # CONST a = CARDINAL(-1): the same bits, 4294967295 (gm2)
            if kind == "bits" or T.is_ordinal(dst):
                node.const_value = v
            elif T.is_real(dst):
                node.const_value = float(v)  # REAL(MAX(INTEGER)), a constant
        return dst

    def storage_of_pointer(self, node: A.Call | A.ProcCall, name: str, args: list[A.Expr]) -> bool:
        """ALLOCATE(p, size) and DEALLOCATE(p, size) of a typed pointer p, the commonest way PIM code
        allocates: they are NEW(p) and DISPOSE(p) (a zero value of p's type; size is not used).
        False when p is not a typed pointer (an ADDRESS: the library's own ALLOCATE)."""
        t = self.value_expr(args[0])
        if not isinstance(T.base_of(t), T.Pointer):
            return False
        st = self.value_expr(args[1])
        if st is not ERROR and not T.is_integer(st):
            self.error(
                args[1].pos, f"type mismatch: argument 2 of {name} expects CARDINAL, found {type_name(st)}"
            )
        node.call_kind = "std"
        node.std_name = "NEW" if name == "ALLOCATE" else "DISPOSE"
        STANDARD[node.std_name].check(self, node, args[:1])
        return True

    def argument(self, a: A.Expr, p: T.Param, proc: str, n: int) -> None:
        at = self.value_expr(a)
        if at is ERROR or p.type is ERROR:
            return
        what = f"argument {n} of {proc}"
        if p.is_var:
            if not self.is_variable(a):
                self.error(a.pos, f"{what} must be a variable (VAR parameter)")
                return
            self.mark_written(a, addressed=True)
            if isinstance(p.type, T.OpenArray):
                if not (self.open_array_ok(p.type, at, var=True) or T.byte_cell_ok(p.type, at)):
                    self.error(
                        a.pos, f"type mismatch: {what} expects {type_name(p.type)}, found {type_name(at)}"
                    )
            elif isinstance(p.type, T.Opaque) and p.type.members:
                if not self.assignable(p.type, at, a):
                    self.error(
                        a.pos, f"type mismatch: {what} expects {type_name(p.type)}, found {type_name(at)}"
                    )
            elif T.base_of(p.type) is T.ADDRESS and isinstance(T.base_of(at), T.Pointer):
                pass  # a VAR ADDRESS formal takes a variable of every pointer type (PIM, Storage)
            elif not self.same(p.type, at):  # a VAR parameter needs the identical type
                self.error(
                    a.pos, f"type mismatch: {what} (VAR) expects {type_name(p.type)}, found {type_name(at)}"
                )
            return
        if isinstance(p.type, T.OpenArray):
            if not (self.open_array_ok(p.type, at) or self.bytes_ok(p.type, at)):
                self.error(a.pos, f"type mismatch: {what} expects {type_name(p.type)}, found {type_name(at)}")
            return
        psym = getattr(a, "symbol", None)
        if isinstance(at, T.ProcType) and isinstance(psym, ProcSym):
            if psym.level > 1:
                self.error(a.pos, f"local procedure {psym.name} cannot be used as a value")
                return
            if psym.native_module:
                self.error(a.pos, f"library procedure {psym.name} cannot be used as a value")
                return
        if not self.assignable(p.type, at, a):
            self.error(a.pos, f"type mismatch: {what} expects {type_name(p.type)}, found {type_name(at)}")
            return
        self.coerce(a, p.type)

    def bytes_ok(self, formal: T.OpenArray, actual: T.Type) -> bool:
        """A value ARRAY OF BYTE formal takes any value but a pointer, procedure or opaque one:
        the callee gets a copy of its bytes (PIM; no VAR: the bytes are never written back)."""
        if T.base_of(formal.elem) is not T.BYTE:
            return False
        return isinstance(actual, T.StringType) or T.byte_layout(actual) is not None

    def open_array_ok(self, formal: T.OpenArray, actual: T.Type, var: bool = False) -> bool:
        ba = T.base_of(actual)
        if isinstance(actual, T.StringType):
            return T.base_of(formal.elem) is T.CHAR and not var
        if T.base_of(formal.elem) is T.CHAR and ba is T.CHAR:
            return not var  # a CHAR is a one-character string; a VAR formal needs an array (gm2)
        if isinstance(ba, T.Array | T.OpenArray):
            return self.same(formal.elem, ba.elem) or self.same(T.base_of(formal.elem), T.base_of(ba.elem))
        return False

    def is_variable(self, e: A.Expr) -> bool:
        if isinstance(e, A.Name | A.Field):
            sym = e.symbol
            if isinstance(sym, VarSym):
                return sym.native_module is None
            if isinstance(sym, WithField):
                return True
            if isinstance(sym, T.RecordField):
                return self.is_variable(e.base)  # type: ignore[union-attr]
            return False
        if isinstance(e, A.Index):
            return self.is_variable(e.base)
        if isinstance(e, A.Deref):
            return True
        return False

    def mark_written(self, e: A.Expr, addressed: bool = False) -> None:
        while isinstance(e, A.Index | A.Field) and not isinstance(getattr(e, "symbol", None), VarSym):
            e = e.base
        sym = getattr(e, "symbol", None)
        if isinstance(sym, VarSym):
            sym.written = True
            if addressed and not T.is_aggregate(sym.type):
                sym.addressed = True

    def std_call(self, node: A.Call | A.ProcCall, name: str, args: list[A.Expr], want_value: bool) -> T.Type:
        """A call of a standard procedure: its use and its argument count here, the rest by its
        entry in the table of standard.py."""
        std = STANDARD[name]
        if want_value and not std.function:
            self.error(node.pos, f"{name} is a proper procedure and returns no value")
        if not want_value and std.function:
            self.error(node.pos, f"the result of function {name} is not used")
        lo, hi = std.args
        if not lo <= len(args) <= hi:
            want = str(lo) if lo == hi else f"{lo} or {hi}"
            self.error(node.pos, f"{name} takes {want} argument{'s' if hi != 1 else ''}, found {len(args)}")
            return ERROR
        return std.check(self, node, args)

    def type_arg(self, e: A.Expr) -> T.Type:
        if isinstance(e, A.Name | A.Field):
            self.expr(e)
            sym = getattr(e, "symbol", None)
            if isinstance(sym, TypeSym):
                return sym.type
            if sym is not None:
                self.error(e.pos, f"{describe_expr(e)} is not a type")
            return ERROR
        self.error(e.pos, "a type name expected")
        return ERROR

    # ------------------------------------------------------------ statements

    def statements(self, stmts: list[A.Stmt]) -> None:
        for s in stmts:
            self.statement(s)

    def statement(self, s: A.Stmt) -> None:
        if isinstance(s, A.Assign):
            self.assign(s)
        elif isinstance(s, A.ProcCall):
            t = self.expr(s.proc)
            sym = getattr(s.proc, "symbol", None)
            if isinstance(sym, ModuleSym):  # (its type is ERROR, with no error said yet)
                self.error(s.proc.pos, f"{describe_sym(sym)} is not a procedure")
            if t is ERROR and not isinstance(sym, StdProcSym):
                for a in s.args or []:
                    self.expr(a)
                return
            self.call(s, s.proc, s.args, want_value=False)
        elif isinstance(s, A.If):
            for cond, body in s.branches:
                self.condition(cond)
                self.statements(body)
            if s.else_body is not None:
                self.statements(s.else_body)
        elif isinstance(s, A.Case):
            self.case(s)
        elif isinstance(s, A.While):
            self.condition(s.cond)
            self.statements(s.body)
        elif isinstance(s, A.Repeat):
            self.statements(s.body)
            self.condition(s.cond)
        elif isinstance(s, A.For):
            self.for_(s)
        elif isinstance(s, A.Loop):
            self.loop_depth += 1
            self.statements(s.body)
            self.loop_depth -= 1
        elif isinstance(s, A.Exit):
            if self.loop_depth == 0:
                self.error(s.pos, "EXIT outside a LOOP")
        elif isinstance(s, A.With):
            self.with_(s)
        elif isinstance(s, A.Return):
            self.return_(s)

    def condition(self, e: A.Expr) -> None:
        t = self.value_expr(e)
        if t is not ERROR and T.base_of(t) is not T.BOOLEAN:
            self.error(e.pos, f"type mismatch: condition must be BOOLEAN, found {type_name(t)}")

    def assign(self, s: A.Assign) -> None:
        tt = self.expr(s.target)
        vt = self.value_expr(s.value)
        sym = getattr(s.target, "symbol", None)
        if isinstance(sym, ConstSym):
            self.error(s.target.pos, f"cannot assign to constant {sym.name}")
            return
        if isinstance(sym, VarSym) and sym.native_module:
            self.error(s.target.pos, f"{sym.name} is a read-only variable of module {sym.native_module}")
            return
        if isinstance(sym, ProcSym | TypeSym | ModuleSym | StdProcSym):
            self.error(s.target.pos, f"cannot assign to {describe_sym(sym)}")
            return
        if tt is ERROR or vt is ERROR:
            return
        if not self.is_variable(s.target):
            self.error(s.target.pos, "the left side of := must be a variable")
            return
        self.mark_written(s.target)
        value_sym = getattr(s.value, "symbol", None)
        if isinstance(vt, T.ProcType) and isinstance(value_sym, ProcSym):
            if value_sym.level > 1:
                self.error(s.value.pos, f"local procedure {value_sym.name} cannot be assigned")
                return
            if value_sym.native_module:
                self.error(s.value.pos, "a library procedure cannot be assigned to a variable")
                return
        if isinstance(tt, T.OpenArray):
            self.error(s.target.pos, "cannot assign to a whole open array")
            return
        self.check_assign(tt, s.value, "expected")

    def case(self, s: A.Case) -> None:
        t = self.value_expr(s.expr)
        if t is not ERROR and not (T.is_ordinal(t) or is_char_like(t)):
            self.error(s.expr.pos, f"CASE needs an ordinal expression, found {type_name(t)}")
            t = ERROR
        seen: list[tuple[int, int, A.Pos]] = []
        for arm in s.arms:
            for lab in arm.labels:
                lo = self.case_label(lab.lo, t)
                hi = self.case_label(lab.hi, t) if lab.hi is not None else lo
                if lo is None or hi is None:
                    continue
                for a, b, _ in seen:
                    if lo <= b and a <= hi:
                        self.error(lab.pos, "CASE label occurs twice")
                        break
                seen.append((lo, hi, lab.pos))
            self.statements(arm.body)
        if s.else_body is not None:
            self.statements(s.else_body)

    def case_label(self, e: A.Expr, t: T.Type) -> int | None:
        lt = self.value_expr(e)
        if lt is ERROR or t is ERROR:
            return None
        if e.const_value is None:
            self.error(e.pos, "CASE label must be a constant")
            return None
        if not self.assignable(t, lt, e) and self.expr_compatible(t, lt) is None:
            self.error(
                e.pos, f"type mismatch: CASE label of type {type_name(t)} expected, found {type_name(lt)}"
            )
            return None
        self.coerce(e, T.CHAR if is_char_like(t) else t)
        v = e.const_value
        return int(v) if isinstance(v, int | bool) else None

    def for_(self, s: A.For) -> None:
        vt = self.expr(s.var)
        sym = s.var.symbol
        if sym is not None and (not isinstance(sym, VarSym) or sym.native_module):
            # (a standard procedure or a module has no type: tested before vt)
            self.error(s.var.pos, f"FOR control variable {s.var.name} must be a variable")
            vt = ERROR
        elif vt is not ERROR and isinstance(sym, VarSym):
            if not T.is_ordinal(vt):
                self.error(
                    s.var.pos, f"FOR control variable must be of an ordinal type, found {type_name(vt)}"
                )
                vt = ERROR
            else:
                sym.written = True
        for part in (s.start, s.stop):
            pt = self.value_expr(part)
            if vt is not ERROR and pt is not ERROR:
                if not self.assignable(vt, pt, part) and self.expr_compatible(vt, pt) is None:
                    self.error(
                        part.pos,
                        f"type mismatch: FOR bound of type {type_name(vt)} expected, found {type_name(pt)}",
                    )
                else:
                    self.coerce(part, T.CHAR if is_char_like(vt) else vt)
        if s.step is not None:
            st = self.value_expr(s.step)
            if st is not ERROR:
                if s.step.const_value is None:
                    self.error(s.step.pos, "FOR step (BY) must be a constant")
                elif not T.is_integer(st):
                    self.error(s.step.pos, f"FOR step must be a whole number, found {type_name(st)}")
                elif s.step.const_value == 0:
                    self.error(s.step.pos, "FOR step must not be zero")
        self.statements(s.body)

    def with_(self, s: A.With) -> None:
        t = self.value_expr(s.record)
        rec = T.base_of(t)
        if t is ERROR:
            self.statements(s.body)
            return
        if not isinstance(rec, T.Record):
            self.error(s.record.pos, f"WITH needs a record, found {type_name(t)}")
            self.statements(s.body)
            return
        if not self.is_variable(s.record):
            self.error(s.record.pos, "WITH needs a record variable")
        self.mark_written(s.record)
        slot = VarSym("<with>", s.pos, t, self.scope.level, self.scope.new_slot())
        s.slot = slot  # the hidden variable that holds the record during the body
        self.withs.append((rec, slot))
        self.statements(s.body)
        self.withs.pop()

    def return_(self, s: A.Return) -> None:
        if self.in_module_body is not None:
            self.error(s.pos, f"RETURN in the body of local module {self.in_module_body} is not supported")
            return
        if self.proc is None:
            if s.value is not None:
                self.error(s.pos, "RETURN with a value outside a function procedure")
                self.expr(s.value)
            return
        result = self.proc.type.result
        if result is None:
            if s.value is not None:
                self.error(
                    s.value.pos, f"procedure {self.proc.name} is not a function: RETURN takes no value"
                )
                self.expr(s.value)
            return
        if s.value is None:
            self.error(s.pos, f"function {self.proc.name} must return a value of type {type_name(result)}")
            return
        vt = self.value_expr(s.value)
        if vt is ERROR:
            return
        self.check_assign(result, s.value, f"RETURN of {self.proc.name} expects")


# ------------------------------------------------------------ helpers


_DESIGNATORS = (A.Name, A.Field, A.Index, A.Deref)


def type_of(sym: Symbol) -> T.Type:
    """The type a type name denotes (a union's members are type names)."""
    assert isinstance(sym, TypeSym)
    return sym.type


def declared_names(d: A.ConstDecl | A.TypeDecl) -> list[str]:
    """The names a constant or type declaration declares (an enumeration's constants too)."""
    if isinstance(d, A.TypeDecl) and isinstance(d.typ, A.EnumType):
        return [d.name.name, *(n.name for n in d.typ.names)]
    return [d.name.name]


def kind_of(t: T.Type) -> str:
    b = T.base_of(t)
    return b.kind if isinstance(b, T.Basic) else ""


def is_pointer_opaque(t: T.Type) -> bool:
    """An opaque type of a definition module: a pointer, comparable with NIL (PIM)."""
    return isinstance(t, T.Opaque) and t.pointer


def describe_sym(sym: Symbol) -> str:
    kinds = {
        TypeSym: "type",
        ModuleSym: "module",
        ProcSym: "procedure",
        StdProcSym: "standard procedure",
        ConstSym: "constant",
        VarSym: "variable",
    }
    return f"{kinds.get(type(sym), 'name')} {sym.name}"


def describe_expr(e: A.Expr) -> str:
    if isinstance(e, A.Name):
        return e.name
    if isinstance(e, A.Field):
        return f"{describe_expr(e.base)}.{e.name}"
    return "expression"


def is_nil(e: A.Expr) -> bool:
    """e is NIL, as a constant: NIL itself, a type transfer P(NIL), or a constant declared so."""
    if e.type is T.NILTYPE:
        return True
    if isinstance(e, A.Call) and e.call_kind == "transfer" and len(e.args) == 1:
        return is_nil(e.args[0])
    sym = getattr(e, "symbol", None)
    if not isinstance(sym, ConstSym) or sym.value is not None:
        return False
    return T.is_pointer(sym.type) or isinstance(T.base_of(sym.type), T.ProcType | T.Opaque)


def same_shape(a: T.Array, b: T.Array) -> bool:
    """Two array types gm2 takes for one (assignment, parameters, VAR too): the same bounds over
    index types of one kind (ARRAY [0..1] OF REAL and another ARRAY [0..1] OF REAL declared apart)."""
    if a.lo != b.lo or a.length != b.length:
        return False
    ia, ib = T.base_of(a.index), T.base_of(b.index)
    return ia is ib or (T.is_integer(ia) and T.is_integer(ib))
