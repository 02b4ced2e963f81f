"""The trace's rows kept as numbers, and their text (trace.py keeps them, trace_writer.py writes them).

A row is kept in arrays made once (RowBlock), as one of two kinds:

* a period row of a CompMove: the loop's own readings (the flange pose in m, the raw wrench
  reading, the joints in rad) with the PeriodRow that makes the row's pose, wrench and joint
  angles of them: the very code that ran per period (Controller.period_row_writer), run later, where the
  rows are written (in the trace's writer process when there is one);
* a made row: its pose, wrench and joint angles already worked out (Controller.write_row).

Either way its IR distances and ultrasound reading when sampled, and its cells that are not
numbers (Cells: motion, line, status, the setpoint cells, stop, note). format_batch makes the text of
a batch of rows with one format operation; the numbers and the text are those of a row made
and formatted on its own (tests/test_trace_writer.py holds them to it).
"""

from __future__ import annotations

import copy
import itertools
import math
from typing import Any, NamedTuple

import numpy as np

from april_lang.runtime import frames
from april_lang.runtime.values import IR_SENSORS, NO_ECHO, Distances, Force

FORCE_SETPOINTS = ["fx_d", "fy_d", "fz_d", "mx_d", "my_d", "mz_d"]
DISTANCE_SETPOINTS = [f"d_{s}_d" for s in IR_SENSORS]

# One row: t, the pose, the wrench; the IR cells (one string), us, motion, line, status; q1..q6;
# the setpoint and controlled cells (one string), stop, note
ROW_FORMAT = "%.4f," + "%.3f," * 6 + "%.3f,%.3f,%.3f,%.4f,%.4f,%.4f," + "%s," * 5 + "%.3f," * 6 + "%s,%s,%s\n"
# ... and in a real-time run the link columns after them: late_ms, lost (docs/realtime.md)
LINK_COLUMNS = ["late_ms", "lost"]
LINK_ROW_FORMAT = ROW_FORMAT[:-1] + ",%.3f,%d\n"
NOT_SAMPLED = ",,,,,"  # the six IR cells of a row whose period did not sample them
_KEYS = itertools.count()


class PeriodRow:
    """How a CompMove's period row is made of its readings: the motion's trace frame and wrench
    map and the force reader as they were when the motion ran (copies: a later tare or tool
    does not reach rows kept before it; picklable, without the reader's backend)."""

    def __init__(self, motion: Any, reader: Any):
        self.key = next(_KEYS)  # how a writer process knows it once it was sent
        self.frame = motion.frame.copy()
        self.cms = motion.cms.copy()
        self.reader = copy.copy(reader)
        self.reader.backend = None
        self.reader.bias = reader.bias.copy()

    def numbers(self, flange_m: np.ndarray, raw: np.ndarray, q: np.ndarray) -> tuple[tuple, list, list]:
        """(pose, wrench, joints in degrees) of the row, as Controller.write_row makes them."""
        flange = flange_m.copy()
        flange[:3, 3] /= frames.MM
        wrench = self.cms @ self.reader.compensated(raw, flange_m)
        pose = frames.decompose(flange @ self.frame)
        return pose, wrench.tolist(), np.degrees(q).tolist()


class Cells(NamedTuple):
    """A row's cells that are not numbers, and how its numbers are to be read."""

    maker: PeriodRow | None  # a period row's maker; None: a made row
    motion: str
    line: int | str  # FILE:LINE in a user module
    status: str
    setpoint: str  # the twelve setpoint cells and the controlled cell, one string
    stop: str
    has_ir: bool  # the period sampled the IR sensors ...
    has_us: bool  # ... and the ultrasound
    note: str = ""  # what the default law did to the motion on this row (Trace.note)


class RowBlock:
    """Room for `size` rows' numbers, made once; rows are put in by index. ``link``: the rows
    have the link columns (a real-time run): late (ms) and lost per row."""

    def __init__(self, size: int, link: bool = False):
        self.t = np.zeros(size)
        self.made = np.zeros((size, 18))  # a made row: the pose, the wrench, the joints (deg)
        self.flange = np.zeros((size, 4, 4))  # a period row: the flange (m), the raw reading, joints (rad)
        self.raw = np.zeros((size, 6))
        self.q = np.zeros((size, 6))
        self.ir = np.zeros((size, 6))  # mm, when sampled
        self.us = np.zeros(size)
        self.link = link
        self.late = np.zeros(size)  # ms, when link
        self.lost = np.zeros(size, dtype=np.int64)  # when link
        self.cells: list[Cells] = []  # one per row put in

    def batch(self, start: int, stop: int) -> tuple:
        """Rows start..stop-1 as format_batch reads them: views of the arrays (None for one no
        row of them uses; read before a row is put in again; the link columns' (late, lost)
        None without them) and their cells in runs, (count, Cells) for consecutive rows of the
        same Cells."""
        runs: list[list] = []
        last = None
        for c in self.cells[start:stop]:
            if c is last:
                runs[-1][0] += 1
            else:
                runs.append([1, c])
                last = c
        part = slice(start, stop)
        made = any(c.maker is None for _, c in runs)
        period = not made or any(c.maker is not None for _, c in runs)
        ir, us = any(c.has_ir for _, c in runs), any(c.has_us for _, c in runs)
        return (
            self.t[part],
            self.made[part] if made else None,
            (self.flange[part], self.raw[part], self.q[part]) if period else None,
            self.ir[part] if ir else None,
            self.us[part] if us else None,
            (self.late[part], self.lost[part]) if self.link else None,
            [(count, c) for count, c in runs],
        )


def format_batch(batch: tuple, skip: int = 0) -> str:
    """The text of a batch of rows (RowBlock.batch) but its first skip, one format operation."""
    t, made, readings, ir, us, link, runs = batch
    times = t.tolist()
    made_rows: Any = made.tolist() if made is not None else None  # (None: no row of them reads it)
    flange, raw, q = readings if readings is not None else (made, made, made)  # (not read then)
    irs: Any = ir.tolist() if ir is not None else None
    uss: Any = us.tolist() if us is not None else None
    lates: Any = link[0].tolist() if link is not None else None
    losts: Any = link[1].tolist() if link is not None else None
    values: list = []
    start = 0
    for count, c in runs:
        for i in range(max(start, skip), start + count):
            if c.maker is None:
                numbers = made_rows[i]
                pose, wrench, q_deg = numbers[:6], numbers[6:12], numbers[12:]
            else:  # arrays of their own, as the readings came
                pose, wrench, q_deg = c.maker.numbers(flange[i].copy(), raw[i].copy(), q[i].copy())
            ir_cells = ",".join(_distance(d) for d in irs[i]) if c.has_ir else NOT_SAMPLED
            us_cell = _distance(uss[i]) if c.has_us else ""
            values += [times[i], *pose, *wrench, ir_cells, us_cell, c.motion, c.line, c.status, *q_deg]
            values += [c.setpoint, c.stop, c.note]
            if link is not None:
                values += [lates[i], losts[i]]
        start += count
    return ((ROW_FORMAT if link is None else LINK_ROW_FORMAT) * (len(times) - skip)) % tuple(values)


def _distance(d: float) -> str:
    return "" if d >= NO_ECHO else f"{d:.3f}"


def setpoint_cells(setpoint: Any, controlled: np.ndarray | None) -> str:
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
