"""The cyclic garbage collector paused while the front end builds a program's tree and code.

The parser, checker and compiler allocate millions of objects that live on (the AST, symbols,
types, instructions) and make almost no cyclic garbage, which reference counting cannot free:
the collector's passes over the young objects find next to nothing and cost a large program's
front end about half its time (bench/frontend.py). Paused, it runs again afterwards as usual.

    @collector_paused
    def check_module(...): ...
"""

from __future__ import annotations

import functools
import gc
from collections.abc import Callable

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import ParamSpec, TypeVar

    P = ParamSpec("P")
    R = TypeVar("R")


def collector_paused(function: Callable[P, R]) -> Callable[P, R]:
    """function, run with the collector paused (a nested call leaves it paused)."""

    @functools.wraps(function)
    def paused(*args: P.args, **kwargs: P.kwargs) -> R:
        if not gc.isenabled():
            return function(*args, **kwargs)
        gc.disable()
        try:
            return function(*args, **kwargs)
        finally:
            gc.enable()

    return paused
