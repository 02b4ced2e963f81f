"""A place in the source (line and column): what the AST's nodes, the bytecode's line table and the
messages share, in a module of its own so that running a cached program never imports the AST."""

from __future__ import annotations


class Pos:
    """A place in the source: 1-based line and column. (A plain class with slots: there is one
    for every token.)"""

    __slots__ = ("line", "col")
    __match_args__ = ("line", "col")

    def __init__(self, line: int, col: int):
        self.line = line
        self.col = col

    def __str__(self) -> str:
        return f"{self.line}:{self.col}"

    def __repr__(self) -> str:
        return f"Pos(line={self.line!r}, col={self.col!r})"

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not Pos:
            return NotImplemented
        assert isinstance(other, Pos)
        return self.line == other.line and self.col == other.col

    def __hash__(self) -> int:
        return hash((self.line, self.col))
