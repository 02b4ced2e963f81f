"""The trace's `line` cell read back (docs/contract.md, the trace CSV): the program's line as a
number, a user module's as FILE:LINE with the module's file named as the run's errors name it.
No numpy here: `april test` and `april sweep` read traces with it (figures.py)."""

from __future__ import annotations


def source_line(cell: str) -> tuple[str | None, int]:
    """(None, 41) for the program's line 41, ("Skills.mod", 27) for Skills.mod:27, (None, 0) for an
    empty cell."""
    file, colon, line = cell.rpartition(":")
    return (file if colon else None), int(line or 0)
