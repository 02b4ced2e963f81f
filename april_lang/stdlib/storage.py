"""Storage: ALLOCATE and DEALLOCATE, which NEW and DISPOSE need imported (PIM).

The VM allocates the variable of NEW itself (a fresh zero-filled value) and DISPOSE
sets the pointer to NIL; these procedures exist so that programs can import them,
and can be called directly, where they count the bytes in use."""

from __future__ import annotations

from april_lang.stdlib.native import NativeContext, NativeModule

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from april_lang.stdlib.native import Ref

INTERFACE = """
DEFINITION MODULE Storage;
TYPE ADDRESS;
PROCEDURE ALLOCATE(VAR a: ADDRESS; size: CARDINAL);
PROCEDURE DEALLOCATE(VAR a: ADDRESS; size: CARDINAL);
PROCEDURE Available(size: CARDINAL): BOOLEAN;
END Storage.
"""

HEAP_LIMIT = 1 << 30


def ALLOCATE(ctx: NativeContext, a: Ref, size: int) -> None:
    st = ctx.state.setdefault("Storage", {"used": 0})
    st["used"] += size
    a.set([0] * 1)


def DEALLOCATE(ctx: NativeContext, a: Ref, size: int) -> None:
    st = ctx.state.setdefault("Storage", {"used": 0})
    st["used"] = max(0, st["used"] - size)
    a.set(None)


def Available(ctx: NativeContext, size: int) -> bool:
    st = ctx.state.setdefault("Storage", {"used": 0})
    return st["used"] + size <= HEAP_LIMIT


MODULE = NativeModule(
    name="Storage",
    interface=INTERFACE,
    procs={"ALLOCATE": ALLOCATE, "DEALLOCATE": DEALLOCATE, "Available": Available},
)
