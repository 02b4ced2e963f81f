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

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from april_lang.symbols import ProcSym, VarSym
    from april_lang.types import ProcType


@dataclass(frozen=True, slots=True)
class Pos:
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.line}:{self.col}"


@dataclass(eq=False)
class Node:
    pos: Pos


# ---------------------------------------------------------------- names


@dataclass(eq=False)
class Ident(Node):
    """A bare identifier where the grammar wants a name (declared names, field names)."""

    name: str


@dataclass(eq=False)
class QualIdent(Node):
    """``A`` or ``M.A`` in a type position (module-qualified names)."""

    parts: list[str]


# ---------------------------------------------------------------- types


@dataclass(eq=False)
class TypeExpr(Node):
    # Filled by the checker: the resolved type object.
    type: Any = field(default=None, init=False, repr=False)


@dataclass(eq=False)
class NamedType(TypeExpr):
    name: QualIdent


@dataclass(eq=False)
class EnumType(TypeExpr):
    names: list[Ident]


@dataclass(eq=False)
class SubrangeType(TypeExpr):
    base: QualIdent | None  # PIM's  T[lo..hi]
    lo: Expr
    hi: Expr


@dataclass(eq=False)
class ArrayType(TypeExpr):
    """``ARRAY i1, i2 OF elem`` -- several index types mean nested arrays."""

    index_types: list[TypeExpr]
    elem: TypeExpr


@dataclass(eq=False)
class FieldList(Node):
    names: list[Ident]
    typ: TypeExpr


@dataclass(eq=False)
class VariantPart(Node):
    """``CASE tag: T OF labels: fields | ... ELSE fields END`` inside a RECORD."""

    tag: Ident | None
    tag_type: QualIdent
    variants: list[tuple[list[CaseLabel], list[FieldList | VariantPart]]]
    else_fields: list[FieldList | VariantPart] | None


@dataclass(eq=False)
class RecordType(TypeExpr):
    fields: list[FieldList | VariantPart]


@dataclass(eq=False)
class SetType(TypeExpr):
    base: TypeExpr


@dataclass(eq=False)
class PointerType(TypeExpr):
    target: TypeExpr  # a NamedType may name a type declared later in the same TYPE section


@dataclass(eq=False)
class FormalType(Node):
    """Type of a formal parameter: ``T`` or ``ARRAY OF T`` (open array)."""

    open_array: bool
    name: QualIdent


@dataclass(eq=False)
class ProcType(TypeExpr):
    """``PROCEDURE (VAR INTEGER, ARRAY OF CHAR): REAL``."""

    params: list[tuple[bool, FormalType]]  # (is_var, type)
    result: QualIdent | None


# ---------------------------------------------------------------- expressions


@dataclass(eq=False)
class Expr(Node):
    # Filled by the checker.
    type: Any = field(default=None, init=False, repr=False)
    const_value: Any = field(default=None, init=False, repr=False)  # set when the expression is constant


@dataclass(eq=False)
class Name(Expr):
    """An identifier in an expression or designator; may name a module (``Frames`` in ``Frames.Trans``)."""

    name: str
    symbol: Any = field(default=None, init=False, repr=False)


@dataclass(eq=False)
class Field(Expr):
    """``base.name``: a record field, or a qualified name when base names a module."""

    base: Expr
    name: str
    symbol: Any = field(default=None, init=False, repr=False)


@dataclass(eq=False)
class Index(Expr):
    """``base[i, j]``; several indices are nested indexing."""

    base: Expr
    indices: list[Expr]


@dataclass(eq=False)
class Deref(Expr):
    """``base^``."""

    base: Expr


@dataclass(eq=False)
class Call(Expr):
    """A function call in an expression (also used for procedure-call statements, see ProcCall)."""

    func: Expr
    args: list[Expr]
    # Filled by the checker.
    call_kind: str | None = field(default=None, init=False, repr=False)
    std_name: str | None = field(default=None, init=False, repr=False)


@dataclass(eq=False)
class Binary(Expr):
    """op is the operator's spelling normalised: + - * / DIV MOD AND OR = # < <= > >= IN.

    (``&`` is given as AND, ``<>`` as #.)"""

    op: str
    left: Expr
    right: Expr
    operand_type: Any = field(default=None, init=False, repr=False)  # filled by the checker


@dataclass(eq=False)
class Unary(Expr):
    """op is one of + - NOT (``~`` is given as NOT)."""

    op: str
    operand: Expr


@dataclass(eq=False)
class IntLit(Expr):
    value: int


@dataclass(eq=False)
class RealLit(Expr):
    value: float


@dataclass(eq=False)
class CharLit(Expr):
    """``0C``, ``101C`` (octal character codes)."""

    value: str


@dataclass(eq=False)
class StringLit(Expr):
    """'...' or "..."; a string of length 1 is also usable as a CHAR (checker's job)."""

    value: str


@dataclass(eq=False)
class SetElem(Node):
    lo: Expr
    hi: Expr | None


@dataclass(eq=False)
class SetLit(Expr):
    """``{1, 3..5}`` (type None: BITSET) or ``Colours{red}``."""

    type_name: QualIdent | None
    elements: list[SetElem]


# ---------------------------------------------------------------- statements


@dataclass(eq=False)
class Stmt(Node):
    pass


@dataclass(eq=False)
class Assign(Stmt):
    target: Expr
    value: Expr


@dataclass(eq=False)
class ProcCall(Stmt):
    """A procedure call statement; ``args`` is None when written without parentheses."""

    proc: Expr
    args: list[Expr] | None
    # Filled by the checker, as for Call.
    call_kind: str | None = field(default=None, init=False, repr=False)
    std_name: str | None = field(default=None, init=False, repr=False)


@dataclass(eq=False)
class If(Stmt):
    branches: list[tuple[Expr, list[Stmt]]]  # IF and each ELSIF
    else_body: list[Stmt] | None


@dataclass(eq=False)
class CaseLabel(Node):
    lo: Expr
    hi: Expr | None  # a range lo..hi


@dataclass(eq=False)
class CaseArm(Node):
    labels: list[CaseLabel]
    body: list[Stmt]


@dataclass(eq=False)
class Case(Stmt):
    expr: Expr
    arms: list[CaseArm]
    else_body: list[Stmt] | None


@dataclass(eq=False)
class While(Stmt):
    cond: Expr
    body: list[Stmt]


@dataclass(eq=False)
class Repeat(Stmt):
    body: list[Stmt]
    cond: Expr


@dataclass(eq=False)
class For(Stmt):
    var: Name
    start: Expr
    stop: Expr
    step: Expr | None
    body: list[Stmt]


@dataclass(eq=False)
class Loop(Stmt):
    body: list[Stmt]


@dataclass(eq=False)
class Exit(Stmt):
    pass


@dataclass(eq=False)
class With(Stmt):
    record: Expr
    body: list[Stmt]
    slot: VarSym | None = field(default=None, init=False, repr=False)  # filled by the checker


@dataclass(eq=False)
class Return(Stmt):
    value: Expr | None


# ---------------------------------------------------------------- declarations


@dataclass(eq=False)
class Decl(Node):
    pass


@dataclass(eq=False)
class ConstDecl(Decl):
    name: Ident
    value: Expr


@dataclass(eq=False)
class TypeDecl(Decl):
    name: Ident
    typ: TypeExpr | None  # None: an opaque type (definition modules only)


@dataclass(eq=False)
class VarDecl(Decl):
    names: list[Ident]
    typ: TypeExpr


@dataclass(eq=False)
class FormalParam(Node):
    names: list[Ident]
    is_var: bool
    typ: FormalType


@dataclass(eq=False)
class ProcHeading(Node):
    name: Ident
    params: list[FormalParam]
    result: QualIdent | None


@dataclass(eq=False)
class ProcDecl(Decl):
    heading: ProcHeading
    decls: list[Decl]
    body: list[Stmt] | None  # None when there is no BEGIN part
    end_name: Ident
    # Filled by the checker.
    symbol: ProcSym | None = field(default=None, init=False, repr=False)
    impl_type: ProcType | None = field(default=None, init=False, repr=False)


@dataclass(eq=False)
class ProcForward(Decl):
    """A bare procedure heading, as in a definition module."""

    heading: ProcHeading


@dataclass(eq=False)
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


@dataclass(eq=False)
class Import(Node):
    """``FROM module IMPORT names;`` (module set) or ``IMPORT names;`` (module None)."""

    module: Ident | None
    names: list[Ident]


@dataclass(eq=False)
class Module(Node):
    """``MODULE name; imports decls BEGIN body END name.``"""

    name: Ident
    imports: list[Import]
    decls: list[Decl]
    body: list[Stmt] | None
    end_name: Ident
    implementation: bool = False  # IMPLEMENTATION MODULE (the body of a definition module)


@dataclass(eq=False)
class DefinitionModule(Node):
    """``DEFINITION MODULE name; imports decls END name.`` -- also the interface text of native modules."""

    name: Ident
    imports: list[Import]
    decls: list[Decl]  # ConstDecl, TypeDecl (possibly opaque), VarDecl, ProcForward
    end_name: Ident
