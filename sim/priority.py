"""Real-time scheduling for a thread that keeps a control period (docs/realtime.md).

On a busy machine a process that sleeps until its deadline gets its core back late: on the
2-core machine of this work, at load 2 to 8, a 4 ms wait overshot by 3 ms at p99 and by 7 to
10 ms at most under the normal scheduler, and by 0.08 ms at p99 and 0.4 ms at most under
SCHED_FIFO. A controller's sensor side runs as a real-time thread for that reason (ros2_control's
controller manager, for one, asks for SCHED_FIFO and warns when it cannot have it).

``RealtimePriority(priority).acquire()`` asks Linux for SCHED_FIFO at `priority` for the calling
thread, when the process may have it (root, CAP_SYS_NICE, or an RLIMIT_RTPRIO that allows it),
with SCHED_RESET_ON_FORK (a process it starts, the trace's writer, is scheduled as others are).
A real-time thread that never blocks would keep its core from every other process, so a
runaway is guarded: a watchdog thread, real-time one priority higher and asleep but every
WINDOW s, puts the thread back to the normal scheduler when it used more than BUSY of the
window's CPU time (a control loop waits every period; the program's own computing between
two motions, or a plot drawn at the end, does not). ``acquire`` again (the next motion) asks
once more. (RLIMIT_RTTIME's SIGXCPU would need a handler in the main thread, and the program
runs in a thread of its own: april_lang/vm.)

Elsewhere it does nothing and says why (``state``): another system, no permission, or
APRIL_RT_PRIORITY=0 in the environment. What a run prints never depends on it; only its
timing does.
"""

from __future__ import annotations

import gc
import os
import threading
import time

WINDOW = 0.1  # s between two looks of the watchdog
BUSY = 0.8  # of the window's CPU time, a thread that used more is a runaway
OFF_VARIABLE = "APRIL_RT_PRIORITY"  # "0": never ask


class RealtimePriority:
    """SCHED_FIFO at `priority` (1..98) for the thread that calls acquire, while it waits often."""

    def __init__(self, priority: int) -> None:
        self.priority = priority
        self.thread: int | None = None  # the native id of the thread made real-time
        self.state = "normal scheduling (not asked)"
        self.demoted = 0  # times the watchdog put the thread back
        self._watchdog: threading.Thread | None = None
        self._stop = threading.Event()

    def acquire(self) -> bool:
        """The calling thread real-time (True), or left as it is (False, `state` says why)."""
        if self.thread is not None:
            return True
        why = _refusal()
        if why is not None:
            self.state = f"normal scheduling ({why})"
            return False
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO | os.SCHED_RESET_ON_FORK, os.sched_param(self.priority))
        except OSError as e:
            self.state = f"normal scheduling (SCHED_FIFO refused: {e.strerror or e})"
            return False
        self.thread = threading.get_native_id()
        self.state = f"SCHED_FIFO {self.priority}"
        self._start_watchdog(threading.get_ident())
        return True

    def release(self) -> None:
        """Back to the normal scheduler (the thread that acquired it), the watchdog stopped."""
        self._stop.set()
        thread, self.thread = self.thread, None
        if thread is not None:
            _normal(thread)
        watchdog = self._watchdog
        if watchdog is not None and watchdog is not threading.current_thread():
            watchdog.join(timeout=1.0)  # (it wakes at once: nothing of it outlives the release)

    def motion_begins(self) -> bool:
        """A real-time backend's part as a motion begins: what the program made since the last
        motion collected and frozen (freeze_heap), then the calling thread real-time (acquire)."""
        freeze_heap()
        return self.acquire()

    def close(self) -> None:
        """A real-time backend's part as it closes: the normal scheduler again (release), and
        what freeze_heap left out back in the collections (thaw_heap)."""
        self.release()
        thaw_heap()

    def _start_watchdog(self, ident: int) -> None:
        if self._watchdog is not None and self._watchdog.is_alive():
            return
        self._stop = threading.Event()
        clock = time.pthread_getcpuclockid(ident)
        self._watchdog = threading.Thread(
            target=self._watch, args=(clock, self._stop), name="april-rt-watchdog", daemon=True
        )
        self._watchdog.start()

    def _watch(self, clock: int, stop: threading.Event) -> None:
        """Every WINDOW s: the watched thread's CPU time over the window; a runaway demoted."""
        try:
            os.sched_setscheduler(
                0, os.SCHED_FIFO | os.SCHED_RESET_ON_FORK, os.sched_param(self.priority + 1)
            )
        except OSError:
            pass  # (then it may come late, on a busy machine: it still comes)
        used = time.clock_gettime(clock)
        while not stop.wait(WINDOW):
            try:
                now = time.clock_gettime(clock)
            except OSError:  # the thread has ended
                return
            thread = self.thread
            if thread is not None and now - used > BUSY * WINDOW:
                self.thread = None
                self.demoted += 1
                _normal(thread)
                self.state = f"normal scheduling (SCHED_FIFO {self.priority} given up: {BUSY:.0%} of a core)"
                return
            used = now


def _normal(thread: int) -> None:
    try:
        os.sched_setscheduler(thread, os.SCHED_OTHER, os.sched_param(0))
    except OSError:
        pass


def _refusal() -> str | None:
    """Why real-time scheduling is not asked for here, or None."""
    if os.environ.get(OFF_VARIABLE, "") == "0":
        return f"{OFF_VARIABLE}=0"
    if not hasattr(os, "SCHED_FIFO") or not hasattr(os, "SCHED_RESET_ON_FORK"):
        return "no SCHED_FIFO on this system"
    return None


def freeze_heap() -> None:
    """Collect the cyclic garbage, then leave what survives out of every later collection
    (gc.freeze), as a motion begins: its collections then pass over the objects its periods
    make, not over the program's tree and the libraries (a collection of the older generations
    took 18 to 69 ms of a 4 ms period on this machine). Once the rest is frozen, a collection
    here passes over what the program made since the last motion: a few ms."""
    gc.collect()
    gc.freeze()


def thaw_heap() -> None:
    """What freeze_heap left out of the collections back in them (gc.unfreeze): the backend is
    closed, and a cycle of what was frozen may be garbage now."""
    gc.unfreeze()
