"""Types of APRIL programs as the checker and compiler see them (Oberon ORB style).

Each type is an object; named types are the same object wherever the name is used,
so type identity is object identity (Modula-2's name equivalence).
"""

from __future__ import annotations

from april_lang.record import field, record

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

INT_MIN, INT_MAX = -(2**31), 2**31 - 1
CARD_MAX = 2**32 - 1
LONG_MIN, LONG_MAX = -(2**63), 2**63 - 1  # LONGINT: 64-bit, as gm2's


@record(eq=False)
class Type:
    """A type; ``name`` is empty for a type that no declaration names."""

    name: str = ""

    def __str__(self) -> str:
        return self.name or self.describe()

    def describe(self) -> str:
        return self.name


@record(eq=False)
class Basic(Type):
    """INTEGER CARDINAL REAL LONGREAL BOOLEAN CHAR BITSET, and the constant kinds."""

    kind: str = ""  # "int", "card", "long", "real", "bool", "char", "zz", "rr", "nil", "proc0"


@record(eq=False)
class Enum(Type):
    """An enumeration ``(a, b, c)``: its values' names, in order (BOOLEAN is one)."""

    values: list[str] = field(default_factory=list)

    def describe(self) -> str:
        return "(" + ", ".join(self.values) + ")"


@record(eq=False)
class Subrange(Type):
    """``[lo..hi]`` of a base type (a whole-number type, CHAR or an enumeration)."""

    # (these defaults, and Array's and OpenArray's, are there because Type's name has one: every
    # Subrange, Array and OpenArray is made with its types)
    base: Type = field(default_factory=Type)
    lo: int = 0
    hi: int = 0

    def describe(self) -> str:
        return f"[{self.lo}..{self.hi}]"


@record(eq=False)
class Array(Type):
    """``ARRAY index OF elem``: ``length`` elements, the first at index ``lo``."""

    index: Type = field(default_factory=Type)  # an ordinal type (subrange, enum, CHAR, BOOLEAN)
    elem: Type = field(default_factory=Type)
    lo: int = 0
    length: int = 0

    def describe(self) -> str:
        return f"ARRAY [{self.lo}..{self.lo + self.length - 1}] OF {self.elem}"


@record(eq=False)
class OpenArray(Type):
    """``ARRAY OF elem``, the type of an open array parameter."""

    elem: Type = field(default_factory=Type)

    def describe(self) -> str:
        return f"ARRAY OF {self.elem}"


@record(eq=False)
class RecordField:
    """A field of a record: its type and its place among the record's fields."""

    name: str
    type: Type
    index: int


@record(eq=False)
class Variants:
    """A record's variant part as gm2 lays it out: a C union of its arms (ELSE the last), each
    arm a struct of its items (a field's name, or a nested variant part)."""

    arms: list[list[str | Variants]] = field(default_factory=list)


@record(eq=False)
class Record(Type):
    """``RECORD ... END``: its fields by name, in order (variant parts flattened: each field is a
    cell of its own), and their layout (``layout``: the names and variant parts in order; empty
    means the fields one after another)."""

    fields: dict[str, RecordField] = field(default_factory=dict)
    layout: list[str | Variants] = field(default_factory=list)

    def describe(self) -> str:
        return "RECORD"


@record(eq=False)
class SetType(Type):
    """``SET OF base`` (BITSET: base None) over the values ``lo..hi`` of its base."""

    base: Type | None = None
    lo: int = 0
    hi: int = 31

    def describe(self) -> str:
        return f"SET OF {self.base}"


@record(eq=False)
class Pointer(Type):
    """``POINTER TO target`` (target None until a forward reference is resolved)."""

    target: Type | None = None

    def describe(self) -> str:
        return f"POINTER TO {self.target}"


@record
class Param:
    """A formal parameter of a procedure type: VAR or value, and its type."""

    is_var: bool
    type: Type


@record(eq=False)
class ProcType(Type):
    """``PROCEDURE (params): result``; result None for a proper procedure."""

    params: list[Param] = field(default_factory=list)
    result: Type | None = None

    def describe(self) -> str:
        ps = ", ".join(("VAR " if p.is_var else "") + str(p.type) for p in self.params)
        res = f": {self.result}" if self.result else ""
        return f"PROCEDURE ({ps}){res}"


@record(eq=False)
class Opaque(Type):
    """An opaque type of a native module (FRAME, FORCE, ...) or of a definition module (TYPE T;)."""

    module: str = ""
    members: tuple[str, ...] = ()  # for a union type: the member type names
    member_types: list[Type] = field(default_factory=list)  # and those types (set by the checker)
    # The type the implementation module declares for it: set only while that implementation
    # is checked (there the opaque type is the full type; everywhere else it is opaque).
    full: Type | None = None
    pointer: bool = False  # of a definition module: a pointer (PIM), so NIL is one of its values


@record(eq=False)
class StringType(Type):
    """The type of a string constant of the given length (a 1-char string is also a CHAR)."""

    length: int = 0

    def describe(self) -> str:
        return f"string of length {self.length}"


INTEGER = Basic("INTEGER", "int")
CARDINAL = Basic("CARDINAL", "card")
REAL = Basic("REAL", "real")
LONGREAL = Basic("LONGREAL", "real")
BOOLEAN = Enum("BOOLEAN", ["FALSE", "TRUE"])
CHAR = Basic("CHAR", "char")
BITSET = SetType("BITSET", None, 0, 31)
ZZ = Basic("integer constant", "zz")  # untyped integer constants: compatible with INTEGER and CARDINAL
RR = Basic("real constant", "rr")
NILTYPE = Basic("NIL", "nil")
PROC = ProcType("PROC")
LONGINT = Basic("LONGINT", "long")
# Module SYSTEM's types (PIM): ADDRESS, compatible with every pointer type; WORD and BYTE, which
# take any value of their size (a whole number, a set, a CHAR) and give it back by type transfer.
ADDRESS = Opaque("ADDRESS", "SYSTEM", pointer=True)
WORD = Basic("WORD", "word")
BYTE = Basic("BYTE", "byte")


def base_of(t: Type) -> Type:
    """The host type of a subrange (and the full type of an opaque type inside its implementation);
    other types are their own base."""
    while True:
        if isinstance(t, Subrange):
            t = t.base
        elif isinstance(t, Opaque) and t.full is not None:
            t = t.full
        else:
            return t


def is_integer(t: Type) -> bool:
    b = base_of(t)
    return isinstance(b, Basic) and b.kind in ("int", "card", "long", "zz")


def is_real(t: Type) -> bool:
    b = base_of(t)
    return isinstance(b, Basic) and b.kind in ("real", "rr")


def is_ordinal(t: Type) -> bool:
    b = base_of(t)
    return is_integer(b) or b is CHAR or isinstance(b, Enum)


def is_aggregate(t: Type) -> bool:
    """Values held in a Python list (copied on assignment)."""
    return isinstance(t, Array | Record | OpenArray)


def ordinal_range(t: Type) -> tuple[int, int]:
    if isinstance(t, Subrange):
        return t.lo, t.hi
    b = base_of(t)
    if isinstance(b, Enum):
        return 0, len(b.values) - 1
    if b is CHAR:
        return 0, 255
    if b is CARDINAL:
        return 0, CARD_MAX
    if b is LONGINT:
        return LONG_MIN, LONG_MAX
    return INT_MIN, INT_MAX


def char_array_length(t: Type) -> int | None:
    if isinstance(t, Array) and base_of(t.elem) is CHAR:
        return t.length
    return None


def zero_value(t: Type) -> Any:
    """The initial value of a variable of type t (as a Python value; aggregates are fresh lists)."""
    b = base_of(t)
    if isinstance(b, Basic):
        if b.kind == "real":
            return 0.0
        return 0
    if b is BOOLEAN:
        return False
    if isinstance(b, Enum | SetType):
        return 0
    if isinstance(b, Array):
        return [zero_value(b.elem) for _ in range(b.length)]
    if isinstance(b, Record):
        return [zero_value(f.type) for f in b.fields.values()]
    return None  # pointers, procedures, opaque values


# The type of an expression found wrong: compatible with everything, so one mistake reports once.
ERROR = Basic("<error>", "error")
# The result of ORD, HIGH, TRUNC and bare-literal subranges: a whole number compatible with
# both INTEGER and CARDINAL, as gm2 -fpim accepts it.
WHOLE = Basic("CARDINAL", "zz")


def is_char_like(t: Type) -> bool:
    return base_of(t) is CHAR or (isinstance(t, StringType) and t.length == 1)


def type_name(t: Type | None) -> str:
    """A type as error messages name it."""
    if t is None:
        return "no type"
    if isinstance(t, StringType):
        return "CHAR" if t.length == 1 else f"string of length {t.length}"
    return str(t)


def type_size(t: Type) -> int:
    """The size of a value of type t in bytes, as SIZE and TSIZE give it: gm2's on x86-64
    (INTEGER 4, BOOLEAN 4, REAL 8, LONGREAL 16, a record's fields aligned as C aligns them)."""
    if isinstance(t, Subrange) and kind_of_basic(t.base) == "zz":
        return 8  # a subrange of bare literals: gm2's base is its 64-bit constant type
    b = base_of(t)
    if isinstance(b, Array):
        return b.length * type_size(b.elem)
    if isinstance(b, Record):
        return record_layout(b)[1]
    if b is CHAR or b is BYTE:
        return 1
    if b is LONGREAL:
        return 16
    if isinstance(b, Basic) and b.kind in ("real", "long"):
        return 8
    if isinstance(b, Pointer | ProcType | Opaque):
        return 8
    if isinstance(b, SetType):
        return (b.hi - b.lo) // 32 * 4 + 4  # a word per 32 elements
    return 4


def type_align(t: Type) -> int:
    """The alignment of a value of type t in a record (C's on x86-64: its size, up to 16)."""
    b = base_of(t)
    if isinstance(b, Array):
        return type_align(b.elem)
    if isinstance(b, Record):
        return max((type_align(f.type) for f in b.fields.values()), default=1)
    if isinstance(b, SetType):
        return 4
    return min(type_size(t), 16)


def record_layout(r: Record) -> tuple[list[int], int]:
    """The offset of each field of r (in the order of r.fields) and r's size, as gm2 (C) lays
    them out: fields aligned, a variant part a union of structs (its arms overlaid, each padded
    to its alignment), the size rounded up to the record's alignment."""
    at: dict[str, int] = {}
    size, align = _struct_layout(r.layout or list(r.fields), r, at, 0)
    return [at[n] for n in r.fields], (size + align - 1) // align * align


def _struct_layout(items: list[str | Variants], r: Record, at: dict[str, int], base: int) -> tuple[int, int]:
    """Lays items out as a C struct from offset base (recording each field's offset in at):
    the struct's size (unpadded) and alignment."""
    end, align = 0, 1
    for item in items:
        if isinstance(item, Variants):
            size, a = _union_layout(item, r, at, base + _aligned(end, _union_align(item, r)))
        else:
            t = r.fields[item].type
            a, size = type_align(t), type_size(t)
            at[item] = base + _aligned(end, a)
        align = max(align, a)
        end = _aligned(end, a) + size
    return end, align


def _union_layout(v: Variants, r: Record, at: dict[str, int], base: int) -> tuple[int, int]:
    """Lays a variant part's arms over each other from offset base: the union's size and alignment."""
    size, align = 0, 1
    for arm in v.arms:
        s, a = _struct_layout(arm, r, at, base)
        size, align = max(size, _aligned(s, a)), max(align, a)
    return _aligned(size, align), align


def _union_align(v: Variants, r: Record) -> int:
    return max((_struct_layout(arm, r, {}, 0)[1] for arm in v.arms), default=1)


def _aligned(n: int, a: int) -> int:
    return (n + a - 1) // a * a


def kind_of_basic(t: Type) -> str:
    """The kind of a basic type ("int", "card", ...), "" for any other type."""
    b = base_of(t)
    return b.kind if isinstance(b, Basic) else ""


def is_pointer(t: Type) -> bool:
    """A pointer type or SYSTEM's ADDRESS (what ADDRESS converts to and from)."""
    b = base_of(t)
    return isinstance(b, Pointer) or b is ADDRESS


def as_bits(t: Type) -> int | None:
    """How many bits a value of t is, when it is a whole number of bits a type transfer can
    reinterpret (whole numbers, CHAR, enumerations, sets of up to 32 elements, WORD, BYTE)."""
    b = base_of(t)
    if isinstance(b, SetType):
        return b.hi - b.lo + 1 if b.hi - b.lo < 32 else None
    if is_integer(b) or b is CHAR or b is WORD or b is BYTE or (isinstance(b, Enum) and b is not BOOLEAN):
        return 8 * type_size(b)
    return None


def byte_layout(t: Type) -> Any:
    """How the bytes of a value of type t are made when it is passed to a value ARRAY OF BYTE
    formal (PIM: any value may be): ("i", n) a whole number, CHAR, BOOLEAN, enumeration, set,
    WORD or BYTE of n bytes (little-endian, as gm2 on x86-64), ("f", n) a REAL (IEEE double) or
    a LONGREAL (x87 extended in 16 bytes), ("A", elem) an array, ("R", fields, offsets, size) a
    record laid out as type_size counts it (padding 0; the arms of a variant part overlaid,
    their bytes or-ed); None for pointers, procedures and opaque values, whose bytes are no
    one's business here."""
    b = base_of(t)
    if isinstance(b, Array):
        inner = byte_layout(b.elem)
        return None if inner is None else ("A", inner)
    if isinstance(b, Record):
        fields = tuple(byte_layout(f.type) for f in b.fields.values())
        if any(f is None for f in fields):
            return None
        offsets, size = record_layout(b)
        return ("R", fields, tuple(offsets), size)
    if is_real(b):
        return ("f", type_size(b))
    if is_integer(b) or b is CHAR or b is WORD or b is BYTE or isinstance(b, Enum | SetType):
        return ("i", type_size(t))
    return None


def transfer_kind(dst: Type, src: Type) -> str | None:
    """What the type transfer dst(x) of a value of type src does (PIM): "nil" NIL as a pointer or
    procedure; "address" between pointer types and ADDRESS; "bits" the same bits read as another
    type of the same size (BITSET(c), CARDINAL(s), INTEGER(w), CARDINAL(i)); "value" a conversion between
    ordinal and REAL types (as VAL); None when there is none."""
    bd, bs = base_of(dst), base_of(src)
    if bs is NILTYPE and (isinstance(bd, Pointer | ProcType) or bd is ADDRESS):
        return "nil"
    if is_pointer(bd) and is_pointer(bs):
        return "address"
    kinds = (bd, bs)
    if (bd is WORD or bd is BYTE) and kind_of_basic(bs) == "zz":
        return "bits"  # BYTE(0), WORD(-2): a whole-number constant's low bits (gm2)
    if any(isinstance(k, SetType) or k is WORD or k is BYTE for k in kinds):
        sizes = {type_size(k) for k in kinds}
        return "bits" if as_bits(bd) and as_bits(bs) and len(sizes) == 1 else None
    if {kind_of_basic(bd), kind_of_basic(bs)} == {"int", "card"}:
        return "bits"  # CARDINAL(-1) = 4294967295, INTEGER(4294967295) = -1 (gm2: a cast)
    if (is_ordinal(bd) or is_real(bd)) and (is_ordinal(bs) or is_real(bs)):
        return "value"
    return None


def byte_cell_ok(formal: Type, actual: Type) -> bool:
    """A variable of one byte (BYTE, CHAR) given to a VAR ARRAY OF BYTE formal: the formal is
    that one byte, read and written through (PIM lets such a formal take any variable)."""
    return (
        isinstance(formal, OpenArray)
        and base_of(formal.elem) is BYTE
        and (base_of(actual) is BYTE or base_of(actual) is CHAR)
    )


def arith_kind(t: Type) -> str:
    """How arithmetic instructions compute on values of type t (opcodes.py): R real, C CARDINAL,
    I INTEGER, L LONGINT, Z an untyped whole number."""
    b = base_of(t)
    if is_real(b):
        return "R"
    if b is CARDINAL:
        return "C"
    if b is INTEGER:
        return "I"
    if b is LONGINT:
        return "L"
    return "Z"


def range_of(t: Type) -> tuple[int | None, int | None]:
    """The value range a variable of type t must keep, or (None, None) when it needs no check."""
    if isinstance(t, Subrange):
        return t.lo, t.hi
    b = base_of(t)
    if b is CARDINAL:
        return 0, CARD_MAX
    if b is INTEGER:
        return INT_MIN, INT_MAX
    if b is LONGINT:
        return LONG_MIN, LONG_MAX
    if b is CHAR:
        return 0, 255
    if isinstance(b, Enum) and b is not BOOLEAN:
        return 0, len(b.values) - 1
    return None, None
