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


def flange_twist(pose: np.ndarray, ref: np.ndarray, xc: np.ndarray) -> np.ndarray:
    """rQc: a twist of the compliance frame (mm/s, deg/s, its own axes) as the world-axes
    twist of the flange origin in SI, which the ALTER channel takes. ``pose`` is the
    compliance frame in the world and ``ref`` the compliance frame relative to the flange (mm)."""
    si = xc * frames.TWIST_TO_SI
    rot = pose[:3, :3]
    twist = np.concatenate([rot @ si[:3], rot @ si[3:]])
    # the flange origin seen from the compliance origin, world axes, m
    offset = -(rot @ ref[:3, :3].T @ ref[:3, 3]) * frames.MM
    return frames.shift_twist_point(twist, offset)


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
        self.end = end
        self.setpoint = setpoint.array()
        if sensor == Sensor.ForceSensor:
            self.matrix = robot.gain.matrix() if robot.gain else damping.default_gain(self.setpoint)
        else:
            self.matrix = (
                robot.correction.matrix()
                if robot.correction
                else damping.default_correction(rf_side(robot, ref))
            )
        self.compliant = damping.compliant_axes(self.matrix, self.setpoint)
        self.c_from_s = frames.wrench_transform(frames.inverse(ref) @ robot.sensor_in_flange_mm)
        self.contact_axes = (
            ~np.isnan(self.setpoint) & (np.nan_to_num(self.setpoint) != 0.0) & self.compliant
            if sensor == Sensor.ForceSensor
            else np.zeros(6, dtype=bool)
        )
        self.contact_made = False
        self.gone_for = 0.0
        self.elapsed = 0.0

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
        while True:
            sample = robot.begin_period("CompMove")
            if sample.stop is not None:
                return sample.stop
            pose = sample.flange @ self.ref  # compliance frame in the world, mm
            fc = self.c_from_s @ sample.wrench
            error = self.target_error(pose)
            safety = self.safety(sample, fc)
            if safety is not None:
                return robot.safety_stop(*safety)
            ended = self.ended(self.end, error, fc, sample)
            if ended is not None:
                robot.backend.hold()
                robot.q_set = sample.q.copy()
                return ended
            robot.backend.command_cartesian_velocity(
                flange_twist(pose, self.ref, self.velocity(fc, error, sample))
            )
            robot.end_period()
            self.elapsed += robot.period_s

    def target_error(self, pose: np.ndarray) -> np.ndarray:
        """The target relative to the compliance frame: (x, y, z mm, rotation vector deg)."""
        rel = frames.inverse(pose) @ self.target
        return np.concatenate([rel[:3, 3], np.degrees(frames.rotation_vector(rel[:3, :3]))])

    def velocity(self, fc: np.ndarray, error: np.ndarray, sample: Sample) -> np.ndarray:
        """Ẋc = Ẋd + ΔẊc in the compliance frame (mm/s, deg/s)."""
        if self.sensor == Sensor.ForceSensor:
            correction = damping.force_correction(self.matrix, self.setpoint, fc)
        else:
            assert sample.ir is not None
            correction = damping.proximity_correction(
                self.matrix, self.setpoint, sample.ir, self.robot.prox_reader.max_range_mm
            )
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
        if self.contact_axes.any():
            f = np.abs(fc[self.contact_axes])
            fd = np.abs(self.setpoint[self.contact_axes])
            if np.any(f >= CONTACT_MADE * fd):
                self.contact_made = True
            if self.contact_made and np.all(f < np.maximum(CONTACT_GONE * fd, CONTACT_GONE_MIN)):
                self.gone_for += robot.period_s
                if self.gone_for >= CONTACT_LOSS_TIME:
                    return Status.ContactLost, f"the contact force stayed near zero for {self.gone_for:.2f} s"
            else:
                self.gone_for = 0.0
        near_low = (sample.q < robot.lower + JOINT_MARGIN) & (sample.qd < 0.0)
        near_high = (sample.q > robot.upper - JOINT_MARGIN) & (sample.qd > 0.0)
        if np.any(near_low | near_high):
            j = int(np.argmax(near_low | near_high))
            return (
                Status.JointLimit,
                f"joint {j + 1} reached its limit at {np.degrees(sample.q[j]):.1f} degrees",
            )
        return None
