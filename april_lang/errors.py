"""Diagnostics: compile errors and runtime errors with source positions (docs/contract.md, Errors).

    FILE:LINE:COL: error: MESSAGE            (compile, exit status 1)
    FILE:LINE:COL: runtime error: MESSAGE    (run, exit status 3; safety stops 4)

each followed by the source line and a caret under the column, and for runtime
errors the chain of APRIL procedure calls, innermost first.
"""

from __future__ import annotations

from april_lang.position import Pos
from april_lang.record import field, record

EXIT_OK = 0
EXIT_COMPILE = 1
EXIT_USAGE = 2
EXIT_RUNTIME = 3
EXIT_SAFETY = 4


@record
class Diagnostic:
    """A compile error: where (``pos``, in ``file`` when not the program's) and what."""

    pos: Pos
    message: str
    # Set when the fault is in another file than the one compiled (an imported module):
    # its name and text, for the FILE:LINE:COL line and the excerpt.
    file: str | None = None
    source: str | None = None


class CompileErrors(Exception):
    """One or more compile errors of one source file, in source order."""

    # Set by the parser when the input merely ended too soon (an open IF, PROCEDURE,
    # comment or string): the REPL then reads another line instead of reporting.
    incomplete: bool = False

    def __init__(self, diagnostics: list[Diagnostic]):
        super().__init__("; ".join(f"{d.pos}: {d.message}" for d in diagnostics))
        # Faults in imported modules first (they cause what follows in their importers), then by position.
        files = list(dict.fromkeys(d.file for d in diagnostics if d.file is not None))
        self.diagnostics = sorted(
            diagnostics,
            key=lambda d: (files.index(d.file) if d.file is not None else len(files), d.pos.line, d.pos.col),
        )


@record
class CallSite:
    """One frame of the APRIL call chain: the procedure running and where it was."""

    proc: str
    pos: Pos
    file: str | None = None  # the module's file, when not the program's


@record
class AprilRuntimeError(Exception):
    """A runtime check failed (index, range, CASE, division, NIL, overflow, depth, ...)."""

    pos: Pos
    message: str
    chain: list[CallSite] = field(default_factory=list)  # innermost first
    exit_status: int = EXIT_RUNTIME
    file: str | None = None  # where pos is, when not in the program's file (an imported module)
    source: str | None = None

    def __str__(self) -> str:
        return f"{self.pos}: {self.message}"


class Halt(Exception):
    """HALT was executed: the program ends (exit status 0, as gm2's HALT without a code)."""


def source_excerpt(source: str, pos: Pos) -> str:
    """The source line at pos and a caret under its column; of a line longer than
    EXCERPT_WIDTH, the stretch around the column (a 10 MB line is not printed whole)."""
    lines = source.split("\n")  # the lines the positions count ("\f" and the like break none)
    if not 1 <= pos.line <= len(lines):
        return ""
    text = lines[pos.line - 1].rstrip("\r").expandtabs(1)
    col = max(pos.col - 1, 0)
    if len(text) > EXCERPT_WIDTH:
        start = max(0, min(col - EXCERPT_WIDTH // 2, len(text) - EXCERPT_WIDTH))
        head, tail = ("..." if start > 0 else ""), ("..." if start + EXCERPT_WIDTH < len(text) else "")
        text = head + text[start : start + EXCERPT_WIDTH] + tail
        col = col - start + len(head)
    caret = " " * col + "^"
    return f"  {text}\n  {caret}\n"


EXCERPT_WIDTH = 160


def format_compile_error(filename: str, source: str, diag: Diagnostic) -> str:
    if diag.file is not None:
        filename, source = diag.file, diag.source or ""
    return f"{filename}:{diag.pos.line}:{diag.pos.col}: error: {diag.message}\n" + source_excerpt(
        source, diag.pos
    )


def format_compile_warning(filename: str, source: str, diag: Diagnostic) -> str:
    """A checker's warning: FILE:LINE:COL: warning: MESSAGE and the excerpt; it changes no exit status."""
    if diag.file is not None:
        filename, source = diag.file, diag.source or ""
    return f"{filename}:{diag.pos.line}:{diag.pos.col}: warning: {diag.message}\n" + source_excerpt(
        source, diag.pos
    )


def format_runtime_error(filename: str, source: str, err: AprilRuntimeError) -> str:
    main_file = filename
    if err.file is not None:
        filename, source = err.file, err.source or ""
    text = f"{filename}:{err.pos.line}:{err.pos.col}: runtime error: {err.message}\n"
    text += source_excerpt(source, err.pos)
    for site in err.chain:
        if site.proc.startswith("..."):
            text += f"  {site.proc}\n"  # an abbreviated stretch of a deep chain
            continue
        text += f"  in {site.proc} at {site.file or main_file}:{site.pos.line}:{site.pos.col}\n"
    return text
