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
down; stop: on the row a safety stop ended a motion in, its message (commas made ';'); note:
on a row where a part of the default law began or ended changing the motion (the corner
preview holding the speed down, and letting it go), what it did (Trace.note). In a
real-time run (a backend whose link_health() is not None) two more: late_ms, lost, the link's
health as the row's period ended (LINK_COLUMNS, docs/realtime.md); a run in simulated time has
neither, its rows the same bytes as before they existed.

Rows are kept as their numbers (trace_rows.py: a CompMove's period row as the readings it is
made of) and written ROWS_PER_WRITE at a time, one format operation and one write per batch
(at 1 ms a row a period is 1,000 rows a second of the run). After HANDOVER_ROWS rows the
writing goes to a writer process of its own (trace_writer.py), which makes the rows' numbers
and text on the machine's other core. ``flush`` writes what is kept, and the runtime calls it
on every stop; ``close`` flushes and closes, errors included, so the file is complete up to
the stop. ``copy_to`` starts writing the following rows to a second file as well (the REPL's
``:trace FILE``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from april_lang.runtime import outfile
from april_lang.runtime.trace_rows import (
    DISTANCE_SETPOINTS,
    FORCE_SETPOINTS,
    LINK_COLUMNS,
    Cells,
    PeriodRow,
    RowBlock,
    setpoint_cells,
)
from april_lang.runtime.trace_writer import FileWriter, WriterProcess
from april_lang.runtime.values import IR_SENSORS, Distances, Force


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
    arm_dh: np.ndarray | None = None  # the arm model's standard-DH rows (d, a, alpha), m and rad
    ir_frames: dict[str, np.ndarray] = field(default_factory=dict)  # the IR sensors' on the flange, m


COLUMNS = (
    ["t", "x", "y", "z", "rx", "ry", "rz", "fx", "fy", "fz", "mx", "my", "mz"]
    + [f"d_{s}" for s in IR_SENSORS]
    + ["us", "motion", "line", "status"]
    + [f"q{i}" for i in range(1, 7)]
    + FORCE_SETPOINTS
    + DISTANCE_SETPOINTS
    + ["controlled", "stop", "note"]
)
HEADER = ",".join(COLUMNS) + "\n"
LINK_HEADER = ",".join(COLUMNS + LINK_COLUMNS) + "\n"  # a real-time run's
ROWS_PER_WRITE = 256
HANDOVER_ROWS = 2 * ROWS_PER_WRITE  # rows written in this process before the writer process takes over


def controlled_components(matrix: np.ndarray, compliant: np.ndarray, setpoint: np.ndarray) -> np.ndarray:
    """Which setpoint components a CompMove controls: defined ones that some compliant row
    of its gain (or correction) matrix acts on."""
    acting = np.abs(matrix[np.asarray(compliant, bool)]).sum(axis=0) > 0.0
    return acting & ~np.isnan(setpoint)


class Trace:
    """The rows go to a temporary file beside the target (outfile.py), renamed onto it by close:
    ``path`` is the file being written until then, the target after. A write that fails (a
    full disk) stops the writing; close then raises it, and the target is left untouched.
    writer_process=False keeps the writing in this process. ``link``: a real-time backend's
    link_health, read for each row's link columns (None: no link columns); a real-time run's
    writer process is started with the trace, before anything moves, and waited for: started
    mid-motion (after HANDOVER_ROWS) its start-up, a Python process importing numpy, takes
    a core for some 0.2 s, which made the periods of a 4 ms run on a 2-core machine late."""

    def __init__(self, path: str, writer_process: bool = True, link: Callable[[], Any] | None = None):
        self.target = path
        self.link = link
        self.header = HEADER if link is None else LINK_HEADER
        self.path = outfile.temporary_for(path)
        self.error: OSError | None = None
        self.writer: FileWriter | WriterProcess | None = FileWriter(self.path)
        self.writer.write(self.header)
        self.hand_over_at: float = HANDOVER_ROWS if writer_process else math.inf
        self.first = 0  # the number of the first row kept (rows are numbered from the run's first)
        # the rows kept: a batch and the last row, whose status and stop may still be set; a row
        # is kept once its cells are in block.cells (the last step: a Ctrl-C may come at any point)
        self.block = RowBlock(ROWS_PER_WRITE + 1, link=link is not None)
        self.setpoint: Force | Distances | None = None  # the runtime sets it while a CompMove runs
        self.controlled: np.ndarray | None = None  # and this (controlled_components), 6 booleans
        self._setpoint_of_cells: Force | Distances | None = None  # the setpoint _cells shows
        self._controlled_of_cells: np.ndarray | None = None  # and the controlled mask
        self._cells = Cells(None, "", 0, "", setpoint_cells(None, None), "", False, False)  # the last row's
        self._note = ""  # for the next row put (note)
        if writer_process and link is not None:
            self._hand_over()
            if self.writer is not None:
                self.writer.flush()  # (its answer: the process has started and opened the file)

    def row(
        self,
        t: float,
        pose: tuple[float, ...],
        wrench: np.ndarray,
        ir: np.ndarray | None,
        us: float | None,
        motion: str,
        line: int | str,  # FILE:LINE in a user module
        status: str,
        q_deg: np.ndarray,
    ) -> None:
        """A row whose numbers are made: the pose (mm, deg), the wrench, the joints (deg)."""
        if self.writer is None:
            return
        i = self._room()
        block = self.block
        block.t[i] = t
        made = block.made[i]
        made[:6], made[6:12], made[12:] = pose, wrench, q_deg
        if self.link is not None:
            self._link_cells(i)
        self._put_cells(i, None, motion, line, status, ir, us)

    def period_row(
        self,
        t: float,
        flange_m: np.ndarray,
        raw: np.ndarray,
        q: np.ndarray,
        ir: np.ndarray | None,
        us: float | None,
        motion: str,
        line: int | str,
        maker: PeriodRow,
    ) -> None:
        """A CompMove's period row, kept as its readings (the flange in m, the raw reading, the
        joints in rad): maker makes its numbers where it is written."""
        if self.writer is None:
            return
        i = self._room()
        block = self.block
        block.t[i], block.flange[i], block.raw[i], block.q[i] = t, flange_m, raw, q
        if self.link is not None:
            self._link_cells(i)
        c = self._cells
        if c.maker is maker and c.line == line and c.motion == motion and ir is None is us:
            same = not (c.has_ir or c.has_us) and self.setpoint is self._setpoint_of_cells
            if same and self.controlled is self._controlled_of_cells and not self._note:
                block.cells.append(c)  # a period like the one before: nearly every one
                return
        self._put_cells(i, maker, motion, line, "", ir, us)

    def _link_cells(self, i: int) -> None:
        """Row i's link columns: the backend's health as the row's period ended (sim.backend
        LinkHealth; late in ms)."""
        assert self.link is not None
        health = self.link()
        if health is not None:
            self.block.late[i] = health.late * 1000.0
            self.block.lost[i] = health.lost

    def _room(self) -> int:
        """The index of the next row: a full block's batch written first."""
        i = len(self.block.cells)
        if i > ROWS_PER_WRITE:
            self._write(ROWS_PER_WRITE)
            i = len(self.block.cells)
        return i

    def _put_cells(
        self,
        i: int,
        maker: PeriodRow | None,
        motion: str,
        line: int | str,
        status: str,
        ir: Any,
        us: float | None,
    ) -> None:
        if ir is not None:
            self.block.ir[i] = ir
        if us is not None:
            self.block.us[i] = us
        c = self._cells
        moved_on = (
            self.setpoint is not self._setpoint_of_cells or self.controlled is not self._controlled_of_cells
        )
        if (
            moved_on
            or c.maker is not maker
            or c.line != line
            or c.motion != motion
            or c.status != status
            or c.has_ir != (ir is not None)
            or c.has_us != (us is not None)
        ):  # the same for the rows of a motion: one Cells for them all
            setpoint = c.setpoint
            if moved_on:  # constant during a motion: made once
                self._setpoint_of_cells, self._controlled_of_cells = self.setpoint, self.controlled
                setpoint = setpoint_cells(self.setpoint, self.controlled)
            c = self._cells = Cells(maker, motion, line, status, setpoint, "", ir is not None, us is not None)
        if self._note:  # (a row of its own: the motion's other rows keep sharing c)
            c, self._note = c._replace(note=self._note), ""
        self.block.cells.append(c)

    def note(self, message: str) -> None:
        """Put message in the note cell of the next row: what a part of the default law began
        or ended doing to the motion (commas made ';'); a second note before it is appended."""
        message = message.replace(",", ";").replace("\n", " ")
        self._note = f"{self._note}; {message}" if self._note else message

    def mark_status(self, status: str) -> None:
        """Set the status cell of the last row written (the period a motion ended in)."""
        cells = self.block.cells
        if cells:
            cells[-1] = cells[-1]._replace(status=status)

    def mark_stop(self, message: str) -> None:
        """Set the stop cell of the last row written: the safety stop's message."""
        cells = self.block.cells
        if cells:
            cells[-1] = cells[-1]._replace(stop=message.replace(",", ";").replace("\n", " "))

    def _write(self, count: int) -> None:
        """Write the first count rows kept; the rest (the last row, if any) moves to the front.
        A Ctrl-C may come at any point (its handler raises): until the rows are taken off, in
        one step, a batch sent may be sent again, which the writer writes once (FileWriter)."""
        block = self.block
        kept = len(block.cells)
        if count and self.writer is not None:
            self.writer.rows(self.first, block.batch(0, count))
        if kept > count:
            arrays = (block.t, block.made, block.flange, block.raw, block.q, block.ir, block.us)
            for a in (*arrays, block.late, block.lost):
                a[: kept - count] = a[count:kept]
        # one step for a signal's handler: no call between the two stores
        self.first, block.cells = self.first + count, block.cells[count:]
        if self.first >= self.hand_over_at:
            self._hand_over()

    def _write_pending(self) -> None:
        """Write every row kept, the last one too (its cells cannot be set any more)."""
        self._write(len(self.block.cells))

    def _hand_over(self) -> None:
        """The writer process takes the writing over, appending to the files as they are (when
        it cannot be started, or the writing failed, this process goes on). This one's files
        are closed once the rows go there: a Ctrl-C before that leaves the writing here."""
        self.hand_over_at = math.inf
        local = self.writer
        if not isinstance(local, FileWriter) or local.error is not None:
            return
        local.flush()
        if local.error is not None:
            return
        try:
            process = WriterProcess(self.path, local.copy_path, self.first, self.target)
        except OSError:
            return
        self.writer = process
        local.close()

    def copy_to(self, path: str) -> None:
        """Write the rows from now on to path as well, after its own header row (OSError if it
        cannot be opened)."""
        self._write_pending()
        if self.writer is not None:
            self.writer.copy_to(path, self.header)

    def stop_copy(self) -> None:
        self._write_pending()
        if self.writer is not None:
            self.writer.stop_copy()

    def flush(self) -> None:
        self._write_pending()
        if self.writer is not None:
            self.writer.flush()

    def close(self) -> None:
        """Write the last row, close, and put the trace in its target's place (OSError when a
        write failed: the target is then left as it was). Safe to call twice."""
        copy_error: OSError | None = None
        if self.writer is not None:
            self._write_pending()
            writer, self.writer = self.writer, None
            try:
                writer.close()
            except OSError as e:  # the copy's: after the trace is put in place
                copy_error = e
            self.error = self.error or writer.error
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
        if copy_error is not None:
            raise copy_error
