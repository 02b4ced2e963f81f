"""The compiler: a checked AST -> bytecode (chunk.Code objects of a chunk.Program).

One pass over the annotated tree, clox style: expressions leave their value on the
stack, statements leave the stack as they found it, conditions compile to jumps.
Every instruction records the source position it comes from.
"""

from __future__ import annotations

from april_lang import ast as A
from april_lang import types as T
from april_lang.checker import ModuleInfo, UnitInfo, WithField, is_nil
from april_lang.chunk import Code, NativeProc, Program
from april_lang.gc_pause import collector_paused
from april_lang.standard import STANDARD
from april_lang.symbols import ProcSym, VarSym
from april_lang.types import arith_kind, range_of, type_size

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

CMP_OPS = {"=": "EQ", "#": "NE", "<": "LT", "<=": "LE", ">": "GT", ">=": "GE"}
NEGATED = {"EQ": "NE", "NE": "EQ", "LT": "GE", "GE": "LT", "GT": "LE", "LE": "GT"}


def shape_of(t: T.Type) -> Any:
    """How a value is copied: None for a scalar (shared), ("A", elem) an array, ("R", fields) a record."""
    b = T.base_of(t)
    if isinstance(b, T.Array):
        return ("A", shape_of(b.elem))
    if isinstance(b, T.OpenArray):
        return ("A", shape_of(b.elem))
    if isinstance(b, T.Record):
        return ("R", tuple(shape_of(f.type) for f in b.fields.values()))
    return None


class Compiler:
    def __init__(self, info: ModuleInfo, filename: str, source: str):
        self.info = info
        self.prog = Program(info.name, filename, source)
        self.code: Code = Code(info.name, 0)
        self.proc_index: dict[int, int] = {}  # id(ProcSym) -> index in prog.codes
        self.code_scopes: dict[int, Any] = {}  # id(Code) of a procedure -> its scope
        # prog.constant by a dict: (type, value) -> its index, for the first len_indexed constants
        self.constant_index: dict[tuple[type, Any], int] = {}
        self.len_indexed = 0
        self.native_index: dict[tuple[str, str], int] = {}
        self.loop_exits: list[list[int]] = []
        self.pos = A.Pos(0, 0)
        self.type_keys: dict[int, int] = {}  # id(type) -> the number an ADDRESS knows it by

    # ------------------------------------------------------------ units

    def compile_module(self, mod: A.Module) -> Program:
        self.prog.modules = dict(self.info.natives)
        body = self.code
        body.is_body = True
        self.prog.codes.append(body)
        self.add_procs(self.info.procs)
        self.code_result: T.Type | None = None  # the result type of the function procedure being compiled
        units = self.add_units(self.info.units)
        self.code = body
        self.prog.global_inits = self.inits(self.info.scope, 0)
        for index in units:  # the imported modules' bodies, in their order, before the program's
            self.emit("CALL", index, 0, pos=mod.pos)
        self.local_bodies(mod.decls)
        self.statements(mod.body or [])
        self.emit("RETURN", pos=mod.end_name.pos)
        self.prog.nglobals = self.info.scope.nvars
        body.end_pos = mod.end_name.pos
        body.nslots = self.info.scope.nvars
        return self.prog

    def add_procs(self, procs: list[ProcSym]) -> None:
        """Compile procedures (the REPL: those declared after the module was first compiled)."""
        for p in procs:
            self.proc_index[id(p)] = len(self.prog.codes)
            code = Code(p.qualname, p.level, file=p.file)
            self.code_scopes.setdefault(id(code), p.scope)
            self.prog.codes.append(code)
        for p in procs:
            self.proc(p)

    def add_units(self, units: list[UnitInfo]) -> list[int]:
        """Compile the bodies of imported modules; returns their code indices, in order."""
        indices = []
        for unit in units:
            self.prog.sources[unit.file] = unit.source
            code = Code(unit.name, 0, file=unit.file, is_body=True)
            indices.append(len(self.prog.codes))
            self.prog.codes.append(code)
            self.code = code
            self.loop_exits = []
            self.local_bodies(unit.module.decls)
            self.statements(unit.module.body or [])
            self.emit("RETURN", pos=unit.module.end_name.pos)
            code.end_pos = unit.module.end_name.pos
        return indices

    def local_bodies(self, decls: list[A.Decl]) -> None:
        """The bodies of the local modules declared in decls, inner ones first, in order: they run
        before the body of the module or procedure around them."""
        for d in decls:
            if isinstance(d, A.LocalModule):
                self.local_bodies(d.decls)
                self.statements(d.body or [])

    def add_body(self, stmts: list[A.Stmt], name: str, units: list[int] | None = None) -> int:
        """Compile statements as a new module-level body (one REPL input), after calls of the
        bodies of the modules it imported (units: their code indices); returns its code index."""
        code = Code(name, 0)
        self.prog.codes.append(code)
        self.code = code
        self.code_result = None
        self.loop_exits = []
        for index in units or []:
            self.emit("CALL", index, 0)
        self.statements(stmts)
        self.emit("RETURN")
        code.nslots = self.info.scope.nvars
        self.prog.global_inits.update(self.inits(self.info.scope, self.prog.nglobals))
        self.prog.nglobals = self.info.scope.nvars
        return len(self.prog.codes) - 1

    def inits(self, scope: Any, first: int) -> dict[int, tuple[str, Any]]:
        result: dict[int, tuple[str, Any]] = {}
        for sym in scope.frame_symbols():
            if (
                isinstance(sym, VarSym)
                and not sym.is_param
                and sym.level == scope.level
                and sym.index >= first
            ):
                result[sym.index] = self.init_of(sym.type)
        return result

    def init_of(self, t: T.Type) -> tuple[str, Any]:
        if T.is_aggregate(t):
            return ("agg", self.shape_const(t))
        return ("val", T.zero_value(t))

    def shape_const(self, t: T.Type) -> int:
        self.prog.constants.append((shape_of(t), T.zero_value(t)))
        return len(self.prog.constants) - 1

    def proc(self, p: ProcSym) -> None:
        code = self.prog.codes[self.proc_index[id(p)]]
        saved = self.code
        self.code = code
        scope = p.scope
        assert scope is not None and p.decl is not None
        code.is_function = p.type.result is not None
        for prm in p.type.params:
            agg = T.is_aggregate(prm.type)
            code.params.append(("aggref" if agg else "ref") if prm.is_var else ("agg" if agg else "val"))
        code.nslots = scope.nvars
        frame = scope.frame_symbols()  # its own and those of local modules declared in it
        code.addressed = {
            s.index for s in frame if isinstance(s, VarSym) and s.addressed and s.level == p.level
        }
        code.has_nested = any(isinstance(s, ProcSym) and s.level == p.level + 1 for s in frame)
        code.local_inits = self.inits(scope, 0)
        for s in scope.symbols.values():
            if isinstance(s, VarSym) and s.is_param and not s.is_var_param and T.is_aggregate(s.type):
                code.local_inits[s.index] = ("copy", self.shape_const(s.type))
        saved_result = getattr(self, "code_result", None)
        self.code_result = p.type.result
        self.local_bodies(p.decl.decls)
        self.statements(p.decl.body or [])
        self.code_result = saved_result
        end = p.decl.end_name.pos
        code.end_pos = end
        self.emit("NO_RETURN" if code.is_function else "RETURN", pos=end)
        # slots added by WITH/CASE/FOR temporaries
        code.nslots = max(code.nslots, scope.nvars)
        self.code = saved

    # ------------------------------------------------------------ emitting

    def emit(self, op: str, a: Any = 0, b: Any = 0, pos: A.Pos | None = None) -> int:
        return self.code.emit(op, a, b, pos or self.pos)

    def here(self) -> int:
        return len(self.code.instrs)

    def const(self, value: Any) -> None:
        self.emit("CONST", self.constant(value))

    def constant(self, value: Any) -> int:
        """prog.constant(value) (the first equal constant of the same type, else a new one), found
        in a dict rather than by a search of every constant (a large program's strings made that
        quadratic); the constants appended since the last call are indexed first."""
        constants, index = self.prog.constants, self.constant_index
        for i in range(self.len_indexed, len(constants)):
            key = _constant_key(constants[i])
            if key is not None:
                index.setdefault(key, i)
        self.len_indexed = len(constants)
        key = _constant_key(value)
        if key is None:
            return self.prog.constant(value)
        found = index.get(key)
        if found is not None:
            return found
        constants.append(value)
        return index.setdefault(key, len(constants) - 1)

    def temp_slot(self) -> VarSym:
        """A hidden variable of the current procedure (CASE selectors, FOR limits)."""
        scope = self.info.scope if self.code.level == 0 else self.current_scope()
        sym = VarSym("<tmp>", None, T.INTEGER, self.code.level, scope.new_slot())
        self.code.nslots = max(self.code.nslots, scope.nvars)
        return sym

    def current_scope(self) -> Any:
        return self.code_scopes.get(id(self.code), self.info.scope)

    # ------------------------------------------------------------ variables

    def load_var(self, sym: VarSym) -> None:
        if sym.native_module:
            self.emit("NATIVE_VAR", self.native_var(sym))
        else:
            # An aggregate VAR parameter is the array/record itself, loaded like a local.
            self.access_var("LOAD", sym, sym.is_var_param and not T.is_aggregate(sym.type))

    def store_var(self, sym: VarSym) -> None:
        self.access_var("STORE", sym, sym.is_var_param)

    def ref_var(self, sym: VarSym) -> None:
        self.access_var("REF", sym, sym.is_var_param)

    def access_var(self, kind: str, sym: VarSym, through_ref: bool) -> None:
        """Emit kind_G (global), kind_L / kind_VP (local, or a VAR parameter's referent) or
        kind_UP / kind_UPVP (a local of an enclosing procedure, levels up)."""
        lvl = self.code.level
        if sym.level == 0:
            self.emit(f"{kind}_G", sym.index)
        elif sym.level == lvl:
            self.emit(f"{kind}_VP" if through_ref else f"{kind}_L", sym.index)
        else:
            self.emit(f"{kind}_UPVP" if through_ref else f"{kind}_UP", lvl - sym.level, sym.index)

    def native_var(self, sym: VarSym) -> int:
        module = sym.native_module
        assert module is not None  # a variable of a native module
        mod = self.info.natives[module]
        key = (module, sym.name)
        for i, (m, n, _) in enumerate(self.prog.native_vars):
            if (m, n) == key:
                return i
        self.prog.native_vars.append((module, sym.name, mod.variables.get(sym.name)))
        return len(self.prog.native_vars) - 1

    def designator(self, e: A.Expr) -> None:
        """Push the value of a designator (for arrays and records: the list itself)."""
        if isinstance(e, A.Name):
            sym = e.symbol
            if isinstance(sym, WithField):
                self.load_var(sym.slot)
                self.emit("FIELD", sym.field.index, pos=e.pos)
            elif isinstance(sym, VarSym):
                self.load_var(sym)
            elif isinstance(sym, ProcSym):
                self.proc_value(sym, e.pos)
            else:
                raise AssertionError(f"designator {e.name}")
            return
        if isinstance(e, A.Field):
            sym = e.symbol
            if isinstance(sym, T.RecordField):
                self.designator(e.base)
                self.emit("FIELD", sym.index, pos=e.pos)
            elif isinstance(sym, VarSym):
                self.load_var(sym)
            elif isinstance(sym, ProcSym):
                self.proc_value(sym, e.pos)
            return
        if isinstance(e, A.Index):
            self.indexed(e, ref=False)
            return
        if isinstance(e, A.Deref):
            self.expr(e.base)
            if T.is_aggregate(e.type):
                self.emit("DEREF", pos=e.pos)
            else:
                self.emit("REF_DEREF", pos=e.pos)
                self.emit("LOAD_REF", pos=e.pos)
            return
        raise AssertionError(f"designator {e}")

    def indexed(self, e: A.Index, ref: bool) -> None:
        self.designator(e.base)
        t = e.base.type
        for n, ix in enumerate(e.indices):
            last = n == len(e.indices) - 1
            bt = T.base_of(t)
            self.expr(ix)
            self.pos = ix.pos
            if isinstance(bt, T.OpenArray):
                self.emit("REF_INDEX_OPEN" if ref and last else "INDEX_OPEN", pos=ix.pos)
            else:
                op = "REF_INDEX" if ref and last else "INDEX"
                assert isinstance(bt, T.Array)  # the checker made sure
                self.emit(op, bt.lo, bt.lo + bt.length - 1, pos=ix.pos)
            t = bt.elem

    def reference(self, e: A.Expr) -> None:
        """Push a reference (container, index) to a scalar variable."""
        if isinstance(e, A.Name | A.Field):
            sym = e.symbol
            if isinstance(sym, WithField):
                self.load_var(sym.slot)
                self.emit("REF_FIELD", sym.field.index, pos=e.pos)
            elif isinstance(sym, VarSym):
                self.ref_var(sym)
            elif isinstance(sym, T.RecordField):
                self.designator(e.base)  # type: ignore[union-attr]
                self.emit("REF_FIELD", sym.index, pos=e.pos)
            return
        if isinstance(e, A.Index):
            self.indexed(e, ref=True)
            return
        if isinstance(e, A.Deref):
            self.expr(e.base)
            self.emit("REF_DEREF", pos=e.pos)
            return
        raise AssertionError("reference")

    def store_into(self, target: A.Expr, value: A.Expr) -> None:
        """target := value, with copies for aggregates and checks for subranges."""
        tt = target.type
        if T.is_aggregate(tt):
            self.designator(target)
            if isinstance(value.type, T.StringType) or (
                T.char_array_length(T.base_of(tt))
                and value.const_value is not None
                and isinstance(value.const_value, str)
            ):
                self.const(value.const_value)
                self.emit("COPY_STR", pos=target.pos)
            else:
                self.expr(value)
                self.emit("COPY", self.constant(shape_of(tt)), pos=target.pos)
            return
        simple = self.simple_var(target)
        if simple is not None:
            self.expr(value)
            self.range_check(tt, value.type, target.pos)
            self.store_var(simple)
            return
        self.reference(target)
        self.expr(value)
        self.range_check(tt, value.type, target.pos)
        self.emit("STORE_REF", pos=target.pos)

    def simple_var(self, e: A.Expr) -> VarSym | None:
        sym = getattr(e, "symbol", None)
        if isinstance(e, A.Name | A.Field) and isinstance(sym, VarSym):
            return sym
        return None

    def type_key(self, t: T.Type) -> int:
        """The number of a type pointed to, which an ADDRESS made from such a pointer carries."""
        return self.type_keys.setdefault(id(t), len(self.type_keys))

    def address_step(self, src: T.Type, dst: T.Type, pos: A.Pos) -> None:
        """A pointer as an ADDRESS, an ADDRESS as a pointer (checked), or a pointer as another
        pointer type (through an ADDRESS: checked); nothing between two ADDRESSes."""
        bs, bd = T.base_of(src), T.base_of(dst)
        if isinstance(bs, T.Pointer):
            self.emit("TO_ADDR", self.type_key(bs.target or T.ERROR), pos=pos)
        if isinstance(bd, T.Pointer) and bs is not T.NILTYPE:
            target = bd.target or T.ERROR
            k = self.constant(
                (self.type_key(target), shape_of(target), T.zero_value(target), type_size(target))
            )
            self.emit("FROM_ADDR", k, pos=pos)

    def range_check(self, target: T.Type, value: T.Type | None, pos: A.Pos) -> None:
        """Emit a CHECK when a value of type value may not fit a variable of type target (and the
        conversion when one of them is SYSTEM's ADDRESS and the other a pointer)."""
        if value is None:
            return
        if T.base_of(target) is T.ADDRESS or T.base_of(value) is T.ADDRESS:
            if T.base_of(target) is not T.base_of(value) and T.is_pointer(target) and T.is_pointer(value):
                self.address_step(value, target, pos)
            return
        lo_t, hi_t = range_of(target)
        if lo_t is None or hi_t is None or value is T.ZZ:  # (range_of gives both or neither)
            return
        lo_v, hi_v = range_of(value)
        if lo_v is not None and hi_v is not None and lo_t <= lo_v and hi_v <= hi_t:
            return
        self.emit("CHECK", lo_t, hi_t, pos=pos)

    def proc_value(self, sym: ProcSym, pos: A.Pos) -> None:
        if sym.native_module:
            raise AssertionError("native procedure value")
        self.emit("PROC", self.proc_index[id(sym)], pos=pos)

    # ------------------------------------------------------------ expressions

    def expr(self, e: A.Expr) -> None:
        saved = self.pos
        self.pos = e.pos
        v = e.const_value
        if v is not None or e.type is T.NILTYPE or is_nil(e):
            if isinstance(v, str):
                if len(v) == 1 and not isinstance(e.type, T.StringType):
                    v = ord(v)
                elif (
                    isinstance(e.type, T.StringType)
                    and e.type.length == 1
                    and T.base_of(e.type) is not T.CHAR
                ):
                    pass
            if isinstance(v, str):
                self.emit("STR_ARG", self.constant(v))
            else:
                self.const(v)
            self.pos = saved
            return
        if isinstance(e, A.Name | A.Field | A.Index | A.Deref):
            self.designator(e)
        elif isinstance(e, A.Call):
            self.call(e, e.args)
        elif isinstance(e, A.Unary):
            self.expr(e.operand)
            if e.op == "NOT":
                self.emit("NOT")
            elif e.op == "-":
                self.emit("NEG", arith_kind(e.type))
        elif isinstance(e, A.Binary):
            self.binary(e)
        elif isinstance(e, A.SetLit):
            self.set_lit(e)
        else:
            raise AssertionError(f"expression {e}")
        self.pos = saved

    def binary(self, e: A.Binary) -> None:
        op = e.op
        if op in ("AND", "OR"):
            # Short-circuit: a AND b == IF a THEN b ELSE FALSE.
            self.expr(e.left)
            jump = self.emit("JUMP_IF_FALSE" if op == "AND" else "JUMP_IF_TRUE", 0)
            self.expr(e.right)
            done = self.emit("JUMP", 0)
            self.code.patch(jump, self.here())
            self.const(op == "OR")
            self.code.patch(done, self.here())
            return
        if op == "IN":
            self.expr(e.left)
            self.expr(e.right)
            st = T.base_of(e.right.type)
            lo, hi = (st.lo, st.hi) if isinstance(st, T.SetType) else (0, 31)
            self.emit("IN", lo, hi - lo + 1, pos=e.pos)  # the lowest element and the elements' count
            return
        self.expr(e.left)
        if T.base_of(e.left.type) is T.ADDRESS:
            self.emit("ADDR_OBJ", pos=e.pos)  # compared by what it points to
        self.expr(e.right)
        if T.base_of(e.right.type) is T.ADDRESS:
            self.emit("ADDR_OBJ", pos=e.pos)
        t = e.operand_type or e.left.type
        if isinstance(T.base_of(t), T.SetType):
            ops = {
                "+": "SET_OR",
                "-": "SET_DIFF",
                "*": "SET_AND",
                "/": "SET_XOR",
                "<=": "SET_LE",
                ">=": "SET_GE",
                "=": "EQ",
                "#": "NE",
            }
            self.emit(ops[op], pos=e.pos)
            return
        if op in CMP_OPS:
            identity = isinstance(T.base_of(t), T.Pointer | T.ProcType) or T.base_of(t) in (
                T.NILTYPE,
                T.ADDRESS,
            )
            self.emit(CMP_OPS[op], "P" if identity else 0, pos=e.pos)
            return
        if op == "/":
            self.emit("RDIV", pos=e.pos)
            return
        ops = {"+": "ADD", "-": "SUB", "*": "MUL", "DIV": "DIV", "MOD": "MOD"}
        self.emit(ops[op], arith_kind(e.type), pos=e.pos)

    def set_lit(self, e: A.SetLit) -> None:
        st = T.base_of(e.type)
        assert isinstance(st, T.SetType)
        mask = 0
        dynamic = []
        for el in e.elements:
            lo, hi = el.lo.const_value, el.hi.const_value if el.hi is not None else el.lo.const_value
            if lo is not None and hi is not None:
                for x in range(lo, hi + 1):
                    mask |= 1 << (x - st.lo)
            else:
                dynamic.append(el)
        self.const(mask)
        for el in dynamic:
            self.expr(el.lo)
            if el.hi is None:
                self.emit("INCL", st.lo, st.hi, pos=el.pos)
            else:
                self.expr(el.hi)
                self.emit("SET_RANGE", st.lo, st.hi, pos=el.pos)

    # ------------------------------------------------------------ calls

    def call(self, node: A.Call | A.ProcCall, args: list[A.Expr] | None) -> None:
        args = args or []
        kind = node.call_kind
        func = node.func if isinstance(node, A.Call) else node.proc
        self.pos = node.pos
        if kind == "std":
            compile_std = STANDARD[node.std_name or ""].compile
            assert compile_std is not None, "a constant standard function is compiled as its value"
            compile_std(self, node, args)
            return
        callee: Any = getattr(func, "symbol", None)  # a procedure called by name (Name, or a module's Field)
        if kind == "transfer":
            self.expr(args[0])
            if not is_nil(args[0]):  # (P(NIL) is NIL)
                self.transfer(args[0].type, callee.type, node.pos)
            return
        ptype = T.base_of(func.type)
        assert isinstance(ptype, T.ProcType)
        if kind == "value":
            self.designator(func)
        argc = 0
        native = kind == "native"
        for a, p in zip(args, ptype.params, strict=False):
            argc += self.argument(a, p, native)
        self.pos = node.pos
        if kind == "proc":
            self.emit("CALL", self.proc_index[id(callee)], argc, pos=node.pos)
        elif native:
            self.emit("CALL_NATIVE", self.native(callee), argc, pos=node.pos)
            if ptype.result is not None and T.base_of(ptype.result) is T.CHAR:
                self.emit("FROM_NATIVE", "char")
        else:
            self.emit("CALL_VALUE", argc, 1 if ptype.result is not None else 0, pos=node.pos)
        if isinstance(node, A.ProcCall) and ptype.result is not None:
            self.emit("POP")

    def native(self, sym: ProcSym) -> int:
        key = (sym.native_module or "", sym.name)
        if key not in self.native_index:
            impl = self.info.natives[key[0]].procs[sym.name]
            self.native_index[key] = len(self.prog.natives)
            self.prog.natives.append(NativeProc(key[0], sym.name, impl, sym.type.result is not None))
        return self.native_index[key]

    def argument(self, a: A.Expr, p: T.Param, native: bool) -> int:
        """Push one argument; returns how many stack entries it takes."""
        pt = p.type
        if p.is_var:
            if T.byte_cell_ok(pt, a.type) and not native:
                self.reference(a)  # a BYTE or CHAR variable as a VAR ARRAY OF BYTE of one element
                self.emit("CELL_LIST", pos=a.pos)
                return 1
            if T.is_aggregate(pt) or T.is_aggregate(a.type):
                self.designator(a)
                if native:
                    elem = pt.elem if isinstance(pt, T.OpenArray) else None
                    if elem is not None and T.base_of(elem) is T.CHAR:
                        self.emit("TO_NATIVE", "strref")
                    else:
                        self.emit("TO_NATIVE", "listref")
                return 1
            self.reference(a)
            if T.base_of(pt) is T.ADDRESS and isinstance(T.base_of(a.type), T.Pointer):
                self.address_reference(a.type, a.pos)
            if native:
                self.emit("TO_NATIVE", "charref" if T.base_of(pt) is T.CHAR else "ref")
                return 1
            return 2
        if isinstance(pt, T.OpenArray) and T.base_of(pt.elem) is T.CHAR:
            v = a.const_value
            if isinstance(v, str) or (isinstance(v, int) and T.base_of(a.type) is T.CHAR):
                s = v if isinstance(v, str) else chr(v)
                if native:
                    self.const(s)
                else:
                    self.emit("STR_ARG", self.constant(s))
                return 1
            if T.base_of(a.type) is T.CHAR:
                self.expr(a)
                self.emit("TO_NATIVE", "chararray")
                if native:
                    self.emit("TO_NATIVE", "str")
                return 1
            self.expr(a)
            if native:
                self.emit("TO_NATIVE", "str")
            return 1
        if self.string_into_array(a, pt) or self.value_as_bytes(a, pt):
            return 1
        self.expr(a)
        if not isinstance(pt, T.OpenArray):
            self.range_check(pt, a.type, a.pos)
        if native and T.base_of(pt) is T.CHAR:
            self.emit("TO_NATIVE", "char")
        return 1

    def address_reference(self, pointer: T.Type, pos: A.Pos) -> None:
        """The reference to a pointer variable, made one that a VAR ADDRESS formal reads and writes
        as an ADDRESS (vm AddrRef: a store is checked as a pointer of the variable's own type)."""
        base = T.base_of(pointer)
        assert isinstance(base, T.Pointer)  # (the checker let only a pointer variable through)
        target = base.target or T.ERROR
        k = self.constant((self.type_key(target), shape_of(target), T.zero_value(target), type_size(target)))
        self.emit("ADDR_REF", k, pos=pos)

    def string_into_array(self, a: A.Expr, pt: T.Type) -> bool:
        """A string constant (or a CHAR constant) passed to a value ARRAY [..] OF CHAR: a fresh
        array of the formal's length, the string padded with 0C (gm2's; pushing the string as it
        is left a shorter array)."""
        n = T.char_array_length(T.base_of(pt))
        v = a.const_value
        if n is None or not (isinstance(v, str) or (isinstance(v, int) and T.base_of(a.type) is T.CHAR)):
            return False
        chars = [ord(c) for c in v] if isinstance(v, str) else [v]
        self.prog.constants.append((shape_of(pt), chars[:n] + [0] * (n - len(chars))))
        self.emit("NEW_AGG", len(self.prog.constants) - 1, pos=a.pos)
        return True

    def value_as_bytes(self, a: A.Expr, pt: T.Type) -> bool:
        """A value passed to an ARRAY OF BYTE formal that is not an array of BYTE: its bytes."""
        if not isinstance(pt, T.OpenArray) or T.base_of(pt.elem) is not T.BYTE:
            return False
        ba = T.base_of(a.type)
        if isinstance(ba, T.Array | T.OpenArray) and T.base_of(ba.elem) is T.BYTE:
            return False
        if isinstance(a.const_value, str):
            self.emit("STR_ARG", self.constant(a.const_value), pos=a.pos)  # with gm2's 0C
            return True
        self.expr(a)
        self.prog.constants.append(T.byte_layout(a.type))
        self.emit("TO_BYTES", len(self.prog.constants) - 1, pos=a.pos)
        return True

    def transfer(self, src: T.Type, dst: T.Type, pos: A.Pos) -> None:
        """A type transfer dst(x) (T.transfer_kind): an ADDRESS step, the same bits, or a conversion."""
        kind = T.transfer_kind(dst, src)
        if kind == "address":
            if T.base_of(src) is not T.base_of(dst):
                self.address_step(src, dst, pos)
        elif kind == "bits":
            if T.base_of(src) is T.BOOLEAN:
                self.emit("TO_INT", pos=pos)
            bits = T.as_bits(dst) or 32
            self.emit("BITS", bits, 1 if T.kind_of_basic(dst) in ("int", "long") else 0, pos=pos)
            lo, hi = range_of(dst)
            if (
                lo is not None
                and hi is not None
                and (isinstance(dst, T.Subrange) or isinstance(T.base_of(dst), T.Enum))
            ):
                self.emit("CHECK", lo, hi, pos=pos)  # a subrange's or an enumeration's values
        else:
            self.convert(src, dst, pos)

    def convert(self, src: T.Type, dst: T.Type, pos: A.Pos) -> None:
        """VAL(dst, x) and type transfers: conversions between ordinal and REAL types."""
        if T.is_real(dst):
            if not T.is_real(src):
                self.emit("FLOAT", pos=pos)
            return
        if T.is_real(src):
            self.emit("TRUNC", pos=pos)
        elif T.base_of(src) is T.BOOLEAN:
            self.emit("TO_INT", pos=pos)
        lo, hi = range_of(dst)
        if lo is not None and hi is not None:  # (range_of gives both or neither)
            slo, shi = range_of(src)
            if slo is None or shi is None or slo < lo or shi > hi:
                self.emit("CHECK", lo, hi, pos=pos)
        if T.base_of(dst) is T.BOOLEAN:
            self.emit("TO_BOOL", pos=pos)

    def load_for_update(self, target: A.Expr) -> VarSym | None:
        """The first half of a read-modify-write (INC, DEC, INCL, EXCL): load the target's value,
        keeping its reference on the stack when it is not a simple variable. Returns the
        simple variable, or None."""
        simple = self.simple_var(target)
        if simple is not None:
            self.load_var(simple)
        else:
            self.reference(target)
            self.emit("DUP2")
            self.emit("LOAD_REF")
        return simple

    def store_after_update(self, simple: VarSym | None, pos: A.Pos) -> None:
        if simple is not None:
            self.store_var(simple)
        else:
            self.emit("STORE_REF", pos=pos)

    # ------------------------------------------------------------ statements

    def statements(self, stmts: list[A.Stmt]) -> None:
        for s in stmts:
            self.pos = s.pos
            self.statement(s)

    def statement(self, s: A.Stmt) -> None:
        if isinstance(s, A.Assign):
            self.store_into(s.target, s.value)
        elif isinstance(s, A.ProcCall):
            self.call(s, s.args)
        elif isinstance(s, A.If):
            ends = []
            for cond, body in s.branches:
                skip = self.cond_jump(cond, False)
                self.statements(body)
                ends.append(self.emit("JUMP", 0))
                self.patch_all(skip)
            if s.else_body:
                self.statements(s.else_body)
            self.patch_all(ends)
        elif isinstance(s, A.While):
            top = self.here()
            out = self.cond_jump(s.cond, False)
            self.statements(s.body)
            self.emit("JUMP", top, pos=s.pos)
            self.patch_all(out)
        elif isinstance(s, A.Repeat):
            top = self.here()
            self.statements(s.body)
            again = self.cond_jump(s.cond, False)
            for j in again:
                self.code.patch(j, top)
        elif isinstance(s, A.Loop):
            top = self.here()
            self.loop_exits.append([])
            self.statements(s.body)
            self.emit("JUMP", top, pos=s.pos)
            self.patch_all(self.loop_exits.pop())
        elif isinstance(s, A.Exit):
            self.loop_exits[-1].append(self.emit("JUMP", 0))
        elif isinstance(s, A.For):
            self.for_(s)
        elif isinstance(s, A.Case):
            self.case(s)
        elif isinstance(s, A.With):
            self.designator(s.record)
            assert s.slot is not None  # made by the checker
            self.store_var(s.slot)
            self.statements(s.body)
        elif isinstance(s, A.Return):
            if s.value is None:
                self.emit("RETURN")
            else:
                # A structured result is the list itself: whoever receives it copies it.
                self.expr(s.value)
                assert self.code_result is not None  # RETURN with a value: in a function procedure
                self.range_check(self.code_result, s.value.type, s.value.pos)
                self.emit("RETURN_VALUE")

    def patch_all(self, jumps: list[int]) -> None:
        for j in jumps:
            self.code.patch(j, self.here())

    def cond_jump(self, e: A.Expr, when: bool) -> list[int]:
        """Jump (returned, to be patched) when e evaluates to `when`; fall through otherwise."""
        self.pos = e.pos
        if isinstance(e, A.Binary) and e.op in ("AND", "OR") and e.const_value is None:
            if (e.op == "AND") != when:
                # AND, jump when false: either false jumps.  OR, jump when true: either true jumps.
                return self.cond_jump(e.left, when) + self.cond_jump(e.right, when)
            skip = self.cond_jump(e.left, not when)
            jumps = self.cond_jump(e.right, when)
            self.patch_all(skip)
            return jumps
        if isinstance(e, A.Unary) and e.op == "NOT" and e.const_value is None:
            return self.cond_jump(e.operand, not when)
        self.expr(e)
        return [self.emit("JUMP_IF_TRUE" if when else "JUMP_IF_FALSE", 0, pos=e.pos)]

    def for_(self, s: A.For) -> None:
        var = s.var.symbol
        step = s.step.const_value if s.step is not None else 1
        vt = var.type
        self.expr(s.start)
        self.range_check(vt, s.start.type, s.start.pos)
        self.store_var(var)
        limit = self.temp_slot()
        self.expr(s.stop)
        self.store_var(limit)
        top = self.here()
        self.load_var(var)
        self.load_var(limit)
        self.emit("GT" if step > 0 else "LT", pos=s.pos)
        out = self.emit("JUMP_IF_TRUE", 0, pos=s.pos)
        # Check the limit against the variable's range only when the loop is entered.
        self.statements(s.body)
        self.pos = s.pos
        # Leave before stepping past the limit, so that the variable never overflows and keeps
        # the last value it took in the loop (gm2: FOR i := 3 TO 96 BY 4 leaves i = 95).
        if abs(step) == 1:
            self.load_var(var)
            self.load_var(limit)
            self.emit("EQ", pos=s.pos)
        else:  # the distance left to the limit (never negative in the loop) is less than a step
            first, second = (limit, var) if step > 0 else (var, limit)
            self.load_var(first)
            self.load_var(second)
            self.emit("SUB", "U", pos=s.pos)
            self.const(abs(step))
            self.emit("LT", pos=s.pos)
        last = self.emit("JUMP_IF_TRUE", 0, pos=s.pos)
        self.load_var(var)
        self.const(step)
        self.emit("ADD", "U", pos=s.pos)
        self.store_var(var)
        self.emit("JUMP", top, pos=s.pos)
        self.code.patch(out, self.here())
        self.code.patch(last, self.here())

    def case(self, s: A.Case) -> None:
        self.expr(s.expr)
        table: dict[int, int] = {}
        ranges: list[tuple[int, int, int]] = []
        jump = self.emit("CASE_JUMP", 0, pos=s.pos)
        ends = []
        for arm in s.arms:
            start = self.here()
            for lab in arm.labels:
                lo = int(lab.lo.const_value)
                hi = int(lab.hi.const_value) if lab.hi is not None else lo
                if hi - lo < 256:
                    for v in range(lo, hi + 1):
                        table[v] = start
                else:
                    ranges.append((lo, hi, start))
            self.statements(arm.body)
            ends.append(self.emit("JUMP", 0))
        default = self.here()
        if s.else_body is not None:
            self.statements(s.else_body)
        else:
            self.emit("CASE_FAIL", pos=s.pos)
        self.patch_all(ends)
        k = len(self.prog.constants)
        self.prog.constants.append((table, tuple(ranges), default))
        self.code.instrs[jump] = ("CASE_JUMP", k, 0)


def _constant_key(value: Any) -> tuple[type, Any] | None:
    """What Program.constant compares a constant by, as a dict key: its type and value. None for
    a value not of the plain kinds below (Program.constant searches for those itself), a float
    NaN (equal to nothing, so never shared) or a tuple that holds a list (no key)."""
    kind = type(value)
    if kind not in _KEYED_CONSTANTS or (kind is float and value != value):
        return None
    if kind is tuple:
        try:
            hash(value)
        except TypeError:
            return None
    return (kind, value)


_KEYED_CONSTANTS = {int, float, str, bool, tuple, type(None)}


@collector_paused
def compile_program(mod: A.Module, info: ModuleInfo, filename: str, source: str) -> Program:
    return Compiler(info, filename, source).compile_module(mod)
