"""A backend run in real time: another backend's control periods paced to the wall clock.

``PacedCell(cell, period)`` wraps a RobotBackend that runs in simulated time (the SimCell) and
delegates every call to it; only ``step(dt)`` changes. Control period k, counted from the
origin, has a deadline on the wall clock, the instant its commands are all sent and it ends:

    deadline = origin + k·period

so that the cell's time and the wall clock advance together from the origin, the end of a
motion's first step (``restart()``: the time between motions is the program's, not a control
period's; in the REPL, the user's).

The runtime steps a control period tick by tick (a set-point interpolated per servo tick, a
twist filtered per tick: the controller's own interpolation), so the period's last step is the
one that waits: it sleeps until the deadline, spins for the last SPIN s, and only then runs
its ticks, so that the readings after it are the cell's at that instant, as a real arm's
feedback would be. The ticks before it run at once. The runtime thus has the whole period for
its work, as it would with a controller that takes a command every period. The physics is the
cell's own, step for step, so a paced run computes exactly what the run in simulated time
computes: only waiting is added.

What it measures, on time.perf_counter:

* ``late``: how far past its deadline a period's last step was called: the runtime's own work
  ran past the period, or the machine gave the process its core back late after the wait (the
  wait's own exit, on time, is a few microseconds late); a control period a servo tick or more
  late is *missed* (``missed``): the servo's tick came and went without its command;
* ``work``: the runtime's work in a period, from each step's return to the next step's call;
* Overrun (sim.backend): a step that finishes more than one whole control period after its
  period's deadline (the machine or the runtime could not keep the pace: a controller would
  stop). Its ``period`` numbers control periods on the cell's clock: N when the step ended at
  a time t of the trace in ((N − 1)·period, N·period].

``link_health()`` gives the last closed period's figures; ``on_period`` (bench/realtime.py) is
told each one as it closes.

From a motion's start the thread asks for real-time scheduling (SCHED_FIFO, where the system
allows it, with a guard against a runaway: sim/priority.py), as a controller's thread would.

Nothing here imports the language: sim/ is usable on its own (docs/realtime.md).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from sim.backend import ArmModel, LinkHealth, Overrun, RobotBackend, Scene, ToolInfo
from sim.priority import RealtimePriority, freeze_heap

SPIN = 0.0002  # s: the last part of a wait spent spinning, not sleeping (a sleep overshoots by ~0.1 ms)
NO_HEALTH = LinkHealth(late=0.0, lost=0, work=0.0)
PRIORITY = 10  # SCHED_FIFO's, where the system allows it


class PacedCell(RobotBackend):
    """``cell`` (in simulated time) paced to the wall clock, control periods of ``period`` s."""

    def __init__(
        self,
        cell: RobotBackend,
        period: float,
        on_period: Callable[[LinkHealth], None] | None = None,
        clock: Callable[[], float] = time.perf_counter,
        sleep: Callable[[float], None] = time.sleep,
    ):
        self.cell = cell
        self.period = period
        self.on_period = on_period
        self.clock, self.sleep = clock, sleep  # (a test gives its own)
        self.origin: float | None = None  # wall time of the cell's time sim_origin; None: not started
        self.sim_origin = 0.0
        self.returned = 0.0  # wall time the last step returned
        self.missed = 0  # control periods whose command left a servo tick or more late, so far
        self.health = NO_HEALTH  # the last closed control period's
        self.period_end = 0.0  # the cell's time at which the open control period ends
        self._work = 0.0  # the open period's work so far
        self.priority = RealtimePriority(PRIORITY)  # SCHED_FIFO where allowed (sim/priority.py)
        freeze_heap()  # (before anything moves: the program's tree out of the collections)

    # ---------------------------------------------------------- the pace
    def restart(self) -> None:
        """A motion begins: the clock starts again at the next step. A control period left
        open (the tare's last ticks) is waited out first: every tick is paced. The thread is
        real-time from here on, where the system allows it, and what the program made since
        the last motion collected and frozen (sim/priority.py)."""
        self.priority.motion_begins()
        if self.origin is not None:
            self.wait_until(self.origin + (self.cell.time() - self.sim_origin))
        self.origin = None
        self.health = NO_HEALTH
        self._work = 0.0

    def step(self, dt: float) -> None:
        if self.origin is None:
            self.start_clock(dt)
            return
        called = self.clock()
        start = self.cell.time()
        self._work += called - self.returned
        deadline = self.origin + (self.period_end - self.sim_origin)  # the open period's
        closes = start + dt > self.period_end - 0.5 * self.cell.tick
        late = 0.0
        if closes:  # the period's last step: its commands are sent, it ends at its deadline
            if called < deadline:
                self.wait_until(deadline)
            late = max(0.0, self.clock() - deadline)
        self.cell.step(dt)
        finished = self.returned = self.clock()
        if finished - deadline > self.period:
            self.overrun(finished - deadline)
        if closes:
            self.close_period(late)

    def start_clock(self, dt: float) -> None:
        """A motion's first step: run at once, and the clock starts as it ends, as if it had
        taken its dt (what came before it, the cell's first tick of all included, which costs
        pybullet milliseconds once, is no period's)."""
        start = self.cell.time()
        self.cell.step(dt)
        self.returned = self.clock()
        self.origin, self.sim_origin = self.returned - dt, start
        self.period_end = start + self.period
        self._work = 0.0
        if start + dt > self.period_end - 0.5 * self.cell.tick:
            self.close_period(0.0)

    def overrun(self, over: float) -> None:
        """Raise Overrun for a step that finished `over` s past its period's deadline."""
        work = self._work
        self.restart()  # the halt that follows is paced afresh ...
        self.health = LinkHealth(late=over, lost=0, work=work)  # ... its first row shows this
        number = max(1, math.ceil(round(self.cell.time() / self.period, 6)))
        raise Overrun(number, over, self.period)

    def close_period(self, late: float) -> None:
        """The open control period is whole: its figures published, the next one opened."""
        self.health = LinkHealth(late=late, lost=0, work=self._work)
        if late >= self.cell.tick:
            self.missed += 1
        self._work = 0.0
        while self.period_end <= self.cell.time() + 0.5 * self.cell.tick:
            self.period_end += self.period
        if self.on_period is not None:
            self.on_period(self.health)

    def wait_until(self, deadline: float) -> None:
        """Sleep until SPIN s before deadline, then spin to it."""
        left = deadline - self.clock()
        if left > SPIN:
            self.sleep(left - SPIN)
        while self.clock() < deadline:
            pass

    def link_health(self) -> LinkHealth | None:
        return self.health

    # ---------------------------------------------------------- the rest: the cell's own
    def time(self) -> float:
        return self.cell.time()

    @property
    def tick(self) -> float:
        return self.cell.tick

    def arm_model(self) -> ArmModel:
        return self.cell.arm_model()

    def joint_positions(self) -> np.ndarray:
        return self.cell.joint_positions()

    def joint_velocities(self) -> np.ndarray:
        return self.cell.joint_velocities()

    def velocity_limits(self) -> np.ndarray:
        return self.cell.velocity_limits()

    def flange_pose(self) -> np.ndarray:
        return self.cell.flange_pose()

    def command_joints(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        self.cell.command_joints(q, qd)

    def command_cartesian_velocity(self, twist: np.ndarray) -> None:
        self.cell.command_cartesian_velocity(twist)

    def hold(self) -> None:
        self.cell.hold()

    def close(self) -> None:
        self.priority.close()
        self.cell.close()

    def tools(self) -> dict[str, ToolInfo]:
        return self.cell.tools()

    def equip(self, name: str) -> ToolInfo:
        return self.cell.equip(name)

    def equipped(self) -> ToolInfo:
        return self.cell.equipped()

    def sensor_frame(self) -> np.ndarray:
        return self.cell.sensor_frame()

    def gripper_frame(self) -> np.ndarray:
        return self.cell.gripper_frame()

    def ir_frames(self) -> dict[str, np.ndarray]:
        return self.cell.ir_frames()

    def read_force(self) -> np.ndarray:
        return self.cell.read_force()

    def read_ir(self) -> np.ndarray:
        return self.cell.read_ir()

    def ir_calibration(self, material: str) -> tuple[np.ndarray, np.ndarray]:
        return self.cell.ir_calibration(material)

    def ir_materials(self) -> list[str]:
        return self.cell.ir_materials()

    def ir_max_range(self) -> float:
        return self.cell.ir_max_range()

    def read_ultrasound(self) -> float | None:
        return self.cell.read_ultrasound()

    def objects(self) -> dict[str, np.ndarray]:
        return self.cell.objects()

    def max_contact_stiffness(self) -> float | None:
        return self.cell.max_contact_stiffness()

    def effective_mass(self, q: np.ndarray, direction: np.ndarray) -> float | None:
        return self.cell.effective_mass(q, direction)

    def servo_gain(self) -> float | None:
        return self.cell.servo_gain()

    def inertia_window(self) -> float | None:
        return self.cell.inertia_window()

    def touching(self) -> str | None:
        return self.cell.touching()

    def scene(self) -> Scene | None:
        return self.cell.scene()

    def snapshot(self, path: str | Path, width: int = 800, height: int = 600) -> Path | None:
        return self.cell.snapshot(path, width, height)
