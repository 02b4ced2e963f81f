"""@record: the part of ``@dataclass`` the start path uses, at a fraction of its price.

``@record``, ``@record(eq=False)`` and ``@record(frozen=True)`` make what the same @dataclass
would make of a class: a constructor taking the annotated fields in the order declared (a base
class's first; those with a value or a ``field(default_factory=...)`` optional), a repr
``Name(a=1, b=2)``, and unless eq=False an ``==`` comparing the fields as a tuple (the class then
unhashable, or hashed on them when frozen). Pattern matching sees the fields (``__match_args__``).
``field(init=False, default=None)`` is an attribute that is no argument of the constructor and
no part of repr or ``==`` (the AST's annotations).

Why not @dataclass: importing dataclasses imports inspect, ast, dis and tokenize (about 5 ms),
and each class it makes costs two compiled functions and a look at its signature; a process
start pays that before the first line of a program is read. This compiles one function, the
constructor, per class, and that on the class's first instance.
"""

from __future__ import annotations

TYPE_CHECKING = False  # typing's own flag costs the typing import; type checkers know the name
if TYPE_CHECKING:
    from typing import Any, TypeVar, dataclass_transform

    C = TypeVar("C", bound=type)
    R = TypeVar("R")
else:

    def dataclass_transform(**_options):
        return lambda decorator: decorator


_REQUIRED = object()


class Field:
    """What ``field(...)`` leaves in a class body until @record reads it."""

    def __init__(self, default: object, factory: object, init: bool):
        self.default, self.factory, self.init = default, factory, init


def field(*, default: Any = _REQUIRED, default_factory: Any = None, init: bool = True) -> Any:
    """A field with a default made afresh for each instance, or (init=False) one set to default."""
    return Field(default, default_factory, init)


@dataclass_transform(field_specifiers=(field,))
def record(cls: C | None = None, *, eq: bool = True, frozen: bool = False) -> Any:
    """The decorator (see the module's docstring)."""
    if cls is None:
        return lambda cls: _make(cls, eq, frozen)
    return _make(cls, eq, frozen)


def _make(cls: C, eq: bool, frozen: bool) -> C:
    spec: dict[str, object] = dict(getattr(cls, "_record_fields", {}))  # name -> default or Field
    for name, kind in cls.__dict__.get("__annotations__", {}).items():
        if kind.startswith("ClassVar"):
            continue
        value = cls.__dict__.get(name, _REQUIRED)
        if isinstance(value, Field):
            if not value.init:
                setattr(cls, name, value.default)
            else:
                delattr(cls, name)  # as @dataclass: the instance has it, the class not
        spec[name] = value
    fields = tuple(f for f, v in spec.items() if not (isinstance(v, Field) and not v.init))
    setattr(cls, "__init__", _first_init(cls, spec, fields, frozen))  # noqa: B010 -- (a class of C)
    setattr(cls, "__match_args__", fields)  # noqa: B010
    setattr(cls, "_record_fields", spec)  # noqa: B010
    if "__repr__" not in cls.__dict__:
        setattr(cls, "__repr__", _repr)  # noqa: B010
    if eq and "__eq__" not in cls.__dict__:
        setattr(cls, "__eq__", _eq)  # noqa: B010
        setattr(cls, "__hash__", _hash if frozen else None)  # noqa: B010
    if frozen:
        setattr(cls, "__setattr__", _frozen)  # noqa: B010
        setattr(cls, "__delattr__", _frozen)  # noqa: B010
    return cls


def _first_init(cls: type, spec: dict[str, object], fields: tuple[str, ...], frozen: bool) -> Any:
    """A constructor that makes the class's own on its first call and hands over to it: compiling
    the constructor is most of what a record class costs, and a start makes all the classes of its
    modules but instances of few of them."""

    def __init__(self: Any, *args: Any, **kwargs: Any) -> None:
        init = _compile_init(cls, spec, fields, frozen)
        setattr(cls, "__init__", init)  # noqa: B010
        init(self, *args, **kwargs)

    return __init__


def _compile_init(cls: type, spec: dict[str, object], fields: tuple[str, ...], frozen: bool) -> Any:
    """``def __init__(self, a, b=_b, c=_REQUIRED): self.a = a ...`` for the fields of a record."""
    namespace: dict[str, object] = {"_REQUIRED": _REQUIRED, "_set": object.__setattr__}
    arguments, body = [], []
    for f in fields:
        value = spec[f]
        if isinstance(value, Field):  # a factory
            namespace[f"_{f}"] = value.factory
            arguments.append(f"{f}=_REQUIRED")
            value_text = f"_{f}() if {f} is _REQUIRED else {f}"
        else:
            if value is not _REQUIRED:
                namespace[f"_{f}"] = value
            arguments.append(f if value is _REQUIRED else f"{f}=_{f}")
            value_text = f
        body.append(f"_set(self, {f!r}, {value_text})" if frozen else f"self.{f} = {value_text}")
    exec(f"def __init__(self, {', '.join(arguments)}):\n    " + ("\n    ".join(body) or "pass"), namespace)
    init: Any = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    return init


def replace(obj: R, **changes: Any) -> R:
    """A copy of a record with some fields changed (dataclasses.replace)."""
    kind: Any = type(obj)
    values = {f: getattr(obj, f) for f in kind.__match_args__}
    return kind(**(values | changes))


_in_repr: set[int] = set()  # the records being shown: a cycle (a type pointing at itself) shows "..."


def _repr(self: Any) -> str:
    if id(self) in _in_repr:
        return "..."
    _in_repr.add(id(self))
    try:
        fields = ", ".join(f"{f}={getattr(self, f)!r}" for f in self.__match_args__)
    finally:
        _in_repr.discard(id(self))
    return f"{type(self).__qualname__}({fields})"


def _values(self: Any) -> tuple[Any, ...]:
    return tuple(getattr(self, f) for f in self.__match_args__)


def _eq(self: Any, other: Any) -> Any:
    if other.__class__ is not self.__class__:
        return NotImplemented
    return _values(self) == _values(other)


def _hash(self: Any) -> int:
    return hash(_values(self))


def _frozen(self: Any, name: str, *_value: Any) -> None:
    raise AttributeError(f"cannot assign to field {name!r}")  # a frozen record is not changed
