"""The comment pre-pass of the front end: blank out comments and pragmas before lexing.

Modula-2 comments nest -- ``(* a (* b *) c *)`` is one comment -- so no regular
expression (and so no lark terminal) can match them.  This pass replaces every
comment and every gm2 pragma ``<* ... *>`` by spaces, keeping the newlines, so
that the lexer sees the same line and column for every token as the source has.
It skips string literals, which may contain ``(*``, and reports the two lexical
errors that would otherwise derail the parser: an unclosed comment (at its
opening) and an unterminated string (at its quote; a string cannot span lines).
"""

from __future__ import annotations

import bisect
import re

from april_lang.ast import Pos
from april_lang.errors import Diagnostic
from april_lang.record import field, record

# What starts a comment, a pragma or a string outside comments.
_OPENERS = re.compile(r"""\(\*|<\*|['"]""")
# Inside a comment only its own delimiters count (quotes do not).
_COMMENT_DELIMITERS = re.compile(r"\(\*|\*\)")
_NOT_NEWLINE = re.compile(r"[^\n]")
# Characters that begin no token. Runs of them are cut to their first character (the rest
# blanked), which the parser reports: one report per run, not one lexer restart per character
# (10 MB of NUL bytes would be ten million).
_ILLEGAL_RUN = re.compile(r"""[^A-Za-z0-9\s+\-*/:=&.,;()\[\]{}^#<>|~'"]{2,}""")
MAX_SCAN_ERRORS = 20  # lexical errors reported at most (as the parser's MAX_ERRORS)


@record
class Cleaned:
    """The source with comments blanked, and the lexical errors found on the way."""

    text: str
    errors: list[Diagnostic] = field(default_factory=list)
    # The first error is that the input ended inside a comment, pragma or string:
    # more input could complete it (the REPL shows a continuation prompt).
    incomplete: bool = False


def position(text: str, offset: int) -> Pos:
    """The 1-based line and column of a character offset in text."""
    line = text.count("\n", 0, offset) + 1
    col = offset - text.rfind("\n", 0, offset)
    return Pos(line, col)


class LineIndex:
    """position() for many offsets of one text: the line starts found once, then a bisection
    per offset (position() counts the text before the offset each time)."""

    def __init__(self, text: str):
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def position(self, offset: int) -> Pos:
        line = bisect.bisect_right(self.starts, offset)
        return Pos(line, offset - self.starts[line - 1] + 1)


def blank_comments(source: str, cut_illegal: bool = False) -> Cleaned:
    """The source with comments and pragmas blanked; ``cut_illegal``: runs of characters that
    begin no token cut to their first (the parser's input; other readers keep them)."""
    cut = _cut_illegal_runs if cut_illegal else _unchanged
    pieces: list[str] = []
    result = Cleaned("")
    done = 0  # source[:done] is in pieces
    closing: dict[str, int] = {}  # quote -> where it occurs next (-1: nowhere), searched once each
    while (opener := _OPENERS.search(source, done)) is not None:
        start = opener.start()
        pieces.append(cut(source[done:start]))
        if opener.group() in "'\"":
            end = _string_end(source, start, closing)
            if end is None:
                end = _line_end(source, start)
                # (whether only blanks follow matters for the first error only: asked once)
                at_end = not result.errors and not source[end:].strip()
                _report(result, source, start, "unterminated string", at_end=at_end)
                pieces.append(_blank(source[start:end]))
            else:
                pieces.append(source[start:end])
        else:
            if opener.group() == "(*":
                end = _comment_end(source, start)
                unclosed = "unclosed comment"
            else:
                close = source.find("*>", start + 2)
                end = None if close < 0 else close + 2
                unclosed = "unclosed pragma '<*'"
            if end is None:
                _report(result, source, start, unclosed, at_end=True)
                end = len(source)
            pieces.append(_blank(source[start:end]))
        done = end
    pieces.append(cut(source[done:]))
    result.text = "".join(pieces)
    return result


def _unchanged(text: str) -> str:
    return text


def _cut_illegal_runs(text: str) -> str:
    return _ILLEGAL_RUN.sub(lambda m: m.group()[0] + _blank(m.group()[1:]), text)


def _string_end(source: str, quote_at: int, closing: dict[str, int]) -> int | None:
    """The offset after the closing quote, or None when the line ends first. ``closing``
    remembers where each quote character occurs next, so that no stretch of the source is
    searched twice (a line of many strings, or many quotes with no partner, stays linear)."""
    quote = source[quote_at]
    close = closing.get(quote, quote_at)
    if 0 <= close <= quote_at:
        close = source.find(quote, quote_at + 1)
        closing[quote] = close
    if close < 0 or source.find("\n", quote_at + 1, close) >= 0:
        return None
    return close + 1


def _line_end(source: str, offset: int) -> int:
    newline = source.find("\n", offset)
    return len(source) if newline < 0 else newline


def _comment_end(source: str, start: int) -> int | None:
    """The offset after the ``*)`` that closes the comment opened at start."""
    depth = 0
    for delimiter in _COMMENT_DELIMITERS.finditer(source, start):
        depth += 1 if delimiter.group() == "(*" else -1
        if depth == 0:
            return delimiter.end()
    return None


def _blank(text: str) -> str:
    return _NOT_NEWLINE.sub(" ", text)


def _report(result: Cleaned, source: str, offset: int, message: str, at_end: bool) -> None:
    if not result.errors:
        result.incomplete = at_end
    if len(result.errors) < MAX_SCAN_ERRORS:
        result.errors.append(Diagnostic(position(source, offset), message))
