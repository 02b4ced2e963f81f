"""ABB's Externally Guided Motion (EGM) messages as bytes, in SI units at this side.

EGM joint guidance (ABB, Application manual "Externally Guided Motion", 3HAC073318): the robot
controller sends an ``EgmRobot`` message every EGM cycle (4 ms) over UDP to the sensor (the
program that guides it), and takes ``EgmSensor`` messages back, each a joint set-point
(``planned.joints``) with an optional speed reference (``speedRef.joints``). Both are protobuf
messages of ABB's egm.proto (links/egm.proto, compiled to links/egm_pb2.py). On the wire joints
are degrees and speeds degrees per second, as EGM sends them; here they are radians and rad/s,
as sim/backend.py's interface has them. docs/links.md lists the fields served.

Pure functions: ``encode_robot``/``decode_robot`` and ``encode_sensor``/``decode_sensor``. A
decode raises CodecError for anything that is not a whole, sane message of its kind: bytes that
do not parse, the wrong message type in the header, not 6 joints, a NaN or an infinity.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from google.protobuf.message import DecodeError

from links import egm_pb2
from links.wire import CodecError

EGM_CYCLE = 0.004  # s: the controller's EGM cycle, the period of its EgmRobot messages
JOINTS = 6  # a 6-axis arm, no external axes
_DATA = egm_pb2.EgmHeader.MSGTYPE_DATA
_CORRECTION = egm_pb2.EgmHeader.MSGTYPE_CORRECTION
_MOTORS_ON = egm_pb2.EgmMotorState.MOTORS_ON
_MOTORS_OFF = egm_pb2.EgmMotorState.MOTORS_OFF
_MCI_RUNNING = egm_pb2.EgmMCIState.MCI_RUNNING
_MCI_STOPPED = egm_pb2.EgmMCIState.MCI_STOPPED
_RAPID_RUNNING = egm_pb2.EgmRapidCtrlExecState.RAPID_RUNNING
_RAPID_STOPPED = egm_pb2.EgmRapidCtrlExecState.RAPID_STOPPED
_UINT32 = 1 << 32


@dataclass(frozen=True)
class RobotFeedback:
    """One EgmRobot message: what the controller measured and what it follows."""

    seqno: int  # header.seqno: counts the messages sent, from 0 (uint32, wraps)
    tm: int  # header.tm: the controller's clock when sent, ms (uint32, wraps)
    joints: np.ndarray  # (6,) rad: feedBack.joints, measured
    planned: np.ndarray  # (6,) rad: planned.joints, the set-point the controller follows now
    flange: np.ndarray | None = None  # 4×4, m: feedBack.cartesian, the flange in the robot's base frame
    clock: float | None = None  # s since 1970: feedBack.time, the controller's wall clock
    motors_on: bool = True  # motorState MOTORS_ON (else MOTORS_OFF)
    mci_running: bool = True  # mciState MCI_RUNNING: EGM follows set-points (else MCI_STOPPED)
    rapid_running: bool = True  # rapidExecState RAPID_RUNNING (else RAPID_STOPPED)
    convergence_met: bool = False  # mciConvergenceMet: the arm is where planned says


@dataclass(frozen=True)
class SensorSetpoint:
    """One EgmSensor message: a joint set-point for the controller to follow."""

    seqno: int  # header.seqno: counts the sensor's messages (uint32, wraps)
    tm: int  # header.tm: the sensor's clock when sent, ms (0 when the sensor does not say)
    joints: np.ndarray  # (6,) rad: planned.joints
    speed: np.ndarray | None = None  # (6,) rad/s: speedRef.joints, the feed-forward, if sent


def encode_robot(feedback: RobotFeedback) -> bytes:
    """The EgmRobot message (header type MSGTYPE_DATA) of ``feedback``."""
    m = egm_pb2.EgmRobot()
    _set_header(m.header, feedback.seqno, feedback.tm, _DATA)
    m.feedBack.joints.joints.extend(_degrees(feedback.joints))
    if feedback.flange is not None:
        _set_pose(m.feedBack.cartesian, feedback.flange)
    if feedback.clock is not None:
        sec = math.floor(feedback.clock)
        m.feedBack.time.sec = sec
        m.feedBack.time.usec = min(int(round((feedback.clock - sec) * 1e6)), 999_999)
    m.planned.joints.joints.extend(_degrees(feedback.planned))
    m.motorState.state = _MOTORS_ON if feedback.motors_on else _MOTORS_OFF
    m.mciState.state = _MCI_RUNNING if feedback.mci_running else _MCI_STOPPED
    m.rapidExecState.state = _RAPID_RUNNING if feedback.rapid_running else _RAPID_STOPPED
    m.mciConvergenceMet = feedback.convergence_met
    return m.SerializeToString()


def decode_robot(data: bytes) -> RobotFeedback:
    """The RobotFeedback of an EgmRobot message; CodecError if it is not a valid one."""
    m = _parse(egm_pb2.EgmRobot(), data, "EgmRobot", _DATA)
    joints = _radians(m.feedBack.joints.joints, "EgmRobot feedBack.joints")
    planned = (
        _radians(m.planned.joints.joints, "EgmRobot planned.joints")
        if m.planned.HasField("joints")
        else joints
    )
    flange = _pose(m.feedBack.cartesian) if m.feedBack.HasField("cartesian") else None
    clock = m.feedBack.time.sec + m.feedBack.time.usec * 1e-6 if m.feedBack.HasField("time") else None
    return RobotFeedback(
        seqno=m.header.seqno,
        tm=m.header.tm,
        joints=joints,
        planned=planned,
        flange=flange,
        clock=clock,
        motors_on=m.motorState.state == _MOTORS_ON,
        mci_running=m.mciState.state == _MCI_RUNNING,
        rapid_running=m.rapidExecState.state == _RAPID_RUNNING,
        convergence_met=m.mciConvergenceMet,
    )


def encode_sensor(setpoint: SensorSetpoint) -> bytes:
    """The EgmSensor message (header type MSGTYPE_CORRECTION) of ``setpoint``."""
    m = egm_pb2.EgmSensor()
    _set_header(m.header, setpoint.seqno, setpoint.tm, _CORRECTION)
    m.planned.joints.joints.extend(_degrees(setpoint.joints))
    if setpoint.speed is not None:
        m.speedRef.joints.joints.extend(_degrees(setpoint.speed))
    return m.SerializeToString()


def decode_sensor(data: bytes) -> SensorSetpoint:
    """The SensorSetpoint of an EgmSensor message; CodecError if it is not a valid joint set-point
    (a Cartesian one, planned.cartesian, is not: this link guides joints)."""
    m = _parse(egm_pb2.EgmSensor(), data, "EgmSensor", _CORRECTION)
    if not m.planned.HasField("joints"):
        raise CodecError("EgmSensor: no planned.joints (this link takes joint set-points)")
    joints = _radians(m.planned.joints.joints, "EgmSensor planned.joints")
    speeds = m.speedRef.joints.joints
    speed = _radians(speeds, "EgmSensor speedRef.joints") if len(speeds) else None
    return SensorSetpoint(seqno=m.header.seqno, tm=m.header.tm, joints=joints, speed=speed)


def _set_header(header, seqno: int, tm: int, mtype: int) -> None:
    """An EgmHeader: the message's counters (wrapped to uint32) and its type."""
    header.seqno = seqno % _UINT32
    header.tm = tm % _UINT32
    header.mtype = mtype


def _parse(message, data: bytes, kind: str, mtype: int):
    """message parsed from data; CodecError if protobuf cannot (or there is nothing), or if its
    header is missing or says another message type than mtype."""
    if not data:
        raise CodecError(f"{kind}: an empty packet")
    try:
        message.ParseFromString(data)
    except (DecodeError, ValueError) as e:
        raise CodecError(f"{kind}: not a protobuf message of egm.proto ({e})") from None
    if not message.HasField("header"):
        raise CodecError(f"{kind}: no header")
    if message.header.mtype != mtype:
        name = egm_pb2.EgmHeader.MessageType.Name(mtype)
        raise CodecError(f"{kind}: message type {message.header.mtype}, not {name} ({mtype})")
    return message


def _degrees(values: np.ndarray) -> list[float]:
    return np.degrees(np.asarray(values, dtype=float)).tolist()


def _radians(degrees: Sequence[float], what: str) -> np.ndarray:
    """6 joint values in degrees as radians; CodecError if not 6 finite numbers."""
    if len(degrees) != JOINTS:
        raise CodecError(f"{what}: {len(degrees)} values, not {JOINTS}")
    values = np.radians(np.array(degrees, dtype=float))
    if not np.all(np.isfinite(values)):
        raise CodecError(f"{what}: not a finite number")
    return values


def _set_pose(pose, frame: np.ndarray) -> None:
    """An EgmPose (mm, unit quaternion u0 = w first) from a 4×4 frame in m."""
    x, y, z = (frame[:3, 3] * 1000.0).tolist()
    pose.pos.x, pose.pos.y, pose.pos.z = x, y, z
    w, qx, qy, qz = rotation_to_quaternion(frame[:3, :3]).tolist()
    pose.orient.u0, pose.orient.u1, pose.orient.u2, pose.orient.u3 = w, qx, qy, qz


def _pose(pose) -> np.ndarray:
    """The 4×4 frame in m of an EgmPose (mm, quaternion); CodecError if it is not finite."""
    q = np.array([pose.orient.u0, pose.orient.u1, pose.orient.u2, pose.orient.u3])
    p = np.array([pose.pos.x, pose.pos.y, pose.pos.z]) / 1000.0
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(p))) or np.linalg.norm(q) < 1e-9:
        raise CodecError("EgmRobot feedBack.cartesian: not a finite pose")
    frame = np.eye(4)
    frame[:3, :3] = quaternion_to_rotation(q)
    frame[:3, 3] = p
    return frame


def rotation_to_quaternion(r: np.ndarray) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w ≥ 0, of a 3×3 rotation: the largest of the four
    diagonal combinations first (Shepperd's method), which keeps the division well away from 0."""
    trace = float(np.trace(r))
    candidates = np.array([trace, r[0, 0], r[1, 1], r[2, 2]])
    k = int(np.argmax(candidates))
    if k == 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = np.array([s / 4, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s])
    else:
        i, j, l = k - 1, k % 3, (k + 1) % 3
        s = 2.0 * math.sqrt(1.0 + r[i, i] - r[j, j] - r[l, l])
        q = np.empty(4)
        q[0] = (r[l, j] - r[j, l]) / s
        q[1 + i] = s / 4
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + l] = (r[l, i] + r[i, l]) / s
    return q if q[0] >= 0 else -q


def quaternion_to_rotation(q: np.ndarray) -> np.ndarray:
    """The 3×3 rotation of a quaternion (w, x, y, z), normalised first."""
    w, x, y, z = np.asarray(q, dtype=float) / float(np.linalg.norm(q))
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
