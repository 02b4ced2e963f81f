"""The trace CSV of SPEC §5: one row per control period of every motion.

Columns: t; x, y, z (mm), rx, ry, rz (deg) of the active compliance frame (else the
tool) in the world; fx..mz, the gravity-compensated wrench in that frame; d_RF..d_LE
and us in mm (empty when NoEcho, and empty when the period did not sample them:
IR and ultrasound are ray casts, sampled on proximity motions only unless the
trace is asked to sample them every period); motion; line; then the runtime's
additions: status (the motion's Status once it ended, else empty), q1..q6 (deg), and the
setpoint of the CompMove running: fx_d..mz_d (N, N·m, in the compliance frame) for a force
motion, d_RF_d..d_LE_d (mm) for a proximity motion, empty where Und or no CompMove runs.

Rows are written as they come; ``close`` flushes and closes, and the runtime calls it
on every stop, errors included, so the file is complete up to the stop. ``copy_to`` starts
writing the following rows to a second file as well (the REPL's ``:trace FILE``).
"""

from __future__ import annotations

import math
from typing import Any, TextIO

import numpy as np

from april_lang.runtime.values import IR_SENSORS, NO_ECHO, Distances, Force

FORCE_SETPOINTS = ["fx_d", "fy_d", "fz_d", "mx_d", "my_d", "mz_d"]
DISTANCE_SETPOINTS = [f"d_{s}_d" for s in IR_SENSORS]

COLUMNS = (
    ["t", "x", "y", "z", "rx", "ry", "rz", "fx", "fy", "fz", "mx", "my", "mz"]
    + [f"d_{s}" for s in IR_SENSORS]
    + ["us", "motion", "line", "status"]
    + [f"q{i}" for i in range(1, 7)]
    + FORCE_SETPOINTS
    + DISTANCE_SETPOINTS
)


def _distance(d: float) -> str:
    return "" if d >= NO_ECHO else f"{d:.3f}"


def _setpoint_cells(setpoint: Any) -> str:
    """The twelve setpoint cells: a FORCE fills the first six, DISTANCES the last six."""
    force = distances = [math.nan] * 6
    if isinstance(setpoint, Force):
        force = list(setpoint.values)
    elif isinstance(setpoint, Distances):
        distances = list(setpoint.values)
    return ",".join("" if math.isnan(v) else f"{v:.3f}" for v in force + distances)


class Trace:
    def __init__(self, path: str):
        self.path = path
        self.file: TextIO | None = open(path, "w", encoding="ascii", newline="")
        self.file.write(",".join(COLUMNS) + "\n")
        self.copy: TextIO | None = None  # a second file the rows also go to (copy_to)
        self.pending: tuple[str, str, str] | None = None  # the last row, whose status may still be set
        self.setpoint: Force | Distances | None = None  # the runtime sets it while a CompMove runs

    def row(
        self,
        t: float,
        pose: tuple[float, ...],
        wrench: np.ndarray,
        ir: np.ndarray | None,
        us: float | None,
        motion: str,
        line: int,
        status: str,
        q_deg: np.ndarray,
    ) -> None:
        if self.file is None:
            return
        ir_cells = ",".join(_distance(d) for d in ir) if ir is not None else ",,,,,"
        us_cell = "" if us is None else _distance(us)
        self._write_pending()
        head = (
            f"{t:.4f},{pose[0]:.3f},{pose[1]:.3f},{pose[2]:.3f},{pose[3]:.3f},{pose[4]:.3f},{pose[5]:.3f},"
            f"{wrench[0]:.3f},{wrench[1]:.3f},{wrench[2]:.3f},{wrench[3]:.4f},{wrench[4]:.4f},{wrench[5]:.4f},"
            f"{ir_cells},{us_cell},{motion},{line},"
        )
        tail = (
            f",{q_deg[0]:.3f},{q_deg[1]:.3f},{q_deg[2]:.3f},{q_deg[3]:.3f},{q_deg[4]:.3f},{q_deg[5]:.3f},"
            f"{_setpoint_cells(self.setpoint)}\n"
        )
        self.pending = (head, status, tail)

    def mark_status(self, status: str) -> None:
        """Set the status cell of the last row written (the period a motion ended in)."""
        if self.pending is not None:
            self.pending = (self.pending[0], status, self.pending[2])

    def _write_pending(self) -> None:
        if self.pending is not None and self.file is not None:
            text = "".join(self.pending)
            self.file.write(text)
            if self.copy is not None:
                self.copy.write(text)
            self.pending = None

    def copy_to(self, path: str) -> None:
        """Write the rows from now on to path as well, after its own header row (OSError if it
        cannot be opened)."""
        copy = open(path, "w", encoding="ascii", newline="")
        self.stop_copy()
        copy.write(",".join(COLUMNS) + "\n")
        self.copy = copy

    def stop_copy(self) -> None:
        self._write_pending()
        if self.copy is not None:
            self.copy.close()
            self.copy = None

    def flush(self) -> None:
        self._write_pending()
        if self.file is not None:
            self.file.flush()
        if self.copy is not None:
            self.copy.flush()

    def close(self) -> None:
        if self.file is not None:
            self.stop_copy()
            self.file.close()
            self.file = None
