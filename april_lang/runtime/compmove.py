"""CompMove: the guarded and compliant motion of the paper, one control period at a time.

Each period (docs/reference.md, paper §3.2):
  1. read the wrist sensor (gravity load and tare removed) or the IR sensors;
  2. Fc = cMs·Fs, the wrench in the compliance frame (fixed to the end effector);
  3. ΔẊc = K·(Fd − Fc) or C·(Dd − Dc), Und components left out (damping.py);
  4. Ẋd: Speed toward the target on the non-compliant axes, in the compliance frame;
  5. Ẋc = Ẋd + ΔẊc, taken to the world by rQc and moved from the compliance frame's
     origin to the flange's, sent on the ALTER channel (command_cartesian_velocity).
Before that, each period checks the end condition and the safety conditions:
over-force (Controller.check_force), contact loss, joint limits.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from april_lang.runtime import damping, frames, stability, stall
from april_lang.runtime.approach import LineCap
from april_lang.runtime.force_loop import ForceLoop
from april_lang.runtime.proximity_bounds import CorrectionBounds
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
    from april_lang.runtime.controller import Controller

REACHED_MM = 0.5  # Reached(axis): within 0.5 mm (translational axes) ...
REACHED_DEG = 0.5  # ... or 0.5° (rotational axes) of the target's coordinate
# ContactLost once the contact, made, has been gone this long: the time gone adds up, and
# drains at half that rate while in contact, so that a contact made and broken over and
# over (gone a third of the time or more) ends as lost too.
CONTACT_LOSS_TIME = 0.5  # s
# The commanded flange twist follows the control law's through a first-order filter, tick by
# tick. The wrist sensor feels the load's inertia (0.8 kg: 1 m/s² reads as 0.8 N); without the
# filter a velocity step in one tick reads as a spike of tens of newtons, and at a 1 ms period
# the loop through that inertial reading has gain k·m/tick = 3.2: unstable. With τ = 20 ms
# that gain is k·m/τ = 0.16, and a 20 mm/s start reads as 0.8 N at most.
TWIST_SMOOTHING = stability.TWIST_FILTER_TIME  # s
JOINT_MARGIN = np.radians(1.0)  # JointLimit when a joint comes this close to a limit, moving toward it


def rf_side(robot: Controller, ref: np.ndarray) -> float:
    """Sign of RF's y relative to LF's in the compliance frame ref (relative to the flange, mm)."""
    poses = robot.backend.ir_frames()
    rf, lf = poses["RF"][:3, 3] / frames.MM, poses["LF"][:3, 3] / frames.MM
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


ZERO_TWIST = [0.0] * 6


class CompMove:
    def __init__(
        self,
        robot: Controller,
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
        # the rows of (Rt·Rrᵀ | pt), floats for target_error
        self.target_rows = np.hstack([target[:3, :3] @ ref[:3, :3].T, target[:3, 3:]]).tolist()
        self.ref_inverse_rows = frames.inverse(ref)[:3].tolist()
        self.end = end
        self.stall = stall.watch(end)  # None: the end condition ends by itself (After)
        self.setpoint = setpoint.array()
        self.force: ForceLoop | None = None
        if sensor == Sensor.ForceSensor:
            user = robot.gain_k.matrix() if robot.gain_k else None
            self.force = ForceLoop(robot, self.setpoint, ref, user)
            self.matrix = self.force.matrix
            self.compliant = np.array(self.force.compliant)
        else:
            self.matrix = (
                robot.correction_c.matrix()
                if robot.correction_c
                else damping.default_correction(rf_side(robot, ref))
            )
            self.compliant = damping.compliant_axes(self.matrix, self.setpoint)
            self.law, self.setpoint0 = damping.masked(self.matrix, self.setpoint)  # C, Und left out
        # the default C's bounds (proximity_bounds.py); a program's own C is the paper's law
        self.prox_bounds = (
            None if sensor == Sensor.ForceSensor or robot.correction_c else CorrectionBounds(robot.period_s)
        )
        self.free = (~self.compliant).tolist()  # the axes the nominal velocity drives
        self.to_flange = flange_twist_matrix(ref)
        self.joint_low = robot.lower + JOINT_MARGIN
        self.joint_high = robot.upper - JOINT_MARGIN
        self.joint_low_list, self.joint_high_list = self.joint_low.tolist(), self.joint_high.tolist()
        self.gone_for = 0.0
        self.elapsed = 0.0
        self.twist = [0.0] * 6  # the flange twist commanded now (world axes, SI)
        # the commanded acceleration the load's inertia is worked from: the twist's mean change
        # per second over the last `window` ticks, the span over which the wrist sensor's
        # reading averages the load's acceleration (RobotBackend.inertia_window; set by run)
        self.accel = [0.0] * 6
        self.window = 1
        self.recent = [[0.0] * 6]  # the twists commanded in the last `window` ticks, a ring
        self.slot = 0  # where the oldest of them is
        # set by run: the servo tick, the filter's gain per tick, the ALTER channel
        self.tick = self.twist_gain = 0.0
        self.command = robot.backend.command_cartesian_velocity
        tool = robot.force_reader.tool
        in_flange = robot.sensor_in_flange_mm
        self.load_mass, self.load_com = tool.mass, tool.com
        self.com_in_flange = in_flange[:3, 3] * frames.MM + in_flange[:3, :3] @ tool.com  # m
        self.sensor_rot_t = in_flange[:3, :3].T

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
        """The period loop. Each period: read the flange pose, the wrist sensor (and the IR
        sensors when asked) and the joints; the trace row; over-force; the wrench products
        of one period as one matrix product (period_matrix); contact loss and joint limits;
        the end condition; the law; the twist filter's ticks. In plain floats elsewhere:
        numpy's per-call cost dominates on 3- and 6-vectors."""
        robot, backend = self.robot, self.robot.backend
        period, tick = robot.period_s, backend.tick
        ticks = max(1, int(round(period / tick)))  # as Controller.end_period_interpolated steps
        self.tick, self.twist_gain = tick, min(1.0, tick / TWIST_SMOOTHING)
        self.command = backend.command_cartesian_velocity
        window = backend.inertia_window()
        self.window = 1 if window is None else max(1, int(round(window / tick)))
        self.recent, self.slot = [[0.0] * 6 for _ in range(self.window)], 0  # from rest
        matrix = self.period_matrix()
        # the compliance-frame twist -> the flange's, in flange axes (rotated to the world below)
        to_flange = frames.twist_rotation(self.ref[:3, :3]) @ self.to_flange
        with_prox = robot.motion.sample_prox or robot.trace_sensors
        read_force, joints, flange_pose = backend.read_force, backend.joint_positions, backend.flange_pose
        ir = us = None
        interrupt = robot.interrupt
        line_cap, tip = self.approach_cap()
        write_row = robot.period_row_writer("CompMove")  # the trace's, None without one
        while True:
            if interrupt.is_set() or robot.max_steps is not None:  # the checks' cheap test first
                robot.period_checks("CompMove")
            flange_m = flange_pose()
            raw = read_force()
            if with_prox:
                ir, us = robot.sample_prox()
            q = joints()
            if write_row is not None:
                write_row(flange_m, raw, q, ir, us)
            rows = flange_m.tolist()
            self.accel = self.mean_acceleration()
            out = matrix.dot(np.array(raw.tolist() + self.period_inputs(rows))).tolist()
            stop = robot.check_force(out[:6], raw)
            if stop is not None:
                return stop
            fc = out[6:12]  # Fc = cMs·Fs less the load's inertia
            error = self.target_error(rows)
            touching, broke = self.force.contact(fc) if self.force is not None else (False, False)
            safety = self.safety(touching, q)
            if safety is not None:
                return robot.safety_stop(*safety)
            nominal = damping.nominal_velocity(error, self.free, robot.speed_mm_s)
            if line_cap is not None:  # running into a solid: at the speed it may be met at
                speed = (nominal[0] ** 2 + nominal[1] ** 2 + nominal[2] ** 2) ** 0.5 * frames.MM
                slower = line_cap.limit(flange_m, tip, speed)
                nominal = nominal if slower == 1.0 else [v * slower for v in nominal]
            if self.force is not None:
                nominal = self.force.pace(nominal, flange_m)
                seen = self.force.watch(out[12:18], broke)
                if seen is not None:
                    return robot.safety_stop(Status.Unstable, self.force.unstable_message(seen))
            ended = self.ended(self.end, error, fc, ir)
            if ended is not None:
                backend.hold()
                robot.q_set = q.copy()
                return ended
            if self.stall is not None:  # an end condition that cannot come (stall.py)
                stalled = self.stall.period(self.elapsed, rows, error, fc, ir)
                if stalled is not None:
                    return robot.safety_stop(Status.Stalled, stalled)
            if self.force is not None:
                feedforward = self.force.observe(fc, flange_m, rows, nominal)
                correction = self.force.correction(fc)
            else:
                feedforward, correction = ZERO_TWIST, self.proximity_correction(ir)
            xc = self.velocity(nominal, feedforward, correction)
            goal = self.to_world(rows, to_flange.dot(np.array(xc)).tolist())
            robot.steps += 1
            for _ in range(ticks):  # Controller.end_period_interpolated, inlined: the filter's ticks
                self.ramp_twist(goal)
                backend.step(tick)
            self.elapsed += period

    def approach_cap(self) -> tuple[LineCap | None, np.ndarray]:
        """The cap on the nominal velocity of a motion whose tip runs into a solid of the cell
        (approach.py), and the tip in the flange (homogeneous, m)."""
        robot, backend = self.robot, self.robot.backend
        tip = np.asarray(backend.equipped().tip)
        start = (backend.flange_pose() @ tip)[:3, 3]
        goal = (frames.to_si(self.target @ frames.inverse(self.ref)) @ tip)[:3, 3]
        cap = robot.approach.plan_line(start, goal, backend.joint_positions(), robot.speed_mm_s * frames.MM)
        return cap, tip[:, 3]

    def period_matrix(self) -> np.ndarray:
        """The period's linear part as one 18×16 matrix, for the inputs (raw reading, z, a_f,
        α_f, 1) of period_inputs: rows 0-5 the compensated wrench in the force frame
        (over-force), rows 6-11 Fc = cMs·(Fs − inertial), rows 12-17 cMs·Fs, what the sensor
        reads in the compliance frame, the load's inertia and all (the trace's wrench, which
        the stability guard watches: an arm shaking in contact shows in it first). The maps
        are constant during the motion (the frames are fixed to the flange; the tool and its
        tare do not change while it runs); folding them moves only the rounding. The law
        itself, whose K may follow the contact, is the force loop's (force_loop.py,
        damping.force_correction)."""
        reader = self.robot.force_reader
        bias = reader.bias[:, None]
        load = reader.load_matrix()
        plain = np.hstack([np.eye(6), -load, np.zeros((6, 6)), -bias])  # Fs = raw − L·z − bias
        fs = np.hstack([np.eye(6), -load, -self.inertial_matrix(), -bias])  # Fs less the inertia
        fc = self.robot.motion.cms @ fs
        return np.vstack([self.robot.force_cms @ plain, fc, self.robot.motion.cms @ plain])

    def period_inputs(self, rows: list[list[float]]) -> list[float]:
        """The period's inputs after the reading: z, the world's +Z in flange axes (the
        gravity load), the commanded acceleration (a, α) of self.accel in flange axes (the
        inertial wrench), and 1 (the constant terms); ``rows`` the flange pose's, m."""
        (r00, r01, r02, _), (r10, r11, r12, _), (r20, r21, r22, _), _ = rows
        a0, a1, a2, b0, b1, b2 = self.accel
        return [
            r20,
            r21,
            r22,
            r00 * a0 + r10 * a1 + r20 * a2,
            r01 * a0 + r11 * a1 + r21 * a2,
            r02 * a0 + r12 * a1 + r22 * a2,
            r00 * b0 + r10 * b1 + r20 * b2,
            r01 * b0 + r11 * b1 + r21 * b2,
            r02 * b0 + r12 * b1 + r22 * b2,
            1.0,
        ]

    def inertial_matrix(self) -> np.ndarray:
        """6×6: the flange's acceleration (a, α) in flange axes -> what the load's own
        acceleration adds to the reading (sensor frame), the load as a point mass at its
        centre of mass: f = m·a_com, m = com × f (the sensor reads m·(a − g)), a_com = a + α × r
        with r the com from the flange origin (m). The acceleration is what the controller
        commanded (mean_acceleration); the centripetal ω × (ω × r) is left out (< 0.04 N at
        30°/s)."""
        rs_t = self.sensor_rot_t  # flange axes -> sensor axes
        at_com = np.hstack([np.eye(3), -frames.skew(self.com_in_flange)])  # a + α × r = a − r × α
        return self.load_mass * np.vstack([rs_t, frames.skew(self.load_com) @ rs_t]) @ at_com

    def target_error(self, rows: list[list[float]]) -> list[float]:
        """The target relative to the compliance frame: (x, y, z mm, rotation vector deg), from
        the flange pose's rows (m). With the compliance frame P = Rf·Rr, p = Rf·pr + pf, that is
        Pᵀ(pt − p) = Rrᵀ·Rfᵀ(pt − pf) − Rrᵀpr and rotvec(PᵀRt) = Rrᵀ·rotvec(Rfᵀ·Rt·Rrᵀ) (PᵀRt is
        Rrᵀ(Rfᵀ·Rt·Rrᵀ)Rr, and a rotation vector turns with its frame): in plain floats."""
        (r00, r01, r02, x), (r10, r11, r12, y), (r20, r21, r22, z), _ = rows
        (t00, t01, t02, d0), (t10, t11, t12, d1), (t20, t21, t22, d2) = self.target_rows  # Rt·Rrᵀ | pt
        d0, d1, d2 = d0 - x / frames.MM, d1 - y / frames.MM, d2 - z / frames.MM
        e0, e1, e2 = (
            r00 * d0 + r10 * d1 + r20 * d2,
            r01 * d0 + r11 * d1 + r21 * d2,
            r02 * d0 + r12 * d1 + r22 * d2,
        )
        u0, u1, u2 = frames.rotation_vector_rows(
            [
                [
                    r00 * t00 + r10 * t10 + r20 * t20,
                    r00 * t01 + r10 * t11 + r20 * t21,
                    r00 * t02 + r10 * t12 + r20 * t22,
                ],
                [
                    r01 * t00 + r11 * t10 + r21 * t20,
                    r01 * t01 + r11 * t11 + r21 * t21,
                    r01 * t02 + r11 * t12 + r21 * t22,
                ],
                [
                    r02 * t00 + r12 * t10 + r22 * t20,
                    r02 * t01 + r12 * t11 + r22 * t21,
                    r02 * t02 + r12 * t12 + r22 * t22,
                ],
            ],
            frames.DEG,
        )
        (a00, a01, a02, c0), (a10, a11, a12, c1), (a20, a21, a22, c2) = self.ref_inverse_rows
        return [
            a00 * e0 + a01 * e1 + a02 * e2 + c0,
            a10 * e0 + a11 * e1 + a12 * e2 + c1,
            a20 * e0 + a21 * e1 + a22 * e2 + c2,
            a00 * u0 + a01 * u1 + a02 * u2,
            a10 * u0 + a11 * u1 + a12 * u2,
            a20 * u0 + a21 * u1 + a22 * u2,
        ]

    def proximity_correction(self, ir: np.ndarray | None) -> list[float]:
        """C·(Dd − Dc) with Und left out; no echo counts as the end of the range; the default C's
        change per second bounded (proximity_bounds.py)."""
        assert ir is not None
        seen = np.minimum(ir, self.robot.prox_reader.max_range_mm)
        dx = (self.law @ (self.setpoint0 - seen)).tolist()
        return dx if self.prox_bounds is None else self.prox_bounds.bound(dx)

    @staticmethod
    def velocity(nominal: list[float], feedforward: list[float], correction: list[float]) -> list[float]:
        """Ẋc = Ẋd + ΔẊc in the compliance frame (mm/s, deg/s), ΔẊc bounded; the default law's
        tangent feed-forward goes with the nominal velocity Ẋd."""
        n0, n1, n2, n3, n4, n5 = nominal
        f0, f1, f2, f3, f4, f5 = feedforward
        c0, c1, c2, c3, c4, c5 = damping.clamp_correction(correction)
        return [n0 + f0 + c0, n1 + f1 + c1, n2 + f2 + c2, n3 + f3 + c3, n4 + f4 + c4, n5 + f5 + c5]

    @staticmethod
    def to_world(rows: list[list[float]], twist: list[float]) -> list[float]:
        """A twist in flange axes in the world's axes (Rf·v, Rf·ω); ``rows`` the flange pose's."""
        (r00, r01, r02, _), (r10, r11, r12, _), (r20, r21, r22, _), _ = rows
        v0, v1, v2, w0, w1, w2 = twist
        return [
            r00 * v0 + r01 * v1 + r02 * v2,
            r10 * v0 + r11 * v1 + r12 * v2,
            r20 * v0 + r21 * v1 + r22 * v2,
            r00 * w0 + r01 * w1 + r02 * w2,
            r10 * w0 + r11 * w1 + r12 * w2,
            r20 * w0 + r21 * w1 + r22 * w2,
        ]

    def ramp_twist(self, goal: list[float]) -> None:
        """One tick of the commanded twist's first-order filter toward goal (world axes, SI)."""
        k, (g0, g1, g2, g3, g4, g5), (t0, t1, t2, t3, t4, t5) = self.twist_gain, goal, self.twist
        s0, s1, s2, s3, s4, s5 = (
            k * (g0 - t0),
            k * (g1 - t1),
            k * (g2 - t2),
            k * (g3 - t3),
            k * (g4 - t4),
            k * (g5 - t5),
        )
        self.recent[self.slot] = self.twist  # the ring keeps the last `window` twists
        self.slot = (self.slot + 1) % self.window
        self.twist = twist = [t0 + s0, t1 + s1, t2 + s2, t3 + s3, t4 + s4, t5 + s5]
        self.command(np.array(twist))

    def mean_acceleration(self) -> list[float]:
        """The commanded twist's mean change per second over the last `window` ticks (world
        axes, SI): with one tick, the filter's last step / tick."""
        h = self.window * self.tick
        return [(now - then) / h for now, then in zip(self.twist, self.recent[self.slot], strict=True)]

    # ---------------------------------------------------------------- conditions

    def ended(
        self, end: EndCond, error: list[float], fc: list[float], ir: np.ndarray | None
    ) -> Status | None:
        if isinstance(end, Reached):
            tol = REACHED_MM if end.axis < 3 else REACHED_DEG
            return Status.EndReached if abs(error[end.axis]) <= tol else None
        if isinstance(end, ForceAbove):
            return Status.EndForce if abs(fc[end.axis]) >= end.force else None
        if isinstance(end, DistBelow):
            d = ir[end.sensor] if ir is not None else NO_ECHO
            return Status.EndDistance if d < NO_ECHO and d <= end.distance else None
        if isinstance(end, After):
            return Status.EndTime if self.elapsed >= end.seconds - 1e-9 else None
        if isinstance(end, Either):
            return self.ended(end.first, error, fc, ir) or self.ended(end.second, error, fc, ir)
        raise TypeError(f"not an end condition: {end!r}")

    def safety(
        self, touching: bool, q: np.ndarray, qd: np.ndarray | None = None
    ) -> tuple[Status, str] | None:
        """The period's safety conditions after over-force: contact loss (`touching`: the force
        loop's contact state), joint limits (qd None: read from the backend, only when a joint
        is past its margin)."""
        lost = self.contact_lost(touching) if self.force is not None and self.force.contact_rows else None
        return lost if lost is not None else self.joint_check(q, qd)

    def contact_lost(self, touching: bool) -> tuple[Status, str] | None:
        """ContactLost once contact was made and has been gone for CONTACT_LOSS_TIME, the time
        gone adding up over breaks (see CONTACT_LOSS_TIME)."""
        assert self.force is not None
        if not self.force.contact_made:
            return None
        if touching:
            self.gone_for = max(0.0, self.gone_for - 0.5 * self.robot.period_s)
            return None
        self.gone_for += self.robot.period_s
        if self.gone_for >= CONTACT_LOSS_TIME:
            return Status.ContactLost, f"the contact force was near zero for {self.gone_for:.2f} s"
        return None

    def joint_check(self, q: np.ndarray, qd: np.ndarray | None) -> tuple[Status, str] | None:
        """JointLimit when a joint past its margin is moving further toward its limit; qd None:
        read from the backend, only then (nothing has stepped since q was read)."""
        # in plain floats first, unrolled: this runs every period, mostly nowhere near a limit
        q0, q1, q2, q3, q4, q5 = q.tolist()
        lo0, lo1, lo2, lo3, lo4, lo5 = self.joint_low_list
        hi0, hi1, hi2, hi3, hi4, hi5 = self.joint_high_list
        if lo0 <= q0 <= hi0 and lo1 <= q1 <= hi1 and lo2 <= q2 <= hi2 and lo3 <= q3 <= hi3:
            if lo4 <= q4 <= hi4 and lo5 <= q5 <= hi5:
                return None
        if qd is None:
            qd = self.robot.backend.joint_velocities()
        near = ((q < self.joint_low) & (qd < 0.0)) | ((q > self.joint_high) & (qd > 0.0))
        if near.any():
            j = int(np.argmax(near))
            return Status.JointLimit, f"joint {j + 1} reached its limit at {np.degrees(q[j]):.1f} degrees"
        return None
