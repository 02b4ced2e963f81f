"""A run's outputs besides its printed text: the trace file, the snapshot of the cell, the plot and
the replay drawn from the trace (docs/contract.md), and the backend's shutdown at the end.

Each output file is written whole or not at all (outfile.py); a plot or a replay asked for
without a trace is drawn from a temporary trace beside it, removed at the end.
"""

from __future__ import annotations

import errno
from dataclasses import dataclass

from april_lang.runtime import outfile
from april_lang.runtime.trace import RunInfo, Trace
from sim.backend import RobotBackend


@dataclass
class RunOutputs:
    backend: RobotBackend
    program: str  # its file name, for the plot's title and the replay
    period_ms: int
    seed: int
    plot_path: str | None
    snapshot_path: str | None
    replay_path: str | None
    owns_backend: bool  # close() shuts the backend down too
    trace: Trace | None = None
    plot_temp: str | None = None  # the temporary trace a plot or a replay is drawn from

    def trace_path(self, asked: str | None) -> str | None:
        """The trace file to write: the one asked for, else a temporary one when a plot or a
        replay is drawn from it (kept beside them), else none."""
        drawn = self.plot_path or self.replay_path
        if drawn and not asked:
            self.plot_temp = outfile.temporary_for(drawn, ".csv")
            return self.plot_temp
        return asked

    def close(self) -> None:
        """Flush and close the trace, draw the plot and the snapshot when asked, and shut the
        backend down when the run made it. Safe to call twice. The first output that could not
        be written is raised, as an OSError, after the others and the shutdown were done."""
        errors: list[OSError] = []
        try:
            self.write_outputs(errors)
        finally:  # whatever failed above: no temporary trace left behind, the backend shut down
            if self.plot_temp:
                outfile.discard(self.plot_temp)
                self.plot_temp = None
            if self.owns_backend:
                self.owns_backend = False
                self.backend.close()
        if errors:
            raise errors[0]

    def write_outputs(self, errors: list[OSError]) -> None:
        """The trace, the snapshot, the plot and the replay, each failure appended to errors."""
        trace = self.trace
        if trace is not None:
            try:
                trace.close()
            except OSError as e:
                errors.append(e)
        if self.snapshot_path:
            path, self.snapshot_path = self.snapshot_path, None
            write_output("snapshot", path, self.take_snapshot, errors)
        if self.plot_path and trace is not None and not errors:
            from april_lang.runtime.plot import plot_trace

            path, self.plot_path = self.plot_path, None
            info = self.run_info()
            write_output("plot", path, lambda temp: plot_trace(trace.path, temp, info), errors)
        if self.replay_path and trace is not None and not errors:
            from april_lang.runtime.replay import write_replay

            path, self.replay_path = self.replay_path, None
            info = self.run_info()
            make = lambda temp: write_replay(trace.path, temp, info)  # noqa: E731
            write_output("replay", path, make, errors, ".html")

    def take_snapshot(self, path: str) -> None:
        if self.backend.snapshot(path) is None:
            raise OSError(errno.ENOTSUP, "the robot backend takes no pictures")

    def run_info(self) -> RunInfo:
        """What the plot and the replay show beside the trace: the run's settings and the
        cell's geometry (when the backend can tell it)."""
        b = self.backend
        return RunInfo(
            self.program, self.period_ms, self.seed, b.scene(),
            b.objects(), b.equipped().tip, b.arm_model().dh, b.ir_frames(),
        )  # fmt: skip


def write_output(what: str, path: str, make, errors: list[OSError], suffix: str = ".png") -> None:
    """Write one output whole (outfile.write_whole), a failure appended to errors as an OSError
    that names it."""
    try:
        outfile.write_whole(path, make, suffix=suffix)
    except OSError as e:
        errors.append(OSError(e.errno, f"cannot write the {what} {path}: {e.strerror}"))
    except Exception as e:  # noqa: BLE001 -- a plot library's failure (a bad MPLBACKEND, ...)
        errors.append(OSError(0, f"cannot draw the {what} {path}: {type(e).__name__}: {e}"))
