"""The trace CSV (docs/contract.md, The trace CSV): one row per control period of every motion.

Columns: t; x, y, z (mm), rx, ry, rz (deg) of the active compliance frame (else the
tool) in the world; fx..mz, the gravity-compensated wrench in that frame; d_RF..d_LE
and us in mm (empty when NoEcho, and empty when the period did not sample them:
IR and ultrasound are ray casts, sampled on proximity motions only unless the
trace is asked to sample them every period); motion; line; then the runtime's
additions: status (the motion's Status once it ended, else empty), q1..q6 (deg), and the
setpoint of the CompMove running: fx_d..mz_d (N, N·m, in the compliance frame) for a force
motion, d_RF_d..d_LE_d (mm) for a proximity motion, empty where Und or no CompMove runs;
controlled: the names of the setpoint components the motion's gain (or correction) matrix
acts on through its compliant axes, space-separated ("fz", "d_RF d_LF"; empty outside a
CompMove), so that a plot can tell a controlled axis from a setpoint that is only written
down; stop: on the row a safety stop ended a motion in, its message (commas made ';').

Rows are kept as their numbers and formatted in batches of ROWS_PER_WRITE, one format
operation and one write per batch (at 1 ms a row a period is 1,000 rows a second of the
run); ``flush`` writes what is kept, and the runtime calls it on every stop; ``close``
flushes and closes, errors included, so the file is complete up to the stop. ``copy_to``
starts writing the following rows to a second file as well (the REPL's ``:trace FILE``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np

from april_lang.runtime import outfile
from april_lang.runtime.values import IR_SENSORS, NO_ECHO, Distances, Force


@dataclass
class RunInfo:
    """What a plot or a replay shows beside the trace: the run's settings, and the cell as
    the backend describes it (sim.backend.Scene, SI units; None when it cannot)."""

    program: str = ""
    period_ms: int = 28
    seed: int = 0
    scene: Any = None
    objects: dict[str, np.ndarray] = field(default_factory=dict)  # 4×4 in the world, m
    tool_tip: np.ndarray = field(default_factory=lambda: np.eye(4))  # the held tool's tip on the flange, m


FORCE_SETPOINTS = ["fx_d", "fy_d", "fz_d", "mx_d", "my_d", "mz_d"]
DISTANCE_SETPOINTS = [f"d_{s}_d" for s in IR_SENSORS]

COLUMNS = (
    ["t", "x", "y", "z", "rx", "ry", "rz", "fx", "fy", "fz", "mx", "my", "mz"]
    + [f"d_{s}" for s in IR_SENSORS]
    + ["us", "motion", "line", "status"]
    + [f"q{i}" for i in range(1, 7)]
    + FORCE_SETPOINTS
    + DISTANCE_SETPOINTS
    + ["controlled", "stop"]
)


# One row: t, the pose, the wrench; the IR cells (one string), us, motion, line, status; q1..q6;
# the setpoint and controlled cells (one string), stop
_ROW = "%.4f," + "%.3f," * 6 + "%.3f,%.3f,%.3f,%.4f,%.4f,%.4f," + "%s," * 5 + "%.3f," * 6 + "%s,%s\n"
_STATUS, _STOP = 17, 25  # where the status and the stop go among a row's values
ROWS_PER_WRITE = 256


def _distance(d: float) -> str:
    return "" if d >= NO_ECHO else f"{d:.3f}"


def _setpoint_cells(setpoint: Any, controlled: np.ndarray | None) -> str:
    """The twelve setpoint cells (a FORCE fills the first six, DISTANCES the last six) and
    the controlled cell."""
    force = distances = [math.nan] * 6
    names: list[str] = []
    if isinstance(setpoint, Force):
        force, names = list(setpoint.values), FORCE_SETPOINTS
    elif isinstance(setpoint, Distances):
        distances, names = list(setpoint.values), DISTANCE_SETPOINTS
    cells = ",".join("" if math.isnan(v) else f"{v:.3f}" for v in force + distances)
    mask = controlled if controlled is not None else np.zeros(6, bool)
    chosen = " ".join(name[:-2] for name, on in zip(names, mask.tolist(), strict=False) if on)
    return f"{cells},{chosen}"


def controlled_components(matrix: np.ndarray, compliant: np.ndarray, setpoint: np.ndarray) -> np.ndarray:
    """Which setpoint components a CompMove controls: defined ones that some compliant row
    of its gain (or correction) matrix acts on."""
    acting = np.abs(matrix[np.asarray(compliant, bool)]).sum(axis=0) > 0.0
    return acting & ~np.isnan(setpoint)


class Trace:
    """The rows go to a temporary file beside the target (outfile.py), renamed onto it by close:
    ``path`` is the file being written until then, the target after. A write that fails (a
    full disk) stops the writing; close then raises it, and the target is left untouched."""

    def __init__(self, path: str):
        self.target = path
        self.path = outfile.temporary_for(path)
        self.error: OSError | None = None
        self.file: TextIO | None = open(self.path, "w", encoding="utf-8", newline="")
        self.file.write(",".join(COLUMNS) + "\n")
        self.copy: TextIO | None = None  # a second file the rows also go to (copy_to)
        self.pending: list | None = None  # the last row's values, whose status and stop may still be set
        self.batch: list = []  # the values of the rows before it, not yet written ...
        self.batched = 0  # ... so many rows
        self.setpoint: Force | Distances | None = None  # the runtime sets it while a CompMove runs
        self.controlled: np.ndarray | None = None  # and this (controlled_components), 6 booleans
        self._setpoint_of_cells: Force | Distances | None = None  # the setpoint _setpoint_cells shows
        self._controlled_of_cells: np.ndarray | None = None  # and the controlled mask
        self._setpoint_cells = _setpoint_cells(None, None)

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
        ir_cells = ",".join(_distance(d) for d in ir.tolist()) if ir is not None else ",,,,,"
        us_cell = "" if us is None else _distance(us)
        self._keep_pending()
        if self.setpoint is not self._setpoint_of_cells or self.controlled is not self._controlled_of_cells:
            # constant during a motion: made once
            self._setpoint_of_cells, self._controlled_of_cells = self.setpoint, self.controlled
            self._setpoint_cells = _setpoint_cells(self.setpoint, self.controlled)
        self.pending = [
            t, *pose, *wrench.tolist(), ir_cells, us_cell, motion, line, status, *q_deg.tolist(),
            self._setpoint_cells, "",
        ]  # fmt: skip

    def mark_status(self, status: str) -> None:
        """Set the status cell of the last row written (the period a motion ended in)."""
        if self.pending is not None:
            self.pending[_STATUS] = status

    def mark_stop(self, message: str) -> None:
        """Set the stop cell of the last row written: the safety stop's message."""
        if self.pending is not None:
            self.pending[_STOP] = message.replace(",", ";").replace("\n", " ")

    def _keep_pending(self) -> None:
        """The last row joins the batch (its cells are final now); a full batch is written."""
        if self.pending is not None:
            self.batch += self.pending
            self.batched += 1
            self.pending = None
            if self.batched >= ROWS_PER_WRITE:
                self._write_batch()

    def _write_batch(self) -> None:
        if self.batched and self.file is not None:
            text = (_ROW * self.batched) % tuple(self.batch)
            try:
                self.file.write(text)
            except OSError as e:
                self.failed(e)
            if self.copy is not None:
                self.copy.write(text)
        self.batch, self.batched = [], 0

    def _write_pending(self) -> None:
        """Write every row kept, the last one too (its cells cannot be set any more)."""
        self._keep_pending()
        self._write_batch()

    def failed(self, e: OSError) -> None:
        """A write failed: keep the error for close, write no more."""
        self.error = self.error or e
        if self.file is not None:
            try:
                self.file.close()
            except OSError:
                pass
            self.file = None

    def copy_to(self, path: str) -> None:
        """Write the rows from now on to path as well, after its own header row (OSError if it
        cannot be opened)."""
        copy = open(path, "w", encoding="utf-8", newline="")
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
            try:
                self.file.flush()
            except OSError as e:
                self.failed(e)
        if self.copy is not None:
            self.copy.flush()

    def close(self) -> None:
        """Write the last row, close, and put the trace in its target's place (OSError when a
        write failed: the target is then left as it was). Safe to call twice."""
        if self.file is not None:
            self.stop_copy()
            try:
                self.file.close()
            except OSError as e:
                self.error = self.error or e
            self.file = None
            if self.error is None:
                try:
                    outfile.publish(self.path, self.target)
                except OSError as e:
                    self.error = e
                else:
                    self.path = self.target
        if self.error is not None:
            outfile.discard(self.path)
            error, self.error = self.error, None
            self.path = self.target
            raise OSError(error.errno, f"cannot write the trace {self.target}: {error.strerror}")
