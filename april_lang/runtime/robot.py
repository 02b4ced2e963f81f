"""The robot library as one Python object, in the language's units (mm, degrees, s, N).

The language's Frames/Robot/Sensors/World native modules wrap a ``Robot``; it talks
to the arm only through ``sim.backend.RobotBackend`` (SI units).

Every motion runs as a sequence of control periods (``period_ms``, 1..28; default
28 ms, the MK-II's ALTER cycle of the paper). A period is

    begin_period: sample the arm and the sensors, write the trace row, run the safety
                  checks (step budget, over-force with one period of prediction);
    the motion computes and sends its command (joint set-point or ALTER twist);
    end_period:   the backend steps one period.

CompMove runs the same steps in its own loop (compmove.py: its readings folded with its law,
without a Sample), through period_checks, period_row_writer and check_force.

Safety stops (OverForce, ContactLost, OutOfReach, JointLimit) leave the arm held and
still (an OverForce after backing off until the load is relieved: docs/safety.md); with
Tolerate(FALSE) they then raise SafetyStop, with Tolerate(TRUE) the motion ends with that
Status. A real-time backend's LinkFault (Overrun, LinkLost), raised by any backend call, is
caught in the public entry points (the motions, the sensor reads, the tare) and stops the run
(link_stop.py).
"""

from __future__ import annotations

import errno
import math
import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from april_lang.runtime import compmove, frames, link_stop, motions, outfile
from april_lang.runtime.approach import ApproachPlanner
from april_lang.runtime.errors import RuntimeFault, SafetyStop
from april_lang.runtime.force_loop import ForceLoop
from april_lang.runtime.trace import RunInfo, Trace, controlled_components
from april_lang.runtime.trace_rows import PeriodRow
from april_lang.runtime.values import (
    IR_SENSORS,
    NO_ECHO,
    Correction,
    Distances,
    EndCond,
    Force,
    Gain,
    Sensor,
    Status,
)
from april_lang.runtime.wrist import ForceReader, ProxReader
from sim.backend import LinkFault, RobotBackend

RATED_LIMIT = (58.8, 58.8, 58.8, 3.92, 3.92, 1.96)  # N, N·m: the sensor's range (docs/contract.md)
RATED = np.array(RATED_LIMIT)
DEFAULT_PERIOD_MS = 28
DEFAULT_STIFFNESS_BOUND = 200.0  # N/mm, for a backend that does not say (max_contact_stiffness)
DEFAULT_SPEED = 50.0  # mm/s
STILL_QD = math.radians(0.02)  # rad/s: "still" after a stop
STOP_MAX = 2.0  # s: longest wait for the arm to come to rest after a stop
# Tare averages this many readings, one per servo tick with the arm held (64 ms at 1 ms):
# readings of one instant share the sim's acceleration jitter (its load reads m·(a − g),
# a averaged over 8 ticks), which leaves ±0.02 N of bias on fx/fy; over 64 ticks ±0.005 N.
# At the peg tip, 145 mm below the sensor, 0.02 N of fy is 0.003 N·m of mx: as much as the
# ball-ended peg's restoring torque 6° off the normal at 5 N (Fig. 4a, docs/paper_examples.md).
TARE_SAMPLES = 64
# The over-force checks (check_force): the raw reading against the sensor's rating, per axis
# of the sensor's own frame, and the compensated wrench against ForceLimit in the force frame.
# A raw component at this fraction of its rating is taken as clipped: the sensor saturates at
# its rating (sim/sensors/force.py), so a reading there says "at least this much".
SATURATED = 0.999
# The rating check's one-period prediction counts from this fraction of the rating on: below it a
# growing raw component is a transient (a corner of the contour, the load's own inertia), not a
# load about to pass the rating (on the rigid contour Table 1(a) at 20 mm/s has the sensor's mx
# jump toward 3.9 N·m in one period while its true peak is 0.79 of it).
PREDICT_FROM = 0.9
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
AXIS_NAMES = ("fx", "fy", "fz", "mx", "my", "mz")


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
    # the Robot's force_cms when cms equals it (the compliance frame is the ForceRef): the
    # period's force is then its trace-frame wrench too, one product fewer per period
    same_as_force: np.ndarray | None = None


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
        self.backend = backend
        self.seed = seed
        self.period_s = period_ms / 1000.0
        self.max_steps = max_steps
        self.trace_sensors = trace_sensors
        self.plot_path = plot_path
        self.snapshot_path = snapshot_path
        self.owns_backend = owns_backend  # close() shuts the backend down too
        self.replay_path = replay_path
        self.program = program  # its file name, for the plot's title and the replay
        self.period_ms = period_ms
        self._plot_temp: str | None = None
        drawn = plot_path or replay_path
        if drawn and not trace_path:  # drawn from a trace, kept beside them
            self._plot_temp = trace_path = outfile.temporary_for(drawn, ".csv")
        # a real-time backend's health goes into each row's link columns (docs/realtime.md)
        link = backend.link_health if backend.link_health() is not None else None
        self.trace = Trace(trace_path, link=link) if trace_path else None
        self.steps = 0
        # the caller sets the APRIL source line of each library call (FILE:LINE in a user module)
        self.source_line: int | str = 0
        self.arm = backend.arm_model()  # the kinematics the arm obeys: motions are planned with it
        self.lower, self.upper = self.arm.lower, self.arm.upper
        self.force_reader = ForceReader(backend)
        self.prox_reader = ProxReader(backend)
        self.sensor_in_flange_mm = frames.from_si(backend.sensor_frame())
        self.tool_mm = frames.null()
        self.force_ref_mm: np.ndarray | None = None  # None: the sensor frame
        self.prox_ref_mm = frames.from_si(backend.gripper_frame())
        self.speed_mm_s = DEFAULT_SPEED
        self.gain_k: Gain | None = None  # None: the default law's (force_loop.py)
        self.correction_c: Correction | None = None  # None: damping.default_correction
        self.tolerating = False
        self.limit = np.array(RATED_LIMIT)
        self.limit_list = list(RATED_LIMIT)  # self.limit as floats, for over_force
        self.last_status = Status.Ok
        self.refused_status = Status.Ok
        self.refused_message = ""
        self.user_objects: dict[str, np.ndarray] = {}
        self.q_set = backend.joint_positions().copy()
        self.force_cms = self.wrench_to(self.sensor_in_flange_mm)
        self.motion = self.context("Idle", self.tool_mm, False)
        self.prev_force: list[float] | None = None  # the last period's over-force wrench
        self.prev_raw: list[float] | None = None  # the last period's raw reading (the rating check)
        # Set by the REPL's Ctrl-C handler (another thread): the next control period stops
        # the arm as a safety stop does and raises RuntimeFault("interrupted").
        self.interrupt = threading.Event()
        # N/mm: the stiffest contact the arm can meet (its wrist sensor and servo in series),
        # the force loop's prior before a touch; and the stiffness the last force motion met
        bound = backend.max_contact_stiffness()
        self.max_contact_stiffness = DEFAULT_STIFFNESS_BOUND if bound is None else float(bound) / 1000.0
        self.contact_stiffness: float | None = None
        # position motions that run into a solid of the cell arrive at a speed the sensor survives
        self.approach = ApproachPlanner(backend, self.max_contact_stiffness * 1000.0, float(RATED[:3].min()))
        self.stop_note: Callable[[], str] | None = None  # set by a running CompMove (safety_stop)
        # where warnings go (the driver points it at standard error, with the program's file)
        self.warning_sink = lambda message: sys.stderr.write(f"warning: line {self.source_line}: {message}\n")
        # called as each motion begins: a paced backend's clock starts again there, since the
        # time between motions is the program's (in the REPL the user's), not a control period's
        self.motion_started: Callable[[], None] | None = None
        try:
            self.tare()
        except SafetyStop:  # the link failed before the program could move: outputs, shutdown
            self.close()
            raise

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
            self._halt_arm(name, "Interrupted", row_written=False)
            self.flush()
            self.motion = self.context("Idle", self.tool_mm, False)
            raise RuntimeFault("interrupted")
        if self.max_steps is not None and self.steps >= self.max_steps:
            self._halt_arm(name, "MaxSteps", row_written=False)
            self.flush()
            raise RuntimeFault(f"the run reached the --max-steps limit of {self.max_steps} control periods")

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

    def wrench_to(self, frame_in_flange: np.ndarray) -> np.ndarray:
        """cMs: the 6×6 taking a sensor-frame wrench to a frame fixed to the flange (mm)."""
        return frames.wrench_transform(frames.inverse(frame_in_flange) @ self.sensor_in_flange_mm)

    def context(self, name: str, frame: np.ndarray, sample_prox: bool) -> MotionContext:
        cms = self.wrench_to(frame)
        same = self.force_cms if np.array_equal(cms, self.force_cms) else None
        return MotionContext(name, frame, sample_prox, cms, same)

    def write_row(self, sample: Sample, name: str, status: str) -> None:
        if self.trace is None:
            return
        sample.pose = sample.flange @ self.motion.frame
        pose = frames.decompose(sample.pose)
        wrench = sample.frame_wrench if sample.frame_wrench is not None else self.motion.cms @ sample.wrench
        self.trace.row(
            sample.t, pose, wrench, sample.ir, sample.us, name, self.source_line, status, np.degrees(sample.q)
        )

    def over_force(self, force: list[float]) -> str | None:
        """A message when a component of the force-frame wrench is over its ForceLimit, or
        will be after one more period growing as it grew in the last one."""
        i = over_limit(force, self.prev_force, self.limit_list, saturating=False)
        if i is None:
            return None
        frame = "sensor frame" if self.force_ref_mm is None else "ForceRef frame"
        before = force[i] if self.prev_force is None else self.prev_force[i]
        return self.over_message(i, force[i], before, frame, "the limit", self.limit_list[i])

    def over_rating(self, raw: list[float]) -> str | None:
        """The same for the raw reading against the sensor's rating, in the sensor's frame."""
        i = over_limit(raw, self.prev_raw, RATED_LIMIT, saturating=True, predict_from=PREDICT_FROM)
        if i is None:
            return None
        before = raw[i] if self.prev_raw is None else self.prev_raw[i]
        return self.over_message(i, raw[i], before, "sensor frame", "the sensor's rating", RATED_LIMIT[i])

    def over_message(self, i: int, value: float, before: float, frame: str, name: str, limit: float) -> str:
        """What an over-force says: on a position motion, that the tool hit something (what,
        when the backend can say), the motion and its line; the component in the frame named,
        and whether it is past the limit or only would be after one more period growing as it
        grew in the last (over_limit's prediction: docs/safety.md)."""
        unit = "N" if i < 3 else "N·m"
        what = f"{AXIS_NAMES[i]} = {value:.2f} {unit} in the {frame}"
        if abs(value) >= limit * SATURATED:
            what += f" at or past {name} {limit:.2f} {unit}"
        else:
            growth = abs(value) - abs(before)
            what += (
                f", up {growth:.2f} {unit} in the last period: one more such would pass {name} "
                f"{limit:.2f} {unit}"
            )
        name = self.motion.name
        if name not in POSITION_MOTIONS:
            return f"over-force: {what}"
        hit = self.backend.touching()
        thing = f"'{hit}'" if hit else "something"
        return f"the tool hit {thing} during {name} (line {self.source_line}): {what}"

    def command_joints(self, q: np.ndarray, qd: np.ndarray) -> None:
        self.q_set = np.array(q, dtype=float)
        self.backend.command_joints(self.q_set, qd)

    def _halt_arm(self, name: str, status: str, row_written: bool) -> None:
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
        sensor_rot, sensor_at = self.sensor_in_flange_mm[:3, :3], self.sensor_in_flange_mm[:3, 3]
        b.hold()  # the set-point back to where the arm is (a position motion's runs ahead of it)
        under = 0.0  # s the load has been under RELIEF_UNDER of its limits
        while waited < RELIEF_MAX:
            sample = self.sample(self.motion.sample_prox or self.trace_sensors, with_qd=False)
            if waited > 0.0:
                self.write_row(sample, name, status)
            force = self.force_cms @ sample.wrench
            assert sample.raw is not None  # sample() keeps the raw reading
            if np.all(np.abs(force) < RELIEF_UNDER * self.limit) and np.all(
                np.abs(sample.raw) < RELIEF_UNDER * RATED
            ):
                if under >= RELIEF_SETTLE - 1e-9:
                    break
                under += self.period_s
            else:
                under = 0.0
            v = -RELIEF_K_V * sample.wrench[:3]
            w = -RELIEF_K_W * sample.wrench[3:]
            v *= min(1.0, RELIEF_MAX_V / max(float(np.linalg.norm(v)), 1e-12))
            w *= min(1.0, RELIEF_MAX_W / max(float(np.linalg.norm(w)), 1e-12))
            rot = sample.flange[:3, :3] @ sensor_rot  # the sensor's axes in the world
            v_world, w_world = rot @ v * frames.MM, rot @ np.radians(w)
            # the flange origin's velocity: the sensor origin's plus ω × (flange − sensor)
            v_flange = v_world + np.cross(w_world, -(sample.flange[:3, :3] @ sensor_at) * frames.MM)
            b.command_cartesian_velocity(np.concatenate([v_flange, w_world]))
            b.step(self.period_s)
            waited += self.period_s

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
        self._halt_arm(self.motion.name, status.name, row_written=True)
        if self.trace is not None:
            self.trace.mark_stop(f"{status.name}: {message}")
        self.last_status = status
        self.flush()
        if not self.tolerating:
            raise SafetyStop(f"{status.name}: {message}", status.name)
        return status

    def refuse(self, status: Status, message: str) -> Status:
        """A motion refused before moving (OutOfReach, JointLimit)."""
        self.last_status = status
        if not self.tolerating:
            self.flush()
            raise SafetyStop(f"{status.name}: {message}", status.name)
        return status

    def solve_ik(self, flange_mm: np.ndarray, q_near: np.ndarray) -> np.ndarray | None:
        result = self.arm.solve(frames.to_si(flange_mm), q_near)
        if result.q is None:
            self.refused_status = Status[result.status]
            self.refused_message = result.message
        return result.q

    def run_motion(self, name: str, frame: np.ndarray, sample_prox: bool, body) -> Status:
        """Run one motion; its Status becomes Status()."""
        self.motion = self.context(name, frame, sample_prox)
        self.prev_force = self.prev_raw = None
        if self.motion_started is not None:
            self.motion_started()
        try:
            status = body()
        except LinkFault as fault:
            link_stop.stop(self, fault)
        except KeyboardInterrupt:
            # Ctrl-C in the REPL: stop the arm safely, keep the trace complete, let the caller report it
            try:
                self._halt_arm(name, "Interrupted", row_written=False)
            except LinkFault:  # the halt's own period late, or the link gone: the interrupt goes on
                link_stop.hold_once(self)
            self.flush()
            self.motion = self.context("Idle", self.tool_mm, False)
            raise
        self.mark_status(status)
        self.last_status = status
        self.motion = self.context("Idle", self.tool_mm, False)
        return status

    def flush(self) -> None:
        if self.trace is not None:
            self.trace.flush()

    def mark_status(self, status: Status) -> None:
        if self.trace is not None:
            self.trace.mark_status(status.name)

    def close(self) -> None:
        """Flush and close the trace, draw the plot and the snapshot when asked, and shut the
        backend down when this Robot made it. Safe to call twice. Each output file is written
        whole or not at all (outfile.py); the first that could not be written is raised, as an
        OSError, after the others and the shutdown were done."""
        errors: list[OSError] = []
        try:
            self.write_outputs(errors)
        finally:  # whatever failed above: no temporary trace left behind, the backend shut down
            if self._plot_temp:
                outfile.discard(self._plot_temp)
                self._plot_temp = None
            if self.owns_backend:
                self.owns_backend = False
                self.backend.close()
        if errors:
            raise errors[0]

    def write_outputs(self, errors: list[OSError]) -> None:
        """The trace, the snapshot, the plot and the replay, each failure appended to errors."""
        if self.trace is not None:
            try:
                self.trace.close()
            except OSError as e:
                errors.append(e)
        if self.snapshot_path:
            path, self.snapshot_path = self.snapshot_path, None
            self.write_output("snapshot", path, self.take_snapshot, errors)
        if self.plot_path and self.trace is not None and not errors:
            from april_lang.runtime.plot import plot_trace

            path, self.plot_path = self.plot_path, None
            info = self.run_info()
            self.write_output("plot", path, lambda temp: plot_trace(self.trace.path, temp, info), errors)
        if self.replay_path and self.trace is not None and not errors:
            from april_lang.runtime.replay import write_replay

            path, self.replay_path = self.replay_path, None
            info = self.run_info()
            make = lambda temp: write_replay(self.trace.path, temp, info)  # noqa: E731
            self.write_output("replay", path, make, errors, ".html")

    def take_snapshot(self, path: str) -> None:
        if self.backend.snapshot(path) is None:
            raise OSError(errno.ENOTSUP, "the robot backend takes no pictures")

    @staticmethod
    def write_output(what: str, path: str, make, errors: list[OSError], suffix: str = ".png") -> None:
        try:
            outfile.write_whole(path, make, suffix=suffix)
        except OSError as e:
            errors.append(OSError(e.errno, f"cannot write the {what} {path}: {e.strerror}"))
        except Exception as e:  # noqa: BLE001 -- a plot library's failure (a bad MPLBACKEND, ...)
            errors.append(OSError(0, f"cannot draw the {what} {path}: {type(e).__name__}: {e}"))

    def run_info(self) -> RunInfo:
        """What the plot and the replay show beside the trace: the run's settings and the
        cell's geometry (when the backend can tell it)."""
        return RunInfo(
            self.program, self.period_ms, self.seed, self.backend.scene(),
            self.backend.objects(), self.backend.equipped().tip, self.arm.dh, self.backend.ir_frames(),
        )  # fmt: skip

    # ================================================================ Robot: motions

    def speed(self, v: float) -> None:
        if not v > 0.0:
            raise RuntimeFault(f"Speed must be positive, not {v}")
        self.speed_mm_s = float(v)

    def _joint_motion_to(self, name: str, q_goal: np.ndarray | None) -> Status:
        if q_goal is None:
            return self.refuse(self.refused_status, self.refused_message)
        return self.run_motion(name, self.tool_mm, False, lambda: motions.joint_motion(self, q_goal, name))

    def move(self, f: np.ndarray) -> Status:
        return self._joint_motion_to("Move", motions.joint_goal_for_tool(self, f))

    def movej(self, *q_deg: float) -> Status:
        q = np.radians(np.array(q_deg, dtype=float))
        if np.any(q < self.lower - 1e-9) or np.any(q > self.upper + 1e-9):
            bad = int(np.argmax((q < self.lower - 1e-9) | (q > self.upper + 1e-9)))
            lo, hi = math.degrees(self.lower[bad]), math.degrees(self.upper[bad])
            return self.refuse(
                Status.JointLimit, f"joint {bad + 1} = {q_deg[bad]:.2f} is outside {lo:.0f} .. {hi:.0f}"
            )
        return self._joint_motion_to("MoveJ", q)

    def ready(self) -> Status:
        return self._joint_motion_to("Ready", self.arm.ready.copy())

    def appro(self, f: np.ndarray, d: float) -> Status:
        return self._joint_motion_to("Appro", motions.joint_goal_for_tool(self, f @ frames.trans(0, 0, -d)))

    def moves(self, f: np.ndarray, name: str = "MoveS") -> Status:
        plan = motions.plan_line(self, np.array(f, dtype=float))
        if plan is None:
            return self.refuse(self.refused_status, self.refused_message)
        return self.run_motion(name, self.tool_mm, False, lambda: motions.line_motion(self, plan, name))

    def depart(self, d: float) -> Status:
        """Back off d mm along the tool's −Z, in a straight line."""
        return self.moves(self.here() @ frames.trans(0, 0, -d), "Depart")

    def delay(self, t: float) -> Status:
        if t < 0.0:
            raise RuntimeFault(f"Delay needs a time >= 0, not {t}")
        return self.run_motion("Delay", self.tool_mm, False, lambda: motions.delay(self, t))

    def here(self) -> np.ndarray:
        try:
            return frames.from_si(self.backend.flange_pose()) @ self.tool_mm
        except LinkFault as fault:
            link_stop.stop(self, fault, "Here")

    def joint(self, i: int) -> float:
        if not 1 <= i <= 6:
            raise RuntimeFault(f"Joint needs 1..6, not {i}")
        try:
            return math.degrees(float(self.backend.joint_positions()[i - 1]))
        except LinkFault as fault:
            link_stop.stop(self, fault, "Joint")

    def tool(self, t: np.ndarray) -> None:
        self.tool_mm = np.array(t, dtype=float)

    # ================================================================ Robot: compliance

    def force_ref(self, f: np.ndarray) -> None:
        self.force_ref_mm = np.array(f, dtype=float)
        self.force_cms = self.wrench_to(self.force_ref_mm)

    def prox_def(self, f: np.ndarray) -> None:
        self.prox_ref_mm = np.array(f, dtype=float)

    def gain(self, g: Gain) -> None:
        """Gain(g): the K of later force motions."""
        self.gain_k = g

    set_gain = gain  # the names the stdlib wrappers use

    def default_gain(self) -> None:
        self.gain_k = None

    def correction(self, c: Correction) -> None:
        """Correction(c): the C of later proximity motions."""
        self.correction_c = c

    set_correction = correction

    def default_correction(self) -> None:
        self.correction_c = None

    def compmove(
        self, sensor: Sensor, ref: np.ndarray, target: np.ndarray, setpoint: Force | Distances, end: EndCond
    ) -> Status:
        if sensor == Sensor.ForceSensor and not isinstance(setpoint, Force):
            raise RuntimeFault("CompMove with ForceSensor needs a FORCE setpoint")
        if sensor == Sensor.ProxSensor and not isinstance(setpoint, Distances):
            raise RuntimeFault("CompMove with ProxSensor needs a DISTANCES setpoint")
        move = compmove.CompMove(self, sensor, np.array(ref, float), np.array(target, float), setpoint, end)
        refused = move.check_reach()
        if refused is not None:
            return self.refuse(*refused)
        prox = sensor == Sensor.ProxSensor or move.needs_prox()
        if self.trace is not None:
            self.trace.setpoint = setpoint  # the trace's setpoint columns
            self.trace.controlled = controlled_components(move.matrix, move.compliant, move.setpoint)
        try:
            if move.force is not None:
                self.stop_note = move.force.gain_note
            return self.run_motion("CompMove", move.ref, prox, move.run)
        finally:
            self.stop_note = None
            if self.trace is not None:
                self.trace.setpoint = self.trace.controlled = None
            if move.force is not None:
                self.learn_contact(move.force)

    def learn_contact(self, force: ForceLoop) -> None:
        """Keep the stiffness a force motion learnt of its contact, for StableGain. (The
        friction angle is not kept: the next motion may slide on another material, and a
        wrong angle tilts the feed-forward; each motion learns its own.)"""
        if force.estimate.known:
            self.contact_stiffness = force.estimate.value

    def warn(self, message: str) -> None:
        self.warning_sink(message)

    def stable_gain(self, axis: int) -> float:
        """StableGain(a): the gain the loop model advises on axis a for the contact the last
        force motion met (before any, the stiffest the arm can meet), at this period: on a
        translational axis the default K's own value there, on a rotational one the gain about
        the force frame's axis (ForceRef; the sensor frame before any) of rotational_advice.py."""
        from april_lang.runtime import rotational_advice, stability

        stiffness = self.contact_stiffness or self.max_contact_stiffness
        if axis >= 3:
            ref = self.sensor_in_flange_mm if self.force_ref_mm is None else self.force_ref_mm
            return rotational_advice.advised_gain(self, ref, axis, stiffness)
        return stability.advised_gain(stability.loop_parameters(self), stiffness)

    def status(self) -> Status:
        return self.last_status

    def tolerate(self, on: bool) -> None:
        self.tolerating = bool(on)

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
        self.limit = np.where(np.isnan(values), RATED, np.abs(values))
        self.limit_list = self.limit.tolist()

    # ================================================================ Sensors

    def read_force(self) -> Force:
        try:
            s = self.sample(False)
        except LinkFault as fault:
            link_stop.stop(self, fault, "ReadForce")
        return Force(tuple(float(v) for v in self.force_cms @ s.wrench))

    def read_prox(self) -> Distances:
        try:
            d = self.prox_reader.distances(self.backend.read_ir())
        except LinkFault as fault:
            link_stop.stop(self, fault, "ReadProx")
        return Distances(tuple(float(v) for v in d))

    def ultrasound(self) -> float:
        try:
            u = self.backend.read_ultrasound()
        except LinkFault as fault:
            link_stop.stop(self, fault, "Ultrasound")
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
            self.force_reader.tare(np.mean(raws, axis=0), b.flange_pose())
        except LinkFault as fault:
            link_stop.stop(self, fault, "Tare")

    def surface(self, name: str) -> None:
        known = self.backend.ir_materials()
        if name not in known:
            raise RuntimeFault(f"unknown surface '{name}'; known: {', '.join(known)}")
        self.prox_reader.set_surface(name)

    # ================================================================ World

    def objects(self) -> dict[str, np.ndarray]:
        out = {name: frames.from_si(f) for name, f in self.backend.objects().items()}
        out.update(self.user_objects)
        return out

    def obj(self, name: str) -> np.ndarray:
        known = self.objects()
        if name not in known:
            raise RuntimeFault(f"unknown object '{name}'; known: {', '.join(sorted(known))}")
        return known[name].copy()

    def def_object(self, name: str, f: np.ndarray) -> None:
        self.user_objects[name] = np.array(f, dtype=float)

    def equip(self, name: str) -> None:
        known = self.backend.tools()
        if name not in known:
            raise RuntimeFault(f"unknown tool '{name}'; known: {', '.join(sorted(known))}")
        self.force_reader.equip(self.backend.equip(name))

    def peg_tip(self) -> np.ndarray:
        return frames.from_si(self.backend.equipped().tip)

    def tool_ref(self) -> np.ndarray:
        return frames.from_si(self.backend.gripper_frame())


def over_limit(
    now: list[float], before: list[float] | None, limits, saturating: bool, predict_from: float = 0.0
) -> int | None:
    """The first component over its limit now, or that will be after one more period growing as
    it grew in the last one; None when none is. ``before`` None: the first period of a motion,
    which has no trend yet and is not stopped for a load it starts with. A component that is
    shrinking is not stopped either, over or not: a motion that relieves the load may go on (a
    Depart after a tolerated stop). ``saturating``: a component at SATURATED of its limit reads
    clipped and counts as over while it is not shrinking; ``predict_from``: the prediction counts
    only for a component at that fraction of its limit or more."""
    f0, f1, f2, f3, f4, f5 = now
    p0, p1, p2, p3, p4, p5 = now if before is None else before  # no growth yet
    l0, l1, l2, l3, l4, l5 = limits
    # all twelve bounds at once first, unrolled: this runs every period, mostly far below
    if (
        abs(f0) < l0 * SATURATED
        and abs(f1) < l1 * SATURATED
        and abs(f2) < l2 * SATURATED
        and abs(f3) < l3 * SATURATED
        and abs(f4) < l4 * SATURATED
        and abs(f5) < l5 * SATURATED
        and abs(2.0 * f0 - p0) <= l0
        and abs(2.0 * f1 - p1) <= l1
        and abs(2.0 * f2 - p2) <= l2
        and abs(2.0 * f3 - p3) <= l3
        and abs(2.0 * f4 - p4) <= l4
        and abs(2.0 * f5 - p5) <= l5
    ):
        return None
    if before is None:
        return None
    for i, (f, p, limit) in enumerate(zip(now, before, limits, strict=True)):
        if abs(f) < abs(p):
            continue  # shrinking
        over = abs(f) >= limit * SATURATED if saturating else abs(f) > limit
        if over or (abs(2.0 * f - p) > limit and abs(f) >= predict_from * limit):
            return i
    return None


__all__ = ["Robot", "Sample", "IR_SENSORS"]
