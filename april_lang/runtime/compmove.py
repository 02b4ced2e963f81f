"""CompMove: the guarded and compliant motion of the paper, one control period at a time.

Each period (SPEC §3, paper §3.2):
  1. read the wrist sensor (gravity load and tare removed) or the IR sensors;
  2. Fc = cMs·Fs, the wrench in the compliance frame (fixed to the end effector);
  3. ΔẊc = K·(Fd − Fc) or C·(Dd − Dc), Und components left out (damping.py);
  4. Ẋd: Speed toward the target on the non-compliant axes, in the compliance frame;
  5. Ẋc = Ẋd + ΔẊc, taken to the world by rQc and moved from the compliance frame's
     origin to the flange's, sent on the ALTER channel (command_cartesian_velocity).
Before that, each period checks the end condition and the safety conditions:
over-force (in Robot.begin_period), contact loss, joint limits.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from april_lang.runtime import damping, frames
from april_lang.runtime.values import (
    NO_ECHO,
    After,
    Distances,
    DistBelow,
    Either,
    EndCond,
    Force,
    ForceAbove,
    Reached,
    Sensor,
    Status,
)

if TYPE_CHECKING:
    from april_lang.runtime.robot import Robot, Sample

REACHED_MM = 0.5  # Reached(axis): within 0.5 mm (translational axes) ...
REACHED_DEG = 0.5  # ... or 0.5° (rotational axes) of the target's coordinate
CONTACT_MADE = 0.5  # contact is made when |f| reaches half the setpoint on a setpoint axis
CONTACT_GONE = 0.2  # ... and lost when every such |f| stays below a fifth of it (or 0.5 N)
CONTACT_GONE_MIN = 0.5  # N (N·m)
CONTACT_LOSS_TIME = 0.5  # s the force must stay gone before ContactLost
# The commanded flange twist follows the control law's through a first-order filter, tick by
# tick. The wrist sensor feels the load's inertia (0.8 kg: 1 m/s² reads as 0.8 N); without the
# filter a velocity step in one tick reads as a spike of tens of newtons, and at a 1 ms period
# the loop through that inertial reading has gain k·m/tick = 3.2: unstable. With τ = 20 ms
# that gain is k·m/τ = 0.16, and a 20 mm/s start reads as 0.8 N at most.
TWIST_SMOOTHING = 0.020  # s
JOINT_MARGIN = np.radians(1.0)  # JointLimit when a joint comes this close to a limit, moving toward it


# Fig. 2b as the cell lays it out: RF on the right (−y of the flange), LF on the left, at the
# finger tips. Used when the backend does not publish its IR layout (ir_frames()).
DEFAULT_RF_IN_FLANGE = np.array([0.0, -12.5, 200.0])
DEFAULT_LF_IN_FLANGE = np.array([0.0, 12.5, 200.0])


def rf_side(robot: Robot, ref: np.ndarray) -> float:
    """Sign of RF's y relative to LF's in the compliance frame ref (relative to the flange, mm)."""
    layout = getattr(robot.backend, "ir_frames", None)
    if callable(layout):
        poses = layout()
        rf, lf = poses["RF"][:3, 3] / frames.MM, poses["LF"][:3, 3] / frames.MM
    else:
        rf, lf = DEFAULT_RF_IN_FLANGE, DEFAULT_LF_IN_FLANGE
    inv = frames.inverse(ref)
    y_rf = (inv[:3, :3] @ rf + inv[:3, 3])[1]
    y_lf = (inv[:3, :3] @ lf + inv[:3, 3])[1]
    return 1.0 if y_rf > y_lf else -1.0


def flange_twist_matrix(ref: np.ndarray) -> np.ndarray:
    """6×6: a compliance-frame twist (mm/s, deg/s, its own axes) -> the twist of the flange
    origin in the same axes, SI: v_f = v_c + ω × r, r the flange origin in the compliance
    frame. Constant during a motion, since the compliance frame is fixed to the flange."""
    r = -(ref[:3, :3].T @ ref[:3, 3]) * frames.MM
    shift = np.eye(6)
    shift[:3, 3:] = -frames.skew(r)  # ω × r = −r × ω
    return shift * frames.TWIST_TO_SI[None, :]


def flange_twist(pose: np.ndarray, ref: np.ndarray, xc: np.ndarray) -> np.ndarray:
    """rQc: a twist of the compliance frame (mm/s, deg/s, its own axes) as the world-axes
    twist of the flange origin in SI, which the ALTER channel takes. ``pose`` is the
    compliance frame in the world and ``ref`` the compliance frame relative to the flange (mm)."""
    return rotate_twist(pose[:3, :3], flange_twist_matrix(ref) @ xc)


def rotate_twist(rot: np.ndarray, twist: np.ndarray) -> np.ndarray:
    """(rot·v, rot·ω), as the rows of one product (the same numbers as rot @ [v ω], fewer calls)."""
    return (twist.reshape(2, 3) @ rot.T).reshape(6)


def needs_ir(end: EndCond) -> bool:
    if isinstance(end, DistBelow):
        return True
    if isinstance(end, Either):
        return needs_ir(end.first) or needs_ir(end.second)
    return False


class CompMove:
    def __init__(
        self,
        robot: Robot,
        sensor: Sensor,
        ref: np.ndarray,
        target: np.ndarray,
        setpoint: Force | Distances,
        end: EndCond,
    ):
        self.robot = robot
        self.sensor = sensor
        self.ref = ref
        self.target = target
        self.target_pos, self.target_rot = target[:3, 3], target[:3, :3]  # views, sliced once
        self.end = end
        self.setpoint = setpoint.array()
        if sensor == Sensor.ForceSensor:
            self.matrix = robot.gain_k.matrix() if robot.gain_k else damping.default_gain(self.setpoint)
        else:
            self.matrix = (
                robot.correction_c.matrix()
                if robot.correction_c
                else damping.default_correction(rf_side(robot, ref))
            )
        self.compliant = damping.compliant_axes(self.matrix, self.setpoint)
        self.law, self.setpoint0 = damping.masked(self.matrix, self.setpoint)
        self.to_flange = flange_twist_matrix(ref)
        contact = ~np.isnan(self.setpoint) & (np.nan_to_num(self.setpoint) != 0.0) & self.compliant
        self.contact_axes = [int(i) for i in np.flatnonzero(contact)] if sensor == Sensor.ForceSensor else []
        self.contact_need = [CONTACT_MADE * abs(self.setpoint[i]) for i in self.contact_axes]
        self.contact_gone = [
            max(CONTACT_GONE * abs(self.setpoint[i]), CONTACT_GONE_MIN) for i in self.contact_axes
        ]
        self.contact_rows = list(zip(self.contact_axes, self.contact_need, self.contact_gone, strict=True))
        self.joint_low = robot.lower + JOINT_MARGIN
        self.joint_high = robot.upper - JOINT_MARGIN
        self.joint_low_list, self.joint_high_list = self.joint_low.tolist(), self.joint_high.tolist()
        self.contact_made = False
        self.gone_for = 0.0
        self.elapsed = 0.0
        self.twist = np.zeros(6)  # the flange twist commanded now (world axes, SI)
        self.accel = np.zeros(6)  # its change per second over the last tick
        # set by run: the servo tick, the filter's gain per tick, the ALTER channel
        self.tick = self.twist_gain = 0.0
        self.command = robot.backend.command_cartesian_velocity
        tool = robot.force_reader.tool
        sensor = robot.sensor_in_flange_mm
        self.load_mass, self.load_com = tool.mass, tool.com
        self.load_com_list = [float(c) for c in tool.com]
        self.com_in_flange = sensor[:3, 3] * frames.MM + sensor[:3, :3] @ tool.com  # m
        self.sensor_rot_t = sensor[:3, :3].T

    def check_reach(self) -> tuple[Status, str] | None:
        """OutOfReach / JointLimit for the target, before moving."""
        flange_goal = self.target @ frames.inverse(self.ref)
        if self.robot.solve_ik(flange_goal, self.robot.q_set) is None:
            return self.robot.refused_status, "CompMove target: " + self.robot.refused_message
        return None

    def needs_prox(self) -> bool:
        return needs_ir(self.end)

    # ---------------------------------------------------------------- the loop

    def run(self) -> Status:
        robot = self.robot
        ref, cms, to_flange = self.ref, robot.motion.cms, self.to_flange
        period, backend = robot.period_s, robot.backend
        tick = backend.tick
        ticks = max(1, int(round(period / tick)))  # as Robot.end_period_interpolated steps
        self.tick, self.twist_gain = tick, min(1.0, tick / TWIST_SMOOTHING)
        self.command = backend.command_cartesian_velocity
        while True:
            sample = robot.begin_period("CompMove")
            if sample.stop is not None:
                return sample.stop
            # the compliance frame in the world, mm (the trace row has made it already if on)
            pose = sample.pose if sample.pose is not None else sample.flange @ ref
            # cMs·Fs (the trace frame is the compliance frame), less the load's inertia
            fc = sample.frame_wrench - cms @ self.inertial_wrench(sample.flange)
            error = self.target_error(pose)
            safety = self.safety(sample, fc)
            if safety is not None:
                return robot.safety_stop(*safety)
            ended = self.ended(self.end, error, fc, sample)
            if ended is not None:
                robot.backend.hold()
                robot.q_set = sample.q.copy()
                return ended
            goal = rotate_twist(pose[:3, :3], to_flange @ self.velocity(fc, error, sample))
            # Robot.end_period_interpolated, inlined: the twist filter's ticks for one period
            robot.steps += 1
            for _ in range(ticks):
                self.ramp_twist(goal)
                backend.step(tick)
            self.elapsed += period

    def ramp_twist(self, goal: np.ndarray) -> None:
        """One tick of the commanded twist's first-order filter toward goal."""
        step = self.twist_gain * (goal - self.twist)
        self.twist = self.twist + step
        self.accel = step / self.tick  # the flange's commanded acceleration during this tick
        self.command(self.twist)

    def inertial_wrench(self, flange_mm: np.ndarray) -> np.ndarray:
        """What the load's own acceleration adds to the reading (sensor frame), from the
        acceleration this controller commanded in the last tick: the load as a point mass
        at its centre of mass, f = m·a_com, m = com × f (the sensor reads m·(a − g)).
        a_com = a + α × r; the centripetal ω × (ω × r) is left out (< 0.04 N at 30°/s)."""
        # the cross products and sums in plain floats (this runs every period)
        rot_f = flange_mm[:3, :3]
        a0, a1, a2, b0, b1, b2 = self.accel.tolist()
        r0, r1, r2 = (rot_f @ self.com_in_flange).tolist()
        a_com = np.array([a0 + (b1 * r2 - b2 * r1), a1 + (b2 * r0 - b0 * r2), a2 + (b0 * r1 - b1 * r0)])
        m = self.load_mass
        f0, f1, f2 = (self.sensor_rot_t @ (rot_f.T @ a_com)).tolist()
        f0, f1, f2 = m * f0, m * f1, m * f2
        c0, c1, c2 = self.load_com_list
        return np.array([f0, f1, f2, c1 * f2 - c2 * f1, c2 * f0 - c0 * f2, c0 * f1 - c1 * f0])

    def target_error(self, pose: np.ndarray) -> np.ndarray:
        """The target relative to the compliance frame: (x, y, z mm, rotation vector deg)."""
        rot_t = pose[:3, :3].T
        position = rot_t @ (self.target_pos - pose[:3, 3])
        # the rotation taking the compliance frame to the target's, in the compliance frame's axes
        turn = frames.rotation_vector_list(rot_t @ self.target_rot, frames.DEG)
        return np.array(position.tolist() + turn)

    def velocity(self, fc: np.ndarray, error: np.ndarray, sample: Sample) -> np.ndarray:
        """Ẋc = Ẋd + ΔẊc in the compliance frame (mm/s, deg/s)."""
        if self.sensor == Sensor.ForceSensor:
            correction = self.law @ (self.setpoint0 - fc)  # damping.force_correction, Und masked once
        else:
            assert sample.ir is not None
            seen = np.minimum(sample.ir, self.robot.prox_reader.max_range_mm)  # no echo: end of range
            correction = self.law @ (self.setpoint0 - seen)
        nominal = damping.nominal_velocity(error, self.compliant, self.robot.speed_mm_s)
        return nominal + damping.clamp_correction(correction)

    # ---------------------------------------------------------------- conditions

    def ended(self, end: EndCond, error: np.ndarray, fc: np.ndarray, sample: Sample) -> Status | None:
        if isinstance(end, Reached):
            tol = REACHED_MM if end.axis < 3 else REACHED_DEG
            return Status.EndReached if abs(error[end.axis]) <= tol else None
        if isinstance(end, ForceAbove):
            return Status.EndForce if abs(fc[end.axis]) >= end.force else None
        if isinstance(end, DistBelow):
            d = sample.ir[end.sensor] if sample.ir is not None else NO_ECHO
            return Status.EndDistance if d < NO_ECHO and d <= end.distance else None
        if isinstance(end, After):
            return Status.EndTime if self.elapsed >= end.seconds - 1e-9 else None
        if isinstance(end, Either):
            return self.ended(end.first, error, fc, sample) or self.ended(end.second, error, fc, sample)
        raise TypeError(f"not an end condition: {end!r}")

    def safety(self, sample: Sample, fc: np.ndarray) -> tuple[Status, str] | None:
        robot = self.robot
        if self.contact_axes:
            fcl = fc.tolist()
            made, gone = False, True  # in plain loops: this runs every period
            for i, need, low in self.contact_rows:
                fi = abs(fcl[i])
                made = made or fi >= need
                gone = gone and fi < low
            if made:
                self.contact_made = True
            if self.contact_made and gone:
                self.gone_for += robot.period_s
                if self.gone_for >= CONTACT_LOSS_TIME:
                    return Status.ContactLost, f"the contact force stayed near zero for {self.gone_for:.2f} s"
            else:
                self.gone_for = 0.0
        # in plain floats first: most periods are nowhere near a limit
        for qi, lo, hi in zip(sample.q.tolist(), self.joint_low_list, self.joint_high_list, strict=True):
            if qi < lo or qi > hi:
                return self.joint_limit(sample)
        return None

    def joint_limit(self, sample: Sample) -> tuple[Status, str] | None:
        """JointLimit when a joint past its margin is moving further toward its limit."""
        q = sample.q
        # this period's velocities (the run samples them only here; nothing has stepped since)
        qd = sample.qd if sample.qd is not None else self.robot.backend.joint_velocities()
        near = ((q < self.joint_low) & (qd < 0.0)) | ((q > self.joint_high) & (qd > 0.0))
        if near.any():
            j = int(np.argmax(near))
            return Status.JointLimit, f"joint {j + 1} reached its limit at {np.degrees(q[j]):.1f} degrees"
        return None
