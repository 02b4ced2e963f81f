"""The cyclic garbage collector paused while the front end builds a program's tree and code.

The parser, checker and compiler make millions of objects that live until the front end is
done (the AST, symbols, types, instructions): the collector's passes over them while they are
made find nothing to free and cost a large program's front end about half its time
(bench/frontend.py). Paused over the whole front end (driver.compile_source; each phase pauses
it too, for callers of one phase), it runs again afterwards: its first pass then frees the
tree and symbols in one go (they refer to each other, so reference counting alone cannot).

    @collector_paused
    def check_module(...): ...
"""

from __future__ import annotations

import gc

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from collections.abc import Callable  # (collections costs a start about 1.3 ms)
    from typing import ParamSpec, TypeVar

    P = ParamSpec("P")
    R = TypeVar("R")


def collector_paused(function: Callable[P, R]) -> Callable[P, R]:
    """function, run with the collector paused (a nested call leaves it paused)."""

    def paused(*args: P.args, **kwargs: P.kwargs) -> R:
        if not gc.isenabled():
            return function(*args, **kwargs)
        gc.disable()
        try:
            return function(*args, **kwargs)
        finally:
            gc.enable()

    # functools.wraps, without importing functools (the driver imports this at every start)
    paused.__name__, paused.__qualname__ = function.__name__, function.__qualname__
    paused.__doc__, paused.__wrapped__ = function.__doc__, function  # type: ignore[attr-defined]
    return paused
