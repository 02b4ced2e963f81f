"""The control periods of a run and their safe stop: what a motion needs from the arm.

Every motion runs as a sequence of control periods (``period_s``, 1..28 ms). A period is

    begin_period: the checks that open it (an interrupt, the step budget), the arm and the
                  sensors sampled, the trace row written, the over-force checks (with one
                  period of prediction, over_force.py);
    the motion computes and sends its command (joint set-point or ALTER twist);
    end_period:   the backend steps one period.

CompMove runs the same steps in its own loop (compmove.py: its readings folded with its law,
without a Sample), through period_checks, period_row_writer and check_force.

A safety stop (OverForce, ContactLost, OutOfReach, JointLimit, ...) leaves the arm held and
still, an OverForce after backing off until the load is relieved (docs/safety.md); with
Tolerate(FALSE) it then raises SafetyStop, with Tolerate(TRUE) the motion ends with that Status.

The Controller is what the motions (motions.py, compmove.py and the force loop's modules) and
link_stop.py are given: it imports none of them, and they import nothing above it. It reads
the program's settings (settings.py) and changes none of them.
"""

from __future__ import annotations

import math
import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from april_lang.runtime import frames
from april_lang.runtime.approach import ApproachPlanner
from april_lang.runtime.errors import RuntimeFault, SafetyStop
from april_lang.runtime.over_force import PREDICT_FROM, RATED, RATED_LIMIT, component_message, over_limit
from april_lang.runtime.settings import Settings
from april_lang.runtime.trace import Trace
from april_lang.runtime.trace_rows import PeriodRow
from april_lang.runtime.values import NO_ECHO, Correction, Gain, Status
from april_lang.runtime.wrist import ForceReader, ProxReader
from sim.backend import RobotBackend

DEFAULT_STIFFNESS_BOUND = 200.0  # N/mm, for a backend that does not say (max_contact_stiffness)
STILL_QD = math.radians(0.02)  # rad/s: "still" after a stop
STOP_MAX = 2.0  # s: longest wait for the arm to come to rest after a stop
# After an over-force stop the arm backs off along the measured wrench (the damping law with a
# zero setpoint) until every component is under RELIEF_UNDER of its limit, for RELIEF_MAX s at most.
RELIEF_K_V = 2.0  # (mm/s)/N
RELIEF_K_W = 20.0  # (deg/s)/(N·m)
RELIEF_MAX_V = 100.0  # mm/s
RELIEF_MAX_W = 30.0  # deg/s
RELIEF_UNDER = 0.5
RELIEF_MAX = 1.0  # s
RELIEF_SETTLE = 0.05  # s: ... and has stayed under it this long (a fast impact bounces)
POSITION_MOTIONS = ("Move", "MoveS", "MoveJ", "Ready", "Appro", "Depart", "Delay")


@dataclass(slots=True)
class Sample:
    """What one control period saw at its start."""

    t: float
    q: np.ndarray  # rad
    qd: np.ndarray | None  # rad/s; None when not sampled
    flange: np.ndarray  # 4×4, mm
    wrench: np.ndarray  # sensor frame, gravity-compensated and tared, N / N·m
    ir: np.ndarray | None  # mm (NO_ECHO where nothing), None when not sampled
    us: float | None  # mm (NO_ECHO), None when not sampled
    frame_wrench: np.ndarray | None = None  # the wrench in the motion's trace frame (begin_period)
    stop: Status | None = None  # set when a tolerated safety stop ended the motion here
    pose: np.ndarray | None = None  # flange @ the trace frame, once write_row has made it
    raw: np.ndarray | None = None  # the sensor's reading as it came, sensor frame (the rating check)


@dataclass
class MotionContext:
    """What the period loop needs to know of the motion running."""

    name: str
    frame: np.ndarray  # the trace frame relative to the flange, mm (compliance frame, else the tool)
    sample_prox: bool  # sample the IR sensors and the ultrasound each period
    cms: np.ndarray  # 6×6: sensor-frame wrench -> trace frame
    # the Controller's force_cms when cms equals it (the compliance frame is the ForceRef): the
    # period's force is then its trace-frame wrench too, one product fewer per period
    same_as_force: np.ndarray | None = None


class Controller:
    def __init__(
        self,
        backend: RobotBackend,
        period_ms: int,
        settings: Settings,
        trace: Trace | None,
        trace_sensors: bool,
        max_steps: int | None,
    ) -> None:
        self.backend = backend
        self.settings = settings
        self.period_ms = period_ms
        self.period_s = period_ms / 1000.0
        self.trace = trace
        self.trace_sensors = trace_sensors
        self.max_steps = max_steps
        self.steps = 0
        # the caller sets the APRIL source line of each library call (FILE:LINE in a user module)
        self.source_line: int | str = 0
        self.arm = backend.arm_model()  # the kinematics the arm obeys: motions are planned with it
        self.lower, self.upper = self.arm.lower, self.arm.upper
        self.force_reader = ForceReader(backend)
        self.prox_reader = ProxReader(backend)
        self.sensor_in_flange_mm = frames.from_si(backend.sensor_frame())
        self.last_status = Status.Ok
        self.refused_status = Status.Ok  # why solve_ik found no joints, and its words
        self.refused_message = ""
        self.q_set = backend.joint_positions().copy()
        self.force_cms = self.wrench_to(self.sensor_in_flange_mm)  # sensor frame -> the force frame
        self.motion = self.idle()
        self.prev_force: list[float] | None = None  # the last period's over-force wrench
        self.prev_raw: list[float] | None = None  # the last period's raw reading (the rating check)
        # Set by the REPL's Ctrl-C handler (another thread): the next control period stops
        # the arm as a safety stop does and raises RuntimeFault("interrupted").
        self.interrupt = threading.Event()
        # N/mm: the stiffest contact the arm can meet (its wrist sensor and servo in series),
        # the force loop's prior before a touch
        bound = backend.max_contact_stiffness()
        self.max_contact_stiffness = DEFAULT_STIFFNESS_BOUND if bound is None else float(bound) / 1000.0
        # position motions that run into a solid of the cell arrive at a speed the sensor survives
        self.approach = ApproachPlanner(backend, self.max_contact_stiffness * 1000.0, float(RATED[:3].min()))
        self.stop_note: Callable[[], str] | None = None  # set by a running CompMove (safety_stop)
        # where warnings go (the driver points it at standard error, with the program's file)
        self.warning_sink = lambda message: sys.stderr.write(f"warning: line {self.source_line}: {message}\n")

    # ================================================================ the settings a motion reads

    @property
    def tool_mm(self) -> np.ndarray:
        return self.settings.tool_mm

    @property
    def speed_mm_s(self) -> float:
        return self.settings.speed_mm_s

    @property
    def gain_k(self) -> Gain | None:
        return self.settings.gain_k

    @property
    def correction_c(self) -> Correction | None:
        return self.settings.correction_c

    def warn(self, message: str) -> None:
        self.warning_sink(message)

    # ================================================================ the period loop

    def begin_period(self, name: str) -> Sample:
        self.period_checks(name)
        motion = self.motion
        sample = self.sample(motion.sample_prox or self.trace_sensors)
        force = self.force_cms @ sample.wrench
        same = motion.same_as_force is not None and motion.same_as_force is self.force_cms
        sample.frame_wrench = force if same else motion.cms @ sample.wrench
        if self.trace is not None:
            self.write_row(sample, name, "")
        sample.stop = self.check_force(force.tolist(), sample.raw)
        return sample

    def period_checks(self, name: str) -> None:
        """The checks that open every period: an interrupt (Ctrl-C) and the step budget."""
        if self.interrupt.is_set():
            self.interrupt.clear()
            self.halt(name, "Interrupted", row_written=False)
            self.flush()
            self.motion = self.idle()
            raise RuntimeFault("interrupted")
        if self.max_steps is not None and self.steps >= self.max_steps:
            self.halt(name, "MaxSteps", row_written=False)
            self.flush()
            raise RuntimeFault(f"the run reached the --max-steps limit of {self.max_steps} control periods")

    def end_period(self) -> None:
        self.steps += 1
        self.backend.step(self.period_s)

    def end_period_interpolated(self, command_at, t0: float) -> None:
        """Step one period tick by tick, calling command_at(t) with the time each tick ends at:
        the controller's own set-point interpolation (the MK-II interpolated between the
        supervisor's set-points), so that position motions are smooth at any period."""
        self.steps += 1
        tick = self.backend.tick
        n = max(1, int(round(self.period_s / tick)))
        for k in range(1, n + 1):
            command_at(t0 + k * tick)
            self.backend.step(tick)

    def sample(self, with_prox: bool, with_qd: bool = True) -> Sample:
        b = self.backend
        flange_m = b.flange_pose()
        raw = b.read_force()
        wrench = self.force_reader.compensated(raw, flange_m)
        ir, us = self.sample_prox() if with_prox else (None, None)
        flange = flange_m.copy()  # frames.from_si, without its checks: this runs every period
        flange[:3, 3] /= frames.MM
        qd = b.joint_velocities() if with_qd else None
        return Sample(b.time(), b.joint_positions(), qd, flange, wrench, ir, us, raw=raw)

    def sample_prox(self) -> tuple[np.ndarray, float]:
        """(IR distances mm, ultrasound mm), NO_ECHO where nothing reflects."""
        ir = self.prox_reader.distances(self.backend.read_ir())
        u = self.backend.read_ultrasound()
        return ir, NO_ECHO if u is None else u * 1000.0

    def command_joints(self, q: np.ndarray, qd: np.ndarray) -> None:
        self.q_set = np.array(q, dtype=float)
        self.backend.command_joints(self.q_set, qd)

    def here(self) -> np.ndarray:
        """The tool's pose now (mm): the flange's with Tool."""
        return frames.from_si(self.backend.flange_pose()) @ self.settings.tool_mm

    def solve_ik(self, flange_mm: np.ndarray, q_near: np.ndarray) -> np.ndarray | None:
        """The joints that put the flange at flange_mm nearest q_near; None (refused_status and
        refused_message say why) when there are none."""
        result = self.arm.solve(frames.to_si(flange_mm), q_near)
        if result.q is None:
            self.refused_status = Status[result.status]
            self.refused_message = result.message
        return result.q

    # ================================================================ the motion running

    def wrench_to(self, frame_in_flange: np.ndarray) -> np.ndarray:
        """cMs: the 6×6 taking a sensor-frame wrench to a frame fixed to the flange (mm)."""
        return frames.wrench_transform(frames.inverse(frame_in_flange) @ self.sensor_in_flange_mm)

    def context(self, name: str, frame: np.ndarray, sample_prox: bool) -> MotionContext:
        cms = self.wrench_to(frame)
        same = self.force_cms if np.array_equal(cms, self.force_cms) else None
        return MotionContext(name, frame, sample_prox, cms, same)

    def idle(self) -> MotionContext:
        """The context between motions: its trace frame the tool."""
        return self.context("Idle", self.settings.tool_mm, False)

    def start_motion(self, name: str, frame: np.ndarray, sample_prox: bool) -> None:
        self.motion = self.context(name, frame, sample_prox)
        self.prev_force = self.prev_raw = None

    def end_motion(self, status: Status) -> None:
        """The motion ended with status: its last row marked, Status() set, idle again."""
        self.mark_status(status)
        self.last_status = status
        self.motion = self.idle()

    # ================================================================ the trace

    def period_row_writer(self, name: str) -> Callable[..., None] | None:
        """How a motion that reads the backend itself (CompMove's loop) writes its period rows:
        write(flange_m, raw, q, ir, us), the readings kept as they are; the trace makes their
        cells as write_row makes a row's (PeriodRow, of the motion, the tare and the tool as they
        are now: the loop changes none of them). None without a trace."""
        if self.trace is None:
            return None
        maker = PeriodRow(self.motion, self.force_reader)
        time, period_row = self.backend.time, self.trace.period_row

        def write(
            flange_m: np.ndarray, raw: np.ndarray, q: np.ndarray, ir: np.ndarray | None, us: float | None
        ) -> None:
            period_row(time(), flange_m, raw, q, ir, us, name, self.source_line, maker)

        return write

    def write_row(self, sample: Sample, name: str, status: str) -> None:
        if self.trace is None:
            return
        sample.pose = sample.flange @ self.motion.frame
        pose = frames.decompose(sample.pose)
        wrench = sample.frame_wrench if sample.frame_wrench is not None else self.motion.cms @ sample.wrench
        self.trace.row(
            sample.t, pose, wrench, sample.ir, sample.us, name, self.source_line, status, np.degrees(sample.q)
        )

    def flush(self) -> None:
        if self.trace is not None:
            self.trace.flush()

    def mark_status(self, status: Status) -> None:
        if self.trace is not None:
            self.trace.mark_status(status.name)

    # ================================================================ over-force

    def check_force(self, force: list[float], raw: np.ndarray | None = None) -> Status | None:
        """Over-force on this period's wrench (after the trace row): ``force`` in the force
        frame against ForceLimit, ``raw`` (the reading as it came, sensor frame) against the
        sensor's rating per axis, a saturated reading counting as over. The OverForce stop's
        Status when tolerated (SafetyStop otherwise), else None."""
        raw_list = raw.tolist() if raw is not None else None
        over = self.over_force(force)
        if over is None and raw_list is not None:
            over = self.over_rating(raw_list)
        self.prev_force = force
        self.prev_raw = raw_list
        if over is not None:
            return self.safety_stop(Status.OverForce, over)
        return None

    def over_force(self, force: list[float]) -> str | None:
        """A message when a component of the force-frame wrench is over its ForceLimit, or
        will be after one more period growing as it grew in the last one."""
        limits = self.settings.limit_list
        i = over_limit(force, self.prev_force, limits, saturating=False)
        if i is None:
            return None
        frame = "sensor frame" if self.settings.force_ref_mm is None else "ForceRef frame"
        before = force[i] if self.prev_force is None else self.prev_force[i]
        return self.over_message(i, force[i], before, frame, "the limit", limits[i])

    def over_rating(self, raw: list[float]) -> str | None:
        """The same for the raw reading against the sensor's rating, in the sensor's frame."""
        i = over_limit(raw, self.prev_raw, RATED_LIMIT, saturating=True, predict_from=PREDICT_FROM)
        if i is None:
            return None
        before = raw[i] if self.prev_raw is None else self.prev_raw[i]
        return self.over_message(i, raw[i], before, "sensor frame", "the sensor's rating", RATED_LIMIT[i])

    def over_message(self, i: int, value: float, before: float, frame: str, name: str, limit: float) -> str:
        """What an over-force says: on a position motion, that the tool hit something (what,
        when the backend can say), the motion and its line; then the component
        (over_force.component_message)."""
        what = component_message(i, value, before, frame, name, limit)
        motion = self.motion.name
        if motion not in POSITION_MOTIONS:
            return f"over-force: {what}"
        hit = self.backend.touching()
        thing = f"'{hit}'" if hit else "something"
        return f"the tool hit {thing} during {motion} (line {self.source_line}): {what}"

    # ================================================================ the safe stop

    def safety_stop(self, status: Status, message: str) -> Status:
        """Stop the arm (after an over-force, backing off until the load is relieved); raise
        SafetyStop unless Tolerate(TRUE). A running force motion may add what it knows of the
        cause (stop_note: a program's gain past the loop's limit)."""
        note = self.stop_note() if self.stop_note is not None else ""
        if note and status != Status.Unstable:  # (the guard's own message names the gain)
            message = f"{message}; {note}"
        if status == Status.OverForce:
            if self.trace is not None:
                self.trace.mark_status(status.name)
            self.relieve(self.motion.name, status.name)  # its last row is this instant's
        self.halt(self.motion.name, status.name, row_written=True)
        if self.trace is not None:
            self.trace.mark_stop(f"{status.name}: {message}")
        self.last_status = status
        self.flush()
        if not self.settings.tolerating:
            raise SafetyStop(f"{status.name}: {message}", status.name)
        return status

    def refuse(self, status: Status, message: str) -> Status:
        """A motion refused before moving (OutOfReach, JointLimit)."""
        self.last_status = status
        if not self.settings.tolerating:
            self.flush()
            raise SafetyStop(f"{status.name}: {message}", status.name)
        return status

    def halt(self, name: str, status: str, row_written: bool) -> None:
        """hold() and step until the arm is still (trace rows included, not counted as steps).
        row_written: this instant's row is in the trace already (it gets the status)."""
        self.backend.hold()
        waited = 0.0
        while True:
            sample = self.sample(self.motion.sample_prox or self.trace_sensors)
            if row_written:
                if self.trace is not None:
                    self.trace.mark_status(status)
                row_written = False
            else:
                self.write_row(sample, name, status)  # the last row shows the arm at rest
            assert sample.qd is not None  # sampled (with_qd)
            if np.max(np.abs(sample.qd)) < STILL_QD or waited >= STOP_MAX:
                break
            self.backend.step(self.period_s)
            waited += self.period_s
        self.q_set = self.backend.joint_positions().copy()
        self.backend.command_joints(self.q_set, np.zeros(6))
        self.prev_force = self.prev_raw = None

    def relieve(self, name: str, status: str) -> None:
        """After an over-force stop: back off along the measured wrench (the damping law with a
        zero setpoint, on the ALTER channel) until every component is under RELIEF_UNDER of its
        limit, both checks, for RELIEF_MAX s at most; a trace row per period."""
        b, waited = self.backend, 0.0
        b.hold()  # the set-point back to where the arm is (a position motion's runs ahead of it)
        under = 0.0  # s the load has been under RELIEF_UNDER of its limits
        while waited < RELIEF_MAX:
            sample = self.sample(self.motion.sample_prox or self.trace_sensors, with_qd=False)
            if waited > 0.0:
                self.write_row(sample, name, status)
            force = self.force_cms @ sample.wrench
            assert sample.raw is not None  # sample() keeps the raw reading
            if np.all(np.abs(force) < RELIEF_UNDER * self.settings.limit) and np.all(
                np.abs(sample.raw) < RELIEF_UNDER * RATED
            ):
                if under >= RELIEF_SETTLE - 1e-9:
                    break
                under += self.period_s
            else:
                under = 0.0
            b.command_cartesian_velocity(self.relief_twist(sample))
            b.step(self.period_s)
            waited += self.period_s

    def relief_twist(self, sample: Sample) -> np.ndarray:
        """The flange twist (world axes, SI) that backs off along the sample's wrench: the
        damping law with a zero setpoint at the sensor, bounded."""
        sensor_rot, sensor_at = self.sensor_in_flange_mm[:3, :3], self.sensor_in_flange_mm[:3, 3]
        v = -RELIEF_K_V * sample.wrench[:3]
        w = -RELIEF_K_W * sample.wrench[3:]
        v *= min(1.0, RELIEF_MAX_V / max(float(np.linalg.norm(v)), 1e-12))
        w *= min(1.0, RELIEF_MAX_W / max(float(np.linalg.norm(w)), 1e-12))
        rot = sample.flange[:3, :3] @ sensor_rot  # the sensor's axes in the world
        v_world, w_world = rot @ v * frames.MM, rot @ np.radians(w)
        # the flange origin's velocity: the sensor origin's plus ω × (flange − sensor)
        v_flange = v_world + np.cross(w_world, -(sample.flange[:3, :3] @ sensor_at) * frames.MM)
        return np.concatenate([v_flange, w_world])
