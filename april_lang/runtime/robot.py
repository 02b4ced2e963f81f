"""The robot library as one Python object, in the language's units (mm, degrees, s, N).

The language's Frames/Robot/Sensors/World native modules wrap a ``Robot``; it talks
to the arm only through ``sim.backend.RobotBackend`` (SI units). It is made of

    settings.py     Settings: what the program's setting procedures left (Speed, Tool, Gain, ...);
    controller.py   Controller: the control periods and their safe stop, what a motion is given;
    run_outputs.py  RunOutputs: the trace file, the snapshot, the plot, the replay, the shutdown;

and holds the procedures' entry points: each checks its arguments, stores a setting or runs a
motion (motions.py, compmove.py) on the Controller. The default control period is 28 ms, the
MK-II's ALTER cycle of the paper.

A real-time backend's LinkFault (Overrun, LinkLost), raised by any backend call, is caught in
the public entry points (the motions, the sensor reads, the tare) and stops the run
(link_stop.py).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable

import numpy as np

from april_lang.runtime import compmove, frames, link_stop, motions, stability
from april_lang.runtime.controller import Controller, MotionContext
from april_lang.runtime.errors import RuntimeFault, SafetyStop
from april_lang.runtime.force_loop import ForceLoop
from april_lang.runtime.over_force import AXIS_NAMES, RATED, RATED_LIMIT
from april_lang.runtime.run_outputs import RunOutputs
from april_lang.runtime.settings import Settings
from april_lang.runtime.trace import RunInfo, Trace, controlled_components
from april_lang.runtime.values import (
    NO_ECHO,
    Correction,
    Distances,
    EndCond,
    Force,
    Gain,
    Sensor,
    Status,
)
from sim.backend import LinkFault, RobotBackend

DEFAULT_PERIOD_MS = 28
# Tare averages this many readings, one per servo tick with the arm held (64 ms at 1 ms):
# readings of one instant share the sim's acceleration jitter (its load reads m·(a − g),
# a averaged over 8 ticks), which leaves ±0.02 N of bias on fx/fy; over 64 ticks ±0.005 N.
# At the peg tip, 145 mm below the sensor, 0.02 N of fy is 0.003 N·m of mx: as much as the
# ball-ended peg's restoring torque 6° off the normal at 5 N (Fig. 4a, docs/paper_examples.md).
TARE_SAMPLES = 64


class Robot:
    def __init__(
        self,
        backend: RobotBackend,
        period_ms: int = DEFAULT_PERIOD_MS,
        seed: int = 0,
        trace_path: str | None = None,
        max_steps: int | None = None,
        trace_sensors: bool = False,
        plot_path: str | None = None,
        snapshot_path: str | None = None,
        owns_backend: bool = False,
        replay_path: str | None = None,
        program: str = "",
    ):
        if not 1 <= period_ms <= 28:
            raise RuntimeFault(f"the control period must be 1..28 ms, not {period_ms}")
        self.outputs = RunOutputs(
            backend, program, period_ms, seed, plot_path, snapshot_path, replay_path, owns_backend
        )
        trace_path = self.outputs.trace_path(trace_path)
        # a real-time backend's health goes into each row's link columns (docs/realtime.md)
        link = backend.link_health if backend.link_health() is not None else None
        trace = Trace(trace_path, link=link) if trace_path else None
        self.outputs.trace = trace
        self.settings = Settings(prox_ref_mm=frames.from_si(backend.gripper_frame()))
        self.control = Controller(backend, period_ms, self.settings, trace, trace_sensors, max_steps)
        # N/mm: the stiffness the last force motion met (StableGain)
        self.contact_stiffness: float | None = None
        # called as each motion begins: a paced backend's clock starts again there, since the
        # time between motions is the program's (in the REPL the user's), not a control period's
        self.motion_started: Callable[[], None] | None = None
        try:
            self.tare()
        except SafetyStop:  # the link failed before the program could move: outputs, shutdown
            self.close()
            raise

    def __setattr__(self, name: str, value: object) -> None:
        """A name the Controller holds is set there, not on the Robot: setting it here would
        change nothing the control periods read, silently (robot.control.warning_sink)."""
        control = self.__dict__.get("control")
        if control is not None and name not in self.__dict__ and not hasattr(type(self), name):
            if hasattr(control, name):
                raise AttributeError(f"Robot.{name} is the Controller's: set robot.control.{name}")
        object.__setattr__(self, name, value)

    # ================================================================ what the tools read

    @property
    def backend(self) -> RobotBackend:
        return self.control.backend

    @property
    def trace(self) -> Trace | None:
        return self.control.trace

    @property
    def motion(self) -> MotionContext:
        """The motion running (its name "Idle" between motions): the REPL and the status line."""
        return self.control.motion

    @property
    def prev_force(self) -> list[float] | None:
        """The last period's force-frame wrench (the status line)."""
        return self.control.prev_force

    @property
    def source_line(self) -> int | str:
        return self.control.source_line

    @source_line.setter
    def source_line(self, line: int | str) -> None:
        self.control.source_line = line

    @property
    def last_status(self) -> Status:
        return self.control.last_status

    @last_status.setter
    def last_status(self, status: Status) -> None:  # (the REPL's Interrupted)
        self.control.last_status = status

    @property
    def interrupt(self) -> threading.Event:
        """Set by the REPL's Ctrl-C handler: the next control period stops the arm."""
        return self.control.interrupt

    # ================================================================ the run's outputs

    def flush(self) -> None:
        self.control.flush()

    def close(self) -> None:
        """The run's outputs written and the backend shut down when this Robot made it
        (RunOutputs.close). Safe to call twice."""
        self.outputs.close()

    def run_info(self) -> RunInfo:
        return self.outputs.run_info()

    # ================================================================ Robot: motions

    def run_motion(self, name: str, frame: np.ndarray, sample_prox: bool, body) -> Status:
        """Run one motion; its Status becomes Status()."""
        c = self.control
        c.start_motion(name, frame, sample_prox)
        if self.motion_started is not None:
            self.motion_started()
        try:
            status = body()
        except LinkFault as fault:
            link_stop.stop(c, fault)
        except KeyboardInterrupt:
            # Ctrl-C in the REPL: stop the arm safely, keep the trace complete, let the caller report it
            try:
                c.halt(name, "Interrupted", row_written=False)
            except LinkFault:  # the halt's own period late, or the link gone: the interrupt goes on
                link_stop.hold_once(c)
            c.flush()
            c.motion = c.idle()
            raise
        c.end_motion(status)
        return status

    def speed(self, v: float) -> None:
        if not v > 0.0:
            raise RuntimeFault(f"Speed must be positive, not {v}")
        self.settings.speed_mm_s = float(v)

    def _joint_motion_to(self, name: str, q_goal: np.ndarray | None) -> Status:
        c = self.control
        if q_goal is None:
            return c.refuse(c.refused_status, c.refused_message)
        return self.run_motion(name, c.tool_mm, False, lambda: motions.joint_motion(c, q_goal, name))

    def move(self, f: np.ndarray) -> Status:
        return self._joint_motion_to("Move", motions.joint_goal_for_tool(self.control, f))

    def movej(self, *q_deg: float) -> Status:
        q = np.radians(np.array(q_deg, dtype=float))
        lower, upper = self.control.lower, self.control.upper
        if np.any(q < lower - 1e-9) or np.any(q > upper + 1e-9):
            bad = int(np.argmax((q < lower - 1e-9) | (q > upper + 1e-9)))
            lo, hi = math.degrees(lower[bad]), math.degrees(upper[bad])
            return self.control.refuse(
                Status.JointLimit, f"joint {bad + 1} = {q_deg[bad]:.2f} is outside {lo:.0f} .. {hi:.0f}"
            )
        return self._joint_motion_to("MoveJ", q)

    def ready(self) -> Status:
        return self._joint_motion_to("Ready", self.control.arm.ready.copy())

    def appro(self, f: np.ndarray, d: float) -> Status:
        goal = motions.joint_goal_for_tool(self.control, f @ frames.trans(0, 0, -d))
        return self._joint_motion_to("Appro", goal)

    def moves(self, f: np.ndarray, name: str = "MoveS") -> Status:
        c = self.control
        try:
            plan = motions.plan_line(c, np.array(f, dtype=float))
        except LinkFault as fault:  # (reading where the tool is: Here)
            link_stop.stop(c, fault, "Here")
        if plan is None:
            return c.refuse(c.refused_status, c.refused_message)
        return self.run_motion(name, c.tool_mm, False, lambda: motions.line_motion(c, plan, name))

    def depart(self, d: float) -> Status:
        """Back off d mm along the tool's −Z, in a straight line."""
        return self.moves(self.here() @ frames.trans(0, 0, -d), "Depart")

    def delay(self, t: float) -> Status:
        if t < 0.0:
            raise RuntimeFault(f"Delay needs a time >= 0, not {t}")
        c = self.control
        return self.run_motion("Delay", c.tool_mm, False, lambda: motions.delay(c, t))

    def here(self) -> np.ndarray:
        try:
            return self.control.here()
        except LinkFault as fault:
            link_stop.stop(self.control, fault, "Here")

    def joint(self, i: int) -> float:
        if not 1 <= i <= 6:
            raise RuntimeFault(f"Joint needs 1..6, not {i}")
        try:
            return math.degrees(float(self.backend.joint_positions()[i - 1]))
        except LinkFault as fault:
            link_stop.stop(self.control, fault, "Joint")

    def tool(self, t: np.ndarray) -> None:
        self.settings.tool_mm = np.array(t, dtype=float)

    # ================================================================ Robot: compliance

    def force_ref(self, f: np.ndarray) -> None:
        self.settings.force_ref_mm = np.array(f, dtype=float)
        self.control.force_cms = self.control.wrench_to(self.settings.force_ref_mm)

    def prox_def(self, f: np.ndarray) -> None:
        self.settings.prox_ref_mm = np.array(f, dtype=float)

    def gain(self, g: Gain) -> None:
        """Gain(g): the K of later force motions."""
        self.settings.gain_k = g

    set_gain = gain  # the names the stdlib wrappers use

    def default_gain(self) -> None:
        self.settings.gain_k = None

    def correction(self, c: Correction) -> None:
        """Correction(c): the C of later proximity motions."""
        self.settings.correction_c = c

    set_correction = correction

    def default_correction(self) -> None:
        self.settings.correction_c = None

    def compmove(
        self, sensor: Sensor, ref: np.ndarray, target: np.ndarray, setpoint: Force | Distances, end: EndCond
    ) -> Status:
        if sensor == Sensor.ForceSensor and not isinstance(setpoint, Force):
            raise RuntimeFault("CompMove with ForceSensor needs a FORCE setpoint")
        if sensor == Sensor.ProxSensor and not isinstance(setpoint, Distances):
            raise RuntimeFault("CompMove with ProxSensor needs a DISTANCES setpoint")
        c = self.control
        move = compmove.CompMove(c, sensor, np.array(ref, float), np.array(target, float), setpoint, end)
        refused = move.check_reach()
        if refused is not None:
            return c.refuse(*refused)
        prox = sensor == Sensor.ProxSensor or move.needs_prox()
        if c.trace is not None:
            c.trace.setpoint = setpoint  # the trace's setpoint columns
            c.trace.controlled = controlled_components(move.matrix, move.compliant, move.setpoint)
        try:
            if move.force is not None:
                c.stop_note = move.force.gain_note
            return self.run_motion("CompMove", move.ref, prox, move.run)
        finally:
            c.stop_note = None
            if c.trace is not None:
                c.trace.setpoint = c.trace.controlled = None
            if move.force is not None:
                self.learn_contact(move.force)

    def learn_contact(self, force: ForceLoop) -> None:
        """Keep the stiffness a force motion learnt of its contact, for StableGain. (The
        friction angle is not kept: the next motion may slide on another material, and a
        wrong angle tilts the feed-forward; each motion learns its own.)"""
        if force.estimate.known:
            self.contact_stiffness = force.estimate.value

    def stable_gain(self, axis: int) -> float:
        """StableGain(a): the gain the loop model advises on axis a for the contact the last
        force motion met (before any, the stiffest the arm can meet), at this period: on a
        translational axis the default K's own value there, on a rotational one the gain about
        the force frame's axis (ForceRef; the sensor frame before any) of rotational_advice.py."""
        from april_lang.runtime import rotational_advice

        control = self.control
        stiffness = self.contact_stiffness or control.max_contact_stiffness
        if axis >= 3:
            ref = self.settings.force_ref_mm
            ref = control.sensor_in_flange_mm if ref is None else ref
            return rotational_advice.advised_gain(control, ref, axis, stiffness)
        return stability.advised_gain(stability.loop_parameters(control), stiffness)

    def status(self) -> Status:
        return self.control.last_status

    def tolerate(self, on: bool) -> None:
        self.settings.tolerating = bool(on)

    def force_limit(self, f: Force) -> None:
        """ForceLimit(f): the over-force thresholds in the force frame, Und the rating; a
        threshold above the sensor's rating is refused (the sensor cannot read past it)."""
        values = f.array()
        for i, v in enumerate(values):
            unit = "N" if i < 3 else "N·m"
            if not math.isnan(v) and abs(v) > RATED_LIMIT[i]:
                raise RuntimeFault(
                    f"ForceLimit {AXIS_NAMES[i]} = {v:g} {unit} is above the sensor's rating of "
                    f"{RATED_LIMIT[i]:g} {unit} (Und for the rating)"
                )
        self.settings.limit = np.where(np.isnan(values), RATED, np.abs(values))
        self.settings.limit_list = self.settings.limit.tolist()

    # ================================================================ Sensors

    def read_force(self) -> Force:
        c = self.control
        try:
            s = c.sample(False)
        except LinkFault as fault:
            link_stop.stop(c, fault, "ReadForce")
        return Force(tuple(float(v) for v in c.force_cms @ s.wrench))

    def read_prox(self) -> Distances:
        c = self.control
        try:
            d = c.prox_reader.distances(c.backend.read_ir())
        except LinkFault as fault:
            link_stop.stop(c, fault, "ReadProx")
        return Distances(tuple(float(v) for v in d))

    def ultrasound(self) -> float:
        try:
            u = self.backend.read_ultrasound()
        except LinkFault as fault:
            link_stop.stop(self.control, fault, "Ultrasound")
        return NO_ECHO if u is None else u * 1000.0

    def tare(self) -> None:
        """Zero the force sensor with the load it carries now: the mean of TARE_SAMPLES readings
        over as many servo ticks, the arm held where it is."""
        b = self.backend
        if self.motion_started is not None:  # (held, but stepped: paced as a motion is)
            self.motion_started()
        try:
            b.hold()
            raws = []
            for _ in range(TARE_SAMPLES):
                raws.append(b.read_force())
                b.step(b.tick)
            self.control.force_reader.tare(np.mean(raws, axis=0), b.flange_pose())
        except LinkFault as fault:
            link_stop.stop(self.control, fault, "Tare")

    def surface(self, name: str) -> None:
        known = self.backend.ir_materials()
        if name not in known:
            raise RuntimeFault(f"unknown surface '{name}'; known: {', '.join(known)}")
        self.control.prox_reader.set_surface(name)

    # ================================================================ World

    def objects(self) -> dict[str, np.ndarray]:
        out = {name: frames.from_si(f) for name, f in self.backend.objects().items()}
        out.update(self.settings.user_objects)
        return out

    def obj(self, name: str) -> np.ndarray:
        known = self.objects()
        if name not in known:
            raise RuntimeFault(f"unknown object '{name}'; known: {', '.join(sorted(known))}")
        return known[name].copy()

    def def_object(self, name: str, f: np.ndarray) -> None:
        self.settings.user_objects[name] = np.array(f, dtype=float)

    def equip(self, name: str) -> None:
        known = self.backend.tools()
        if name not in known:
            raise RuntimeFault(f"unknown tool '{name}'; known: {', '.join(sorted(known))}")
        self.control.force_reader.equip(self.backend.equip(name))

    def peg_tip(self) -> np.ndarray:
        return frames.from_si(self.backend.equipped().tip)

    def tool_ref(self) -> np.ndarray:
        return frames.from_si(self.backend.gripper_frame())


__all__ = ["Robot"]
