"""Hints for a name the checker cannot find (docs/contract.md, Errors): the library module that
exports it when it was not imported ("WriteString is exported by InOut: add it to FROM InOut
IMPORT WriteString"), else the closest names that are in scope ("did you mean Move?").

Closeness is difflib's ratio on the names in lower case, so that a wrong capital (writestring)
finds its name as well as a slip of the fingers (Mvoe)."""

from __future__ import annotations

from collections.abc import Iterable

from april_lang import ast as A

CUTOFF = 0.75  # below this, a "suggestion" is more often noise than help
SHORTEST = 3  # a name of one or two letters is close to too many others to suggest any
MAX_SUGGESTIONS = 3


def interface_names(tree: A.DefinitionModule) -> set[str]:
    """The names a definition module exports: its constants, types (and an enumeration's
    constants), variables and procedures."""
    names: set[str] = set()
    for decl in tree.decls:
        if isinstance(decl, A.ConstDecl):
            names.add(decl.name.name)
        elif isinstance(decl, A.TypeDecl):
            names.add(decl.name.name)
            if isinstance(decl.typ, A.EnumType):
                names.update(n.name for n in decl.typ.names)
        elif isinstance(decl, A.VarDecl):
            names.update(n.name for n in decl.names)
        elif isinstance(decl, A.ProcForward):
            names.add(decl.heading.name.name)
    return names


def closest(name: str, candidates: Iterable[str]) -> list[str]:
    """The candidates nearest to name, best first (at most MAX_SUGGESTIONS), name itself excluded."""
    if len(name) < SHORTEST:
        return []
    by_lower: dict[str, list[str]] = {}
    for candidate in sorted(set(candidates)):
        if candidate != name:
            by_lower.setdefault(candidate.lower(), []).append(candidate)
    import difflib  # here, not at the top: only a run with an error needs it

    near = difflib.get_close_matches(name.lower(), list(by_lower), n=MAX_SUGGESTIONS, cutoff=CUTOFF)
    return [original for lower in near for original in by_lower[lower]][:MAX_SUGGESTIONS]


def either(names: list[str]) -> str:
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]


def unknown_name_hint(name: str, in_scope: Iterable[str], library: dict[str, set[str]]) -> str:
    """The text to append to "undeclared identifier NAME" (empty when there is nothing useful)."""
    exporters = sorted(module for module, names in library.items() if name in names)
    if exporters:
        return f"; {name} is exported by {either(exporters)}: add it to FROM {exporters[0]} IMPORT {name}"
    near = closest(name, in_scope)
    if near:
        return f"; did you mean {either(near)}?"
    for module in sorted(library):
        near = closest(name, library[module])
        if near:
            return f"; did you mean {either(near)}, exported by {module}?"
    return ""


def unexported_name_hint(name: str, exports: Iterable[str]) -> str:
    """The text to append to "module M does not export NAME"."""
    near = closest(name, exports)
    return f"; did you mean {either(near)}?" if near else ""
