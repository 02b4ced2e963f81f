"""The live status line of `april run` on a terminal: one line on standard error, redrawn a few
times a second while the arm moves, saying what runs (motion, source line), how far the run is
(simulated time), how fast (simulated seconds per wall-clock second) and what the wrist feels.

    CompMove  line 11  t 12.30 s  1.8x real time  f 0.0 0.0 4.1 N

Only when standard error is a terminal (never into a pipe or a file) and never on standard
output. Any other output, to standard error or to standard output on the same terminal, first
clears the line (both streams are wrapped by a Cleared), so a message or the program's own
output never lands in the middle of it. APRIL_NO_STATUS=1 turns it off.

A thread of its own reads the Robot's plain attributes (the motion's name, the source line, the
last period's force, the backend's clock), which the control loop sets anyway: the control
loop does no work for the line.
"""

from __future__ import annotations

import _thread
import os
import time

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from collections.abc import Callable
    from typing import Any, TextIO

# threading is imported by start(), which cli.py calls when the run's robot is made: a run that
# moves no arm (or whose standard error is no terminal) does not pay its import (about 1.5 ms, with
# functools) and starts no thread.

REFRESH = 0.25  # s between redraws (4 Hz)
FIRST_AFTER = 0.5  # s a motion runs before the line first shows (short motions never flash it)
RATE_WINDOW = 1.0  # s of wall-clock time the real-time factor is measured over
CLEAR = "\r\x1b[K"  # to the start of the line, erase to its end


def wanted(err: TextIO) -> bool:
    """Whether standard error is a terminal that can show the line, and it is not turned off."""
    if os.environ.get("APRIL_NO_STATUS") or os.environ.get("TERM") == "dumb":
        return False
    try:
        return err.isatty()
    except (AttributeError, ValueError):
        return False


class StatusLine:
    """The line and the thread that redraws it; ``robot_of`` gives the run's Robot (None before
    its first use)."""

    def __init__(self, err: TextIO, robot_of: Callable[[], Any]):
        self.err = err  # the real standard error
        self.robot_of = robot_of
        self.lock = _thread.allocate_lock()  # (threading.Lock is this)
        self.shown = False
        # whether the terminal's cursor is at the start of a line: the line is drawn only there, so
        # that it never erases a line the program has begun (WriteString without WriteLn yet)
        self.at_line_start = True
        self.stopped = False
        self.wake: Any = None  # a threading.Event, set by stop(): the redrawing thread's sleep
        self.thread: Any = None
        self.moving_since: float | None = None  # wall-clock time the current motion was first seen
        self.clock: list[tuple[float, float]] = []  # (wall, simulated) samples of the last RATE_WINDOW

    def start(self) -> None:
        import threading

        if self.thread is not None or self.stopped:
            return
        self.wake = threading.Event()
        self.thread = threading.Thread(target=self.run, name="april-status", daemon=True)
        self.thread.start()

    def stop(self) -> None:
        """No more redraws; the line cleared. Safe to call twice, and without a start."""
        self.stopped = True
        if self.wake is not None:
            self.wake.set()
        thread = self.thread
        if thread is not None and thread.ident != _thread.get_ident():
            thread.join()
        self.thread = None
        with self.lock:
            self.clear_locked()

    def run(self) -> None:
        while not self.stopped and not self.wake.wait(REFRESH):
            self.refresh(time.monotonic())

    def refresh(self, now: float) -> None:
        """Draw the line for now, or clear it when there is nothing to show."""
        try:
            text = self.describe(now)
        except Exception:  # noqa: BLE001 -- a line that cannot be made is not shown
            text = None
        with self.lock:
            if self.stopped:
                return
            if text is None or not self.at_line_start:
                self.clear_locked()
            else:
                self.draw_locked(text)

    def describe(self, now: float) -> str | None:
        """The line for now, or None when nothing is moving (or not for long yet)."""
        robot = self.robot_of()
        motion = getattr(robot, "motion", None) if robot is not None else None
        if motion is None or motion.name == "Idle":
            self.moving_since = None
            return None
        if self.moving_since is None:
            self.moving_since = now
        sim_t = float(robot.backend.time())
        self.clock = [(w, s) for w, s in self.clock if now - w <= RATE_WINDOW] + [(now, sim_t)]
        if now - self.moving_since < FIRST_AFTER:
            return None
        parts = [f"{motion.name}", f"line {robot.source_line}", f"t {sim_t:.2f} s"]
        (w0, s0), (w1, s1) = self.clock[0], self.clock[-1]
        if w1 - w0 > 0.1:
            parts.append(f"{(s1 - s0) / (w1 - w0):.2g}x real time")
        force = robot.prev_force
        if force is not None:
            parts.append("f " + " ".join(tenths(v) for v in force[:3]) + " N")
        return "  ".join(parts)

    def draw_locked(self, text: str) -> None:
        try:
            width = os.get_terminal_size(self.err.fileno()).columns
        except (AttributeError, ValueError, OSError):
            width = 0
        if not width:  # a terminal that tells no size (shutil, with its compressors, only then)
            import shutil

            width = shutil.get_terminal_size((80, 24)).columns
        try:
            self.err.write(CLEAR + text[: max(10, width - 1)])
            self.err.flush()
            self.shown = True
        except (OSError, ValueError):
            self.stopped = True

    def clear_locked(self) -> None:
        if not self.shown:
            return
        self.shown = False
        try:
            self.err.write(CLEAR)
            self.err.flush()
        except (OSError, ValueError):
            pass

    def before_output(self) -> None:
        """Called (with the lock) before anything else is written to the terminal."""
        self.clear_locked()


def tenths(v: float) -> str:
    """v with one decimal, without a '-0.0' for what rounds to zero."""
    r = round(v, 1)
    return f"{(r if r != 0 else 0.0):.1f}"


class Cleared:
    """A text stream that clears the status line before each write to it (standard error, and
    standard output when it is the same terminal)."""

    def __init__(self, stream: TextIO, line: StatusLine):
        self.stream = stream
        self.line = line

    def write(self, text: str) -> int:
        if not text:
            return 0
        with self.line.lock:
            self.line.before_output()
            written = self.stream.write(text)
            self.line.at_line_start = text.endswith("\n")
            return written

    def flush(self) -> None:
        self.stream.flush()

    def __getattr__(self, name: str) -> Any:  # fileno, isatty, encoding, ...: the stream's own
        return getattr(self.stream, name)
