"""Reading a program file: a regular file, of bounded size, UTF-8 (a leading byte-order mark
dropped). What `april run/check/disasm` and the REPL's :load read a program with.

Reading a device or a pipe (/dev/zero, a FIFO) would never end or exhaust memory, so only
regular files are read; a byte that is not UTF-8 is reported with its line and column.
"""

from __future__ import annotations

import os
import stat

from april_lang.record import record

MAX_SOURCE_BYTES = 64 * 1024 * 1024  # a program file's size limit
BOM = "\ufeff"


@record
class SourceError(Exception):
    """A file that cannot be read as a program; line and col (1-based) when a byte is at fault."""

    message: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        return self.message


def read_source_file(path: str) -> str:
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))  # a FIFO must not block
    except FileNotFoundError:
        raise SourceError("no such file") from None
    except OSError as e:
        raise SourceError(f"cannot read: {e.strerror}") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise SourceError("is a directory")
        if not stat.S_ISREG(info.st_mode):
            raise SourceError("is not a regular file")
        if info.st_size > MAX_SOURCE_BYTES:
            raise SourceError(f"is too large ({info.st_size} bytes; a program may have {MAX_SOURCE_BYTES})")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(MAX_SOURCE_BYTES + 1)
    except OSError as e:
        raise SourceError(f"cannot read: {e.strerror}") from None
    finally:
        os.close(fd)
    if len(data) > MAX_SOURCE_BYTES:
        raise SourceError(f"is too large (more than {MAX_SOURCE_BYTES} bytes)")
    return decode(data)


def decode(data: bytes) -> str:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        before = data[: e.start]
        line = before.count(b"\n") + 1
        col = e.start - (before.rfind(b"\n") + 1) + 1
        raise SourceError(
            f"the byte 0x{data[e.start]:02X} is not UTF-8 (save the file as UTF-8)", line, col
        ) from None
    return text[1:] if text.startswith(BOM) else text


PROGRAM_START = r"\s*(?:\(\*.*?\*\)\s*)*(?:IMPLEMENTATION\s+)?MODULE\b"


def looks_like_a_program(text: str) -> bool:
    """Does the text begin, after blanks and comments, as a program module does?"""
    import re  # (with enum: 3 ms of every start, for the REPL's :load only)

    return re.match(PROGRAM_START, text, re.S) is not None
