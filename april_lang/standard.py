"""The standard procedures of PIM Modula-2 (ABS ... TSIZE) as one table, read by the checker and
the compiler (Wirth's ORB enters them into the universe; ORP.StandFunc checks and ORG compiles them).

An entry says, for one standard procedure: its name, how many arguments it takes, whether it is a
function (used in expressions) or a proper procedure (a statement), the rules its arguments follow
and its result type (``check``), and the code it compiles to (``compile``).

The checker enters every name into the universe as a StdProcSym. At a call it reports a function
used as a statement (or the reverse) and a wrong number of arguments, then runs the entry's check:
it checks the arguments with the checker's own services, sets the call's ``const_value`` when the
result is constant, and returns the result type (ERROR for a proper procedure, or after an error).
The compiler runs the entry's compile for a call it meets with call_kind "std"; a constant call
never gets there (the compiler emits its value), so the entries that are always constant (MAX,
MIN, SIZE, TSIZE) have no compile.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable

from april_lang import ast as A
from april_lang import types as T
from april_lang.record import record
from april_lang.symbols import TypeSym
from april_lang.types import ERROR, WHOLE, arith_kind, is_char_like, range_of, type_name, type_size

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

    from april_lang.checker import Checker
    from april_lang.compiler import Compiler

StdCall = A.Call | A.ProcCall


@record(frozen=True)
class Standard:
    """One standard procedure (see the module's docstring)."""

    name: str
    args: tuple[int, int]  # the fewest and the most arguments
    function: bool  # returns a value; else a proper procedure
    check: Callable[[Checker, StdCall, list[A.Expr]], T.Type]
    compile: Callable[[Compiler, StdCall, list[A.Expr]], None] | None  # None: the result is constant
    pervasive: bool = True  # False: only imported from SYSTEM (ADR, TSIZE)


def set_const(node: StdCall, value: Any) -> None:
    """The call's value is constant (a function used as a statement is reported, not folded)."""
    if isinstance(node, A.Call):
        node.const_value = value


# ---------------------------------------------------------------- MAX MIN SIZE TSIZE VAL: a type first


def check_size(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    if node_name(node) == "SIZE" and not is_type_name(c, args[0]):
        t = c.value_expr(args[0])  # SIZE(v) of a variable (PIM): the size of its type
        if isinstance(T.base_of(t), T.OpenArray):
            c.error(args[0].pos, "SIZE of an open array is not a constant: use HIGH")
            return ERROR
        if t is not ERROR and not c.is_variable(args[0]):
            c.error(args[0].pos, "SIZE needs a type or a variable")  # SIZE(1): gm2 refuses it too
            return ERROR
    else:
        t = c.type_arg(args[0])
    if t is ERROR:
        return ERROR
    set_const(node, type_size(t))
    return WHOLE


def is_type_name(c: Checker, e: A.Expr) -> bool:
    """Whether e names a type (SIZE takes a type or a variable)."""
    if isinstance(e, A.Name):
        return isinstance(c.find(e.name, None), TypeSym)
    if isinstance(e, A.Field) and isinstance(e.base, A.Name):
        return isinstance(c.lookup_qual(A.QualIdent(e.pos, [e.base.name, e.name])), TypeSym)
    return False


def check_max_min(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    name = node_name(node)
    t = c.type_arg(args[0])
    if t is ERROR:
        return ERROR
    if T.is_real(t):
        set_const(node, sys.float_info.max if name == "MAX" else -sys.float_info.max)
        return t
    if not T.is_ordinal(t):
        c.error(args[0].pos, f"{name} needs an ordinal or REAL type, found {type_name(t)}")
        return ERROR
    lo, hi = T.ordinal_range(t)
    v = hi if name == "MAX" else lo
    set_const(node, bool(v) if T.base_of(t) is T.BOOLEAN else v)
    return t


def check_val(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    t = c.type_arg(args[0])
    if t is ERROR:
        c.value_expr(args[1])
        return ERROR
    at = c.value_expr(args[1])
    if at is ERROR:
        return ERROR
    kind = T.transfer_kind(t, at)
    if kind == "bits":
        return c.transfer(node, t, args[1])  # VAL(CARDINAL, s) of a set: its bits (gm2)
    if kind != "value":
        c.error(args[1].pos, f"VAL cannot convert {type_name(at)} to {type_name(t)}")
        return ERROR
    v = args[1].const_value
    if isinstance(v, str):
        c.coerce(args[1], T.CHAR)
        v = args[1].const_value
    if isinstance(v, int | float) and T.is_real(t):
        set_const(node, float(v))  # VAL(REAL, MAX(INTEGER)) is a constant (gm2)
    elif isinstance(v, float) and T.is_ordinal(t) and math.isfinite(v):
        v = int(v)  # toward zero, as TRUNC
    if v is not None and T.is_ordinal(t) and isinstance(v, int):
        lo, hi = T.ordinal_range(t)
        if not lo <= v <= hi:
            c.error(args[1].pos, f"VAL: {v} is out of the range of {type_name(t)}")
        set_const(node, bool(v) if T.base_of(t) is T.BOOLEAN else v)
    return t


def compile_val(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    g.expr(args[1])
    g.transfer(args[1].type, args[0].symbol.type, node.pos)  # type: ignore[attr-defined]


# ---------------------------------------------------------------- proper procedures


def check_halt(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    for a in args:
        c.value_expr(a)
    return ERROR


def compile_halt(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    g.emit("HALT", pos=node.pos)


def check_new_dispose(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    name = node_name(node)
    t = c.value_expr(args[0])
    need = "ALLOCATE" if name == "NEW" else "DEALLOCATE"
    if c.scope.lookup(need) is None:
        c.error(node.pos, f"{name} needs {need} imported from Storage (FROM Storage IMPORT {need})")
    if t is ERROR:
        return ERROR
    if not isinstance(T.base_of(t), T.Pointer):
        c.error(args[0].pos, f"{name} needs a pointer variable, found {type_name(t)}")
        return ERROR
    if not c.is_variable(args[0]):
        c.error(args[0].pos, f"{name} needs a variable")
        return ERROR
    c.mark_written(args[0])
    return ERROR


def compile_new_dispose(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    simple = g.simple_var(args[0])
    if simple is None:
        g.reference(args[0])
    if node_name(node) == "NEW":
        pointer = T.base_of(args[0].type)
        assert isinstance(pointer, T.Pointer) and pointer.target is not None
        g.emit("NEW", g.shape_const(pointer.target), pos=node.pos)
    else:
        g.emit("DISPOSE", pos=node.pos)
    g.store_after_update(simple, node.pos)


def check_inc_dec(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    name = node_name(node)
    t = c.value_expr(args[0])
    if t is not ERROR:
        if not T.is_ordinal(t):
            c.error(args[0].pos, f"{name} needs a variable of an ordinal type, found {type_name(t)}")
        elif not c.is_variable(args[0]):
            c.error(args[0].pos, f"{name} needs a variable")
        c.mark_written(args[0])
    if len(args) == 2:
        st = c.value_expr(args[1])
        if st is not ERROR and not T.is_integer(st):
            c.error(args[1].pos, f"type mismatch: {name} step must be a whole number, found {type_name(st)}")
    return ERROR


def compile_inc_dec(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    target = args[0]
    simple = g.load_for_update(target)
    if len(args) == 2:
        g.expr(args[1])
    else:
        g.const(1)
    t = target.type
    # CHAR and enumerations step unchecked: the range check below catches overflow.
    kind = arith_kind(t) if T.is_integer(t) else "U"
    g.emit("ADD" if node_name(node) == "INC" else "SUB", kind, pos=node.pos)
    lo, hi = range_of(t)
    if lo is not None and (isinstance(t, T.Subrange) or kind == "U"):
        g.emit("CHECK", lo, hi, pos=node.pos)
    g.store_after_update(simple, node.pos)


def check_incl_excl(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    name = node_name(node)
    t = c.value_expr(args[0])
    et = c.value_expr(args[1])
    if t is ERROR or et is ERROR:
        return ERROR
    st = T.base_of(t)
    if not isinstance(st, T.SetType):
        c.error(args[0].pos, f"{name} needs a set variable, found {type_name(t)}")
        return ERROR
    if not c.is_variable(args[0]):
        c.error(args[0].pos, f"{name} needs a variable")
    c.mark_written(args[0])
    if (st.base is not None and not c.assignable(st.base, et, args[1])) or (
        st.base is None and not T.is_integer(et)
    ):
        c.error(
            args[1].pos,
            f"type mismatch: element of {type_name(st.base or T.CARDINAL)} expected, found {type_name(et)}",
        )
        return ERROR
    c.coerce(args[1], st.base or T.CARDINAL)
    return ERROR


def compile_incl_excl(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    target = args[0]
    st = T.base_of(target.type)
    assert isinstance(st, T.SetType)
    simple = g.load_for_update(target)
    g.expr(args[1])
    g.emit(node_name(node), st.lo, st.hi, pos=args[1].pos)
    g.store_after_update(simple, node.pos)


# ---------------------------------------------------------------- SYSTEM.ADR


def check_adr(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    t = c.value_expr(args[0])
    if t is ERROR:
        return ERROR
    if isinstance(args[0].const_value, str):
        return T.ADDRESS  # a string constant: the address of a copy of its characters and 0C
    if not c.is_variable(args[0]) or isinstance(t, T.OpenArray):
        c.error(args[0].pos, "ADR needs a variable or a string (APRIL gives no address of other constants)")
        return ERROR
    c.mark_written(args[0], addressed=True)
    return T.ADDRESS


STRING_TARGET = T.Array("string", T.CARDINAL, T.CHAR, 0, 0)  # what ADR of a string points to


def compile_adr(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    v = args[0].const_value
    if isinstance(v, str):
        g.emit("STR_ARG", g.constant(v), pos=node.pos)  # (a pointer of no declared type matches it)
        g.emit("TO_ADDR", g.type_key(STRING_TARGET), pos=node.pos)
        return
    if T.is_aggregate(args[0].type):
        g.expr(args[0])  # (an array or record: the list that holds it, not a copy)
    else:
        g.reference(args[0])  # a scalar: its cell (vm Cell), read and written as p^
        g.emit("CELL", pos=node.pos)
    g.emit("TO_ADDR", g.type_key(args[0].type), pos=node.pos)


# ---------------------------------------------------------------- functions of one value


def one_value(c: Checker, args: list[A.Expr]) -> tuple[A.Expr, T.Type]:
    """The argument of a function of one value, checked as a value."""
    return args[0], c.value_expr(args[0])


def check_abs(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    if not (T.is_integer(t) or T.is_real(t)):
        return argument_error(c, a, "ABS", "a number", t)
    if a.const_value is not None:
        set_const(node, abs(a.const_value))
    return T.base_of(t)


def check_odd(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    if not T.is_integer(t):
        return argument_error(c, a, "ODD", "a whole number", t)
    if a.const_value is not None:
        set_const(node, bool(a.const_value % 2))
    return T.BOOLEAN


def check_cap(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    if not is_char_like(t):
        return argument_error(c, a, "CAP", "a CHAR", t)
    c.coerce(a, T.CHAR)
    v = a.const_value
    if v is not None:
        set_const(node, ord(chr(v).upper()) if 97 <= v <= 122 else v)
    return T.CHAR


def check_chr(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    if not T.is_integer(t):
        return argument_error(c, a, "CHR", "a whole number", t)
    v = a.const_value
    if v is not None:
        if not 0 <= v <= 255:
            c.error(a.pos, f"CHR({v}) is out of the range of CHAR")
        set_const(node, v)
    return T.CHAR


def check_float(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    if not T.is_integer(t):
        return argument_error(c, a, "FLOAT", "a whole number", t)
    if a.const_value is not None:
        set_const(node, float(a.const_value))
    return T.REAL


def check_ord(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    if not (T.is_ordinal(t) or is_char_like(t)):
        return argument_error(c, a, "ORD", "a value of an ordinal type", t)
    if isinstance(t, T.StringType):
        c.coerce(a, T.CHAR)
    if a.const_value is not None:
        set_const(node, int(a.const_value))
        return T.ZZ  # a constant ORD mixes with INTEGER and CARDINAL
    return T.CARDINAL  # as in gm2: ORD(c) + i with an INTEGER i is a type error


def check_trunc(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    if not T.is_real(t):
        return argument_error(c, a, "TRUNC", "a REAL", t)
    if a.const_value is not None:
        set_const(node, int(a.const_value))
    return WHOLE


def check_high(c: Checker, node: StdCall, args: list[A.Expr]) -> T.Type:
    a, t = one_value(c, args)
    if t is ERROR:
        return ERROR
    bt = T.base_of(t)
    if isinstance(bt, T.Array):
        set_const(node, bt.length - 1)  # gm2: the element count less one, whatever the bounds
        return WHOLE
    if isinstance(bt, T.OpenArray):
        return WHOLE
    return argument_error(c, a, "HIGH", "an array", t)


def argument_error(c: Checker, a: A.Expr, name: str, what: str, t: T.Type) -> T.Type:
    c.error(a.pos, f"type mismatch: {name} needs {what}, found {type_name(t)}")
    return ERROR


def compile_abs(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    g.expr(args[0])
    g.emit("ABS", arith_kind(args[0].type), pos=node.pos)


def compile_ord(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    g.expr(args[0])
    if T.base_of(args[0].type) is T.BOOLEAN:
        g.emit("TO_INT", pos=node.pos)


def compile_chr(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
    g.expr(args[0])
    g.emit("CHECK", 0, 255, pos=node.pos)


def compiled_as(op: str) -> Callable[[Compiler, StdCall, list[A.Expr]], None]:
    """The compile of a function of one value that is one instruction after its argument."""

    def compile_one(g: Compiler, node: StdCall, args: list[A.Expr]) -> None:
        g.expr(args[0])
        g.emit(op, pos=node.pos)

    return compile_one


def node_name(node: StdCall) -> str:
    assert node.std_name is not None
    return node.std_name


# ---------------------------------------------------------------- the table

STANDARD: dict[str, Standard] = {
    s.name: s
    for s in (
        Standard("ABS", (1, 1), True, check_abs, compile_abs),
        Standard("CAP", (1, 1), True, check_cap, compiled_as("CAP")),
        Standard("CHR", (1, 1), True, check_chr, compile_chr),
        Standard("FLOAT", (1, 1), True, check_float, compiled_as("FLOAT")),
        Standard("HIGH", (1, 1), True, check_high, compiled_as("HIGH")),
        Standard("MAX", (1, 1), True, check_max_min, None),
        Standard("MIN", (1, 1), True, check_max_min, None),
        Standard("ODD", (1, 1), True, check_odd, compiled_as("ODD")),
        Standard("ORD", (1, 1), True, check_ord, compile_ord),
        Standard("TRUNC", (1, 1), True, check_trunc, compiled_as("TRUNC")),
        Standard("VAL", (2, 2), True, check_val, compile_val),
        Standard("INC", (1, 2), False, check_inc_dec, compile_inc_dec),
        Standard("DEC", (1, 2), False, check_inc_dec, compile_inc_dec),
        Standard("INCL", (2, 2), False, check_incl_excl, compile_incl_excl),
        Standard("EXCL", (2, 2), False, check_incl_excl, compile_incl_excl),
        Standard("NEW", (1, 1), False, check_new_dispose, compile_new_dispose),
        Standard("DISPOSE", (1, 1), False, check_new_dispose, compile_new_dispose),
        Standard("HALT", (0, 1), False, check_halt, compile_halt),
        Standard("SIZE", (1, 1), True, check_size, None),
        Standard("TSIZE", (1, 1), True, check_size, None, pervasive=False),
        Standard("ADR", (1, 1), True, check_adr, compile_adr, pervasive=False),
    )
}
