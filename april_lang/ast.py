"""The abstract syntax tree of an APRIL (PIM Modula-2) compilation unit.

The parser builds these nodes; the checker resolves names and types and writes its
findings into the annotation fields, which start as None; the compiler reads the
annotated tree. The annotation fields are the checker -> compiler contract, all of it:

    TypeExpr.type        the resolved type (types.py)
    Expr.type            the expression's type; ERROR (checker.py) when it was wrong
    Expr.const_value     its value when the expression is constant (folded), else None
    Name.symbol          what the name denotes: a symbols.Symbol, a checker.WithField (a
    Field.symbol           field of an enclosing WITH's record) or a types.RecordField
    Binary.operand_type  the type both operands are computed in (after INTEGER/REAL mixing)
    Call.call_kind       how the call compiles: "std" (a standard procedure, std_name),
    ProcCall.call_kind     "transfer" (a type transfer T(x)), "proc", "native" (a library
                           module's procedure) or "value" (a procedure variable)
    Call.std_name        the standard procedure's name (standard.py), with call_kind "std"
    With.slot            the hidden variable (symbols.VarSym) holding the record in the body
    ProcDecl.symbol      the procedure's symbols.ProcSym
    ProcDecl.impl_type   in an implementation module: the heading's own ProcType (its
                           parameters as the implementation names them), else None

Besides the tree the checker returns a checker.ModuleInfo (the module's scope, its
procedures, the library and user modules it imports).

Every node carries ``pos``, the position of its first token (1-based line and
column), which is where errors about the node are reported.

Contract between the front end (parser) and the back end (checker, compiler):
change it only by adding fields with defaults, so both sides keep working.
"""

from __future__ import annotations

from april_lang.position import Pos  # (its own module: the VM and the messages need no AST)
from april_lang.record import dataclass_transform, field, record

TYPE_CHECKING = False  # (not typing's: importing typing costs a start about 2 ms)
if TYPE_CHECKING:
    from typing import Any, Literal, TypeVar

    from april_lang import types as T
    from april_lang.symbols import ProcSym, VarSym

    N = TypeVar("N", bound=type)


# ---------------------------------------------------------------- node classes


def annotation(*, init: Literal[False] = False) -> Any:
    """A field the checker fills: None until then, and not an argument of the constructor."""
    return field(init=False, default=None)


@dataclass_transform(eq_default=False, field_specifiers=(annotation,))
def node(cls: N) -> N:
    """``@dataclass(eq=False)`` for a node class, at a fraction of its price (record.py): the
    fields in the order declared (the base class's first) make the constructor's arguments, those
    with a value optional; annotation() fields start as None and are not shown by repr."""
    return record(eq=False)(cls)


@node
class Node:
    pos: Pos

    def __repr__(self) -> str:
        fields = ", ".join(f"{f}={getattr(self, f)!r}" for f in self.__match_args__)
        return f"{type(self).__qualname__}({fields})"


# ---------------------------------------------------------------- names


@node
class Ident(Node):
    """A bare identifier where the grammar wants a name (declared names, field names)."""

    name: str


@node
class QualIdent(Node):
    """``A`` or ``M.A`` in a type position (module-qualified names)."""

    parts: list[str]


# ---------------------------------------------------------------- types


@node
class TypeExpr(Node):
    # Filled by the checker: the resolved type object.
    type: Any = annotation()


@node
class NamedType(TypeExpr):
    name: QualIdent


@node
class EnumType(TypeExpr):
    names: list[Ident]


@node
class SubrangeType(TypeExpr):
    base: QualIdent | None  # PIM's  T[lo..hi]
    lo: Expr
    hi: Expr


@node
class ArrayType(TypeExpr):
    """``ARRAY i1, i2 OF elem`` -- several index types mean nested arrays."""

    index_types: list[TypeExpr]
    elem: TypeExpr


@node
class FieldList(Node):
    names: list[Ident]
    typ: TypeExpr


@node
class VariantPart(Node):
    """``CASE tag: T OF labels: fields | ... ELSE fields END`` inside a RECORD."""

    tag: Ident | None
    tag_type: QualIdent
    variants: list[tuple[list[CaseLabel], list[FieldList | VariantPart]]]
    else_fields: list[FieldList | VariantPart] | None


@node
class RecordType(TypeExpr):
    fields: list[FieldList | VariantPart]


@node
class SetType(TypeExpr):
    base: TypeExpr


@node
class PointerType(TypeExpr):
    target: TypeExpr  # a NamedType may name a type declared later in the same TYPE section


@node
class FormalType(Node):
    """Type of a formal parameter: ``T`` or ``ARRAY OF T`` (open array)."""

    open_array: bool
    name: QualIdent


@node
class ProcType(TypeExpr):
    """``PROCEDURE (VAR INTEGER, ARRAY OF CHAR): REAL``."""

    params: list[tuple[bool, FormalType]]  # (is_var, type)
    result: QualIdent | None


# ---------------------------------------------------------------- expressions


@node
class Expr(Node):
    # Filled by the checker.
    type: Any = annotation()
    const_value: Any = annotation()  # set when the expression is constant


@node
class Name(Expr):
    """An identifier in an expression or designator; may name a module (``Frames`` in ``Frames.Trans``)."""

    name: str
    symbol: Any = annotation()


@node
class Field(Expr):
    """``base.name``: a record field, or a qualified name when base names a module."""

    base: Expr
    name: str
    symbol: Any = annotation()


@node
class Index(Expr):
    """``base[i, j]``; several indices are nested indexing."""

    base: Expr
    indices: list[Expr]


@node
class Deref(Expr):
    """``base^``."""

    base: Expr


@node
class Call(Expr):
    """A function call in an expression (also used for procedure-call statements, see ProcCall)."""

    func: Expr
    args: list[Expr]
    # Filled by the checker.
    call_kind: str | None = annotation()
    std_name: str | None = annotation()


@node
class Binary(Expr):
    """op is the operator's spelling normalised: + - * / DIV MOD AND OR = # < <= > >= IN.

    (``&`` is given as AND, ``<>`` as #.)"""

    op: str
    left: Expr
    right: Expr
    operand_type: Any = annotation()  # filled by the checker


@node
class Unary(Expr):
    """op is one of + - NOT (``~`` is given as NOT)."""

    op: str
    operand: Expr


@node
class IntLit(Expr):
    value: int


@node
class RealLit(Expr):
    value: float


@node
class CharLit(Expr):
    """``0C``, ``101C`` (octal character codes)."""

    value: str


@node
class StringLit(Expr):
    """'...' or "..."; a string of length 1 is also usable as a CHAR (checker's job)."""

    value: str


@node
class SetElem(Node):
    lo: Expr
    hi: Expr | None


@node
class SetLit(Expr):
    """``{1, 3..5}`` (type None: BITSET) or ``Colours{red}``."""

    type_name: QualIdent | None
    elements: list[SetElem]


# ---------------------------------------------------------------- statements


@node
class Stmt(Node):
    pass


@node
class Assign(Stmt):
    target: Expr
    value: Expr


@node
class ProcCall(Stmt):
    """A procedure call statement; ``args`` is None when written without parentheses."""

    proc: Expr
    args: list[Expr] | None
    # Filled by the checker, as for Call.
    call_kind: str | None = annotation()
    std_name: str | None = annotation()


@node
class If(Stmt):
    branches: list[tuple[Expr, list[Stmt]]]  # IF and each ELSIF
    else_body: list[Stmt] | None


@node
class CaseLabel(Node):
    lo: Expr
    hi: Expr | None  # a range lo..hi


@node
class CaseArm(Node):
    labels: list[CaseLabel]
    body: list[Stmt]


@node
class Case(Stmt):
    expr: Expr
    arms: list[CaseArm]
    else_body: list[Stmt] | None


@node
class While(Stmt):
    cond: Expr
    body: list[Stmt]


@node
class Repeat(Stmt):
    body: list[Stmt]
    cond: Expr


@node
class For(Stmt):
    var: Name
    start: Expr
    stop: Expr
    step: Expr | None
    body: list[Stmt]


@node
class Loop(Stmt):
    body: list[Stmt]


@node
class Exit(Stmt):
    pass


@node
class With(Stmt):
    record: Expr
    body: list[Stmt]
    slot: VarSym | None = annotation()  # filled by the checker


@node
class Return(Stmt):
    value: Expr | None


# ---------------------------------------------------------------- declarations


@node
class Decl(Node):
    pass


@node
class ConstDecl(Decl):
    name: Ident
    value: Expr


@node
class TypeDecl(Decl):
    name: Ident
    typ: TypeExpr | None  # None: an opaque type (definition modules only)


@node
class VarDecl(Decl):
    names: list[Ident]
    typ: TypeExpr


@node
class FormalParam(Node):
    names: list[Ident]
    is_var: bool
    typ: FormalType


@node
class ProcHeading(Node):
    name: Ident
    params: list[FormalParam]
    result: QualIdent | None


@node
class ProcDecl(Decl):
    heading: ProcHeading
    decls: list[Decl]
    body: list[Stmt] | None  # None when there is no BEGIN part
    end_name: Ident
    # Filled by the checker.
    symbol: ProcSym | None = annotation()
    impl_type: T.ProcType | None = annotation()


@node
class ProcForward(Decl):
    """A bare procedure heading, as in a definition module."""

    heading: ProcHeading


@node
class LocalModule(Decl):
    """``MODULE name; IMPORT ...; EXPORT [QUALIFIED] ...; decls BEGIN body END name`` inside a
    module or procedure: a wall around its declarations (PIM ch. 24)."""

    name: Ident
    imports: list[Import]
    exports: list[Ident]
    qualified: bool  # EXPORT QUALIFIED: the names are reached only as name.x
    decls: list[Decl]
    body: list[Stmt] | None
    end_name: Ident


# ---------------------------------------------------------------- units


@node
class Import(Node):
    """``FROM module IMPORT names;`` (module set) or ``IMPORT names;`` (module None)."""

    module: Ident | None
    names: list[Ident]


@node
class Module(Node):
    """``MODULE name; imports decls BEGIN body END name.``"""

    name: Ident
    imports: list[Import]
    decls: list[Decl]
    body: list[Stmt] | None
    end_name: Ident
    implementation: bool = False  # IMPLEMENTATION MODULE (the body of a definition module)


@node
class DefinitionModule(Node):
    """``DEFINITION MODULE name; imports decls END name.`` -- also the interface text of native modules."""

    name: Ident
    imports: list[Import]
    decls: list[Decl]  # ConstDecl, TypeDecl (possibly opaque), VarDecl, ProcForward
    end_name: Ident
