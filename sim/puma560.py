"""The PUMA 560's data: one source for the URDF generator, the servo, the arm model the cell
publishes (``MODEL``, sim/kinematics.py: the one DH table and kinematics the runtime and the
cell share) and the tests.

Transcribed from docs/contract.md, The arm (standard DH in Paul's convention as in Corke's
``Puma560``; dynamics of Armstrong, Khatib and Burdick as reconciled by Corke and
Armstrong-Hélouvry). SI units: m, kg, kg·m², rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.kinematics import ArmModel


@dataclass(frozen=True)
class DHJoint:
    """One row of the standard DH table: T = Rz(θ)·Tz(d)·Tx(a)·Rx(α)."""

    d: float
    a: float
    alpha: float  # rad
    lower: float  # rad
    upper: float  # rad


@dataclass(frozen=True)
class LinkInertia:
    """Mass, centre of mass and principal inertias of a link, in its own DH frame."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float]  # Ixx, Iyy, Izz; products are zero


def _deg(x: float) -> float:
    return float(np.radians(x))


DH: tuple[DHJoint, ...] = (
    DHJoint(0.6718, 0.0, _deg(90), _deg(-160), _deg(160)),
    DHJoint(0.0, 0.4318, 0.0, _deg(-45), _deg(225)),
    DHJoint(0.15005, 0.0203, _deg(-90), _deg(-225), _deg(45)),
    DHJoint(0.4318, 0.0, _deg(90), _deg(-110), _deg(170)),
    DHJoint(0.0, 0.0, _deg(-90), _deg(-100), _deg(100)),
    DHJoint(0.0, 0.0, 0.0, _deg(-266), _deg(266)),
)

# Link 1 is massless in the table (only its Iyy, about the joint-1 axis, matters); a
# simulator treats a massless moving body as fixed, so it gets a small mass and tiny
# inertias about the other two axes.
LINK1_MASS = 0.5
LINKS: tuple[LinkInertia, ...] = (
    LinkInertia(LINK1_MASS, (0.0, 0.0, 0.0), (0.175, 0.35, 0.175)),
    LinkInertia(17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539)),
    LinkInertia(4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.020)),
    LinkInertia(0.82, (0.0, 0.019, 0.0), (0.0018, 0.0013, 0.0018)),
    LinkInertia(0.34, (0.0, 0.0, 0.0), (0.0003, 0.0004, 0.0003)),
    LinkInertia(0.09, (0.0, 0.0, 0.032), (0.00015, 0.00015, 0.00004)),
)

# Servo limits (link side), chosen for this simulator and documented in docs/workcell.md:
# peak joint torques of the order of the PUMA 560's rated ones, and joint speeds the
# servo never exceeds when it turns a Cartesian command into joint motion.
TORQUE_LIMIT = np.array([97.6, 186.4, 89.4, 24.2, 20.1, 21.3])  # N·m
# The arm's Cartesian stiffness at the tool under its position servo, along the direction
# the tool presses in: of the order measured on the PUMA 560 (joints 1-3 stiffness of the
# order of 1e5 N·m/rad over a ~0.8 m reach gives ~1.5e5 N/m; docs/workcell.md). pybullet's
# position-controlled joints are rigid, so the contact element carries this compliance in
# series with the wrist sensor's and the surface's (sim/contact.py).
SERVO_STIFFNESS = 1.5e5  # N/m
VELOCITY_LIMIT = np.array([1.5, 1.5, 1.5, 3.0, 3.0, 3.0])  # rad/s
ACCELERATION_LIMIT = np.array([4.0, 4.0, 4.0, 10.0, 10.0, 10.0])  # rad/s², of the servo's own moves

LOWER = np.array([j.lower for j in DH])
UPPER = np.array([j.upper for j in DH])

QR = np.radians([0.0, 90.0, -90.0, 0.0, 0.0, 0.0])  # READY, rad

# The arm model of this table: what SimCell.arm_model() publishes to the runtime.
MODEL = ArmModel(np.array([(j.d, j.a, j.alpha) for j in DH]), LOWER, UPPER, QR)


# ---------------------------------------------------------------- the end effector
# Everything below the flange (DH frame 6), in the flange frame, m. The stack along the
# flange's +Z: an adapter plate, the Malta-cross force/torque sensor, the gripper body,
# two fingers (opening along the flange's y), and the tool held between the finger tips.

ADAPTER_RADIUS, ADAPTER_TOP, ADAPTER_BOTTOM = 0.032, 0.0, 0.05
SENSOR_RADIUS, SENSOR_TOP = 0.040, 0.05
SENSOR_Z = 0.08  # the sensor's measuring plane: the sensor frame, axes parallel to the flange's
SENSOR_MASS = 0.35  # adapter + sensor, carried above the measuring plane (not part of the load)

GRIPPER_BOX = (0.060, 0.090, 0.040)  # x, y, z sizes of the gripper body, from SENSOR_Z down
GRIPPER_MASS = 0.60
FINGER_BOX = (0.020, 0.015, 0.080)  # x, y, z sizes of one finger
FINGER_MASS = 0.05
FINGER_GAP = 0.010  # between the inner faces: the peg's diameter, so the peg is held
FINGER_TOP = SENSOR_Z + GRIPPER_BOX[2]  # 0.12
FINGER_TIP = FINGER_TOP + FINGER_BOX[2]  # 0.20: the end of the gripper, ToolRef
FINGER_Y = FINGER_GAP / 2 + FINGER_BOX[1] / 2  # finger centres at y = ∓FINGER_Y (right = −y)

PEG_RADIUS = 0.005
PEG_TOP = FINGER_TIP - 0.030  # 30 mm of the peg is held between the fingers
PEG_TIP = FINGER_TIP + 0.025  # 25 mm sticks out past the finger tips
SHARP_CONE = 0.015  # length of the sharp peg's conical point
STEEL_DENSITY = 7850.0


def _peg_mass_com() -> tuple[float, float]:
    """Round-ended peg: a cylinder ending in a hemisphere at PEG_TIP."""
    r = PEG_RADIUS
    length = PEG_TIP - r - PEG_TOP
    v_cyl, v_cap = np.pi * r * r * length, 2.0 / 3.0 * np.pi * r**3
    z_cyl, z_cap = PEG_TOP + length / 2, PEG_TIP - r + 3.0 * r / 8.0
    mass = STEEL_DENSITY * (v_cyl + v_cap)
    return mass, float((v_cyl * z_cyl + v_cap * z_cap) / (v_cyl + v_cap))


def _sharp_peg_mass_com() -> tuple[float, float]:
    """Sharp peg: a cylinder ending in a cone of length SHARP_CONE with its apex at PEG_TIP."""
    r = PEG_RADIUS
    length = PEG_TIP - SHARP_CONE - PEG_TOP
    v_cyl, v_cone = np.pi * r * r * length, np.pi * r * r * SHARP_CONE / 3.0
    z_cyl, z_cone = PEG_TOP + length / 2, PEG_TIP - SHARP_CONE + SHARP_CONE / 4.0
    mass = STEEL_DENSITY * (v_cyl + v_cone)
    return mass, float((v_cyl * z_cyl + v_cone * z_cone) / (v_cyl + v_cone))


PEG_MASS, PEG_COM_Z = _peg_mass_com()
SHARP_PEG_MASS, SHARP_PEG_COM_Z = _sharp_peg_mass_com()

GRIPPER_LOAD_MASS = GRIPPER_MASS + 2 * FINGER_MASS
# The gripper with its fingers, centre of mass on the flange's z axis (symmetric in x and y).
GRIPPER_LOAD_COM_Z = (
    GRIPPER_MASS * (SENSOR_Z + GRIPPER_BOX[2] / 2) + 2 * FINGER_MASS * (FINGER_TOP + FINGER_BOX[2] / 2)
) / GRIPPER_LOAD_MASS


def _rot_x(angle_deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _frame(rotation: np.ndarray, position: tuple[float, float, float]) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = position
    return t


# The six IR sensors (Fig. 2b), relative to the flange; each looks along its frame's +Z.
# RF, LF: the front ends of the right (−y) and left (+y) fingers, looking along the tool's +Z.
# RC, LC: on the fingers' inner faces, 10 mm from the tips, looking across the gap.
# RE, LE: on the fingers' outer faces, 10 mm from the tips, looking outwards.
_SIDE_Z = FINGER_TIP - 0.010
_INNER, _OUTER = FINGER_GAP / 2, FINGER_GAP / 2 + FINGER_BOX[1]
IR_FRAMES: dict[str, np.ndarray] = {
    "RF": _frame(np.eye(3), (0.0, -FINGER_Y, FINGER_TIP)),
    "LF": _frame(np.eye(3), (0.0, FINGER_Y, FINGER_TIP)),
    "RC": _frame(_rot_x(-90.0), (0.0, -_INNER, _SIDE_Z)),  # looks along +y
    "LC": _frame(_rot_x(90.0), (0.0, _INNER, _SIDE_Z)),  # looks along −y
    "RE": _frame(_rot_x(90.0), (0.0, -_OUTER, _SIDE_Z)),  # looks along −y
    "LE": _frame(_rot_x(-90.0), (0.0, _OUTER, _SIDE_Z)),  # looks along +y
}
# The ultrasonic sensor: on the gripper body's lower face, beside the fingers, looking along +Z.
ULTRASOUND_FRAME = _frame(np.eye(3), (0.022, 0.0, FINGER_TOP))
SENSOR_FRAME = _frame(np.eye(3), (0.0, 0.0, SENSOR_Z))
TOOLREF_FRAME = _frame(np.eye(3), (0.0, 0.0, FINGER_TIP))
