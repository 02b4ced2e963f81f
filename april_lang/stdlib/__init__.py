"""The library modules programs import, by name (NativeModules, see native.py).

Plain Modula-2: InOut, RealInOut, MathLib0, Storage (here). The robot library
(Frames, Robot, Sensors, World) lives in april_lang.runtime and is registered here
when that package provides it (april_lang.runtime.modules.MODULES)."""

from __future__ import annotations

from april_lang.stdlib.native import NativeModule

_registry: dict[str, NativeModule] | None = None


def registry() -> dict[str, NativeModule]:
    global _registry
    if _registry is None:
        from april_lang.stdlib import inout, mathlib0, realinout, storage

        mods = [inout.MODULE, realinout.MODULE, mathlib0.MODULE, storage.MODULE]
        try:
            from april_lang.runtime.modules import MODULES  # type: ignore[import-not-found]

            mods += list(MODULES)
        except ImportError:
            pass
        _registry = {m.name: m for m in mods}
    return _registry
