"""The program's settings: what the Robot library's setting procedures (Speed, Tool, ForceRef,
ProxDef, Gain, Correction, Tolerate, ForceLimit, DefObject) leave for the motions after them.

The Robot (robot.py) checks a setting and stores it here; the control periods (controller.py)
and the motions read it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from april_lang.runtime import frames
from april_lang.runtime.over_force import RATED_LIMIT
from april_lang.runtime.values import Correction, Gain

DEFAULT_SPEED = 50.0  # mm/s


@dataclass
class Settings:
    prox_ref_mm: np.ndarray  # ProxDef: the proximity sensors' frame, relative to the flange
    tool_mm: np.ndarray = field(default_factory=frames.null)  # Tool
    force_ref_mm: np.ndarray | None = None  # ForceRef; None: the sensor frame
    speed_mm_s: float = DEFAULT_SPEED  # Speed
    gain_k: Gain | None = None  # Gain; None: the default law's (force_loop.py)
    correction_c: Correction | None = None  # Correction; None: damping.default_correction
    tolerating: bool = False  # Tolerate
    limit: np.ndarray = field(default_factory=lambda: np.array(RATED_LIMIT))  # ForceLimit, N and N·m
    limit_list: list[float] = field(default_factory=lambda: list(RATED_LIMIT))  # limit as floats
    user_objects: dict[str, np.ndarray] = field(default_factory=dict)  # DefObject
