"""A module imported at the first use of one of its names.

The robot library's modules (robot.py, frames.py, sensors.py, args.py) name numpy and the runtime's
values and frames at their top as ``np = LazyModule("numpy")``: the checker reads only their
interfaces and constants, so `april check` of a robot program (and the compile of one) never imports
numpy (about 100 ms), and a run imports it at the first procedure that computes with it.
"""

from __future__ import annotations

import importlib

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any


class LazyModule:
    def __init__(self, name: str):
        self.lazy_name = name

    def __getattr__(self, attr: str) -> Any:
        value = getattr(importlib.import_module(self.lazy_name), attr)
        setattr(self, attr, value)  # the next use finds it here, as on the module itself
        return value

    def __repr__(self) -> str:
        return f"LazyModule({self.lazy_name!r})"
