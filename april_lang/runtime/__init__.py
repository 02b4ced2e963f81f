"""The damping-control runtime: motions, CompMove, safety and the trace (docs/control.md).

``make_robot(ctx, options)`` is the entry point the driver uses on a program's first
robot call: the backend of backends.py (the simulated cell, paced to the wall clock with
--realtime) behind a ``Robot``.
"""

from __future__ import annotations

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any


def make_robot(ctx: Any, options: Any) -> Any:
    """A Robot on the backend the options ask for (backends.make_backend), configured from
    `april run`'s options (trace, plot, snapshot, gui, period_ms, seed, max_steps, cell: the
    workcell file, realtime)."""
    from april_lang.runtime.backends import make_backend, motion_clock
    from april_lang.runtime.robot import Robot

    backend = make_backend(options)
    robot = Robot(
        backend,
        period_ms=int(getattr(options, "period_ms", 28)),  # Robot checks 1..28
        seed=int(getattr(options, "seed", 0)),
        trace_path=getattr(options, "trace", None),
        max_steps=getattr(options, "max_steps", None),
        plot_path=getattr(options, "plot", None),
        snapshot_path=getattr(options, "snapshot", None),
        replay_path=getattr(options, "replay", None),
        program=str(getattr(options, "program", "") or ""),
        owns_backend=True,
    )
    robot.motion_started = motion_clock(backend)
    if getattr(ctx, "warn", None) is not None:
        robot.control.warning_sink = ctx.warn
    return robot
