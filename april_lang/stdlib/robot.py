"""Robot: motions, compliance frames, setpoints, gains, end conditions (docs/reference.md).

Each procedure is a thin wrapper over april_lang.runtime.robot.Robot, the
runtime object of the session (made on first use: plain programs never start a
simulator). Enumerations arrive as ordinals; the runtime's values (Force,
Gain, ...) are immutable, so APRIL assignment copies them.
"""

from __future__ import annotations

import math

from april_lang.stdlib import args as A
from april_lang.stdlib.lazy import LazyModule
from april_lang.stdlib.native import ArgInfo, NativeContext, NativeModule

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    import numpy as np

    from april_lang.runtime import values as V
    from april_lang.stdlib.native import Ref
else:  # imported by the first procedure that uses them (not by a compile: stdlib/lazy.py)
    np = LazyModule("numpy")
    V = LazyModule("april_lang.runtime.values")

# runtime/values.py's Sensor ordinals and Und, as literals (a test holds them to it)
FORCE_SENSOR, PROX_SENSOR = 0, 1
UND = math.nan

INTERFACE = """
DEFINITION MODULE Robot;
  FROM Frames IMPORT FRAME;
  TYPE
    AXIS = (X, Y, Z, RX, RY, RZ);
    AXES = SET OF AXIS;
    IR = (RF, LF, RC, LC, RE, LE);
    STATUS = (Ok, EndReached, EndForce, EndDistance, EndTime,
              OverForce, ContactLost, OutOfReach, JointLimit, Unstable, Stalled,
              Overrun, LinkLost, Interrupted);
    SENSOR;      (* ForceSensor, ProxSensor *)
    FORCE;       (* a force/torque setpoint, N and N.m *)
    DISTANCES;   (* a distance per IR sensor, mm *)
    GAIN;        (* K, (mm/s)/N and (deg/s)/N.m *)
    CORRECTION;  (* C, (mm/s)/mm and (deg/s)/mm *)
    ENDCOND;     (* when a CompMove ends *)
    SETPOINT;    (* FORCE or DISTANCES *)

  PROCEDURE Speed(v: REAL);
  PROCEDURE Move(f: FRAME);
  PROCEDURE MoveS(f: FRAME);
  PROCEDURE MoveJ(q1, q2, q3, q4, q5, q6: REAL);
  PROCEDURE Ready();
  PROCEDURE Appro(f: FRAME; d: REAL);
  PROCEDURE Depart(d: REAL);
  PROCEDURE Here(): FRAME;
  PROCEDURE Joint(i: INTEGER): REAL;
  PROCEDURE Tool(t: FRAME);
  PROCEDURE Delay(t: REAL);

  PROCEDURE IsUnd(x: REAL): BOOLEAN;
  PROCEDURE ForceRef(f: FRAME);
  PROCEDURE ProxDef(f: FRAME);
  PROCEDURE ForceDef(fx, fy, fz, mx, my, mz: REAL): FORCE;
  PROCEDURE DistanceDef(dRF, dLF, dRC, dLC, dRE, dLE: REAL): DISTANCES;
  PROCEDURE GainDef(k1, k2, k3, k4, k5, k6: REAL): GAIN;
  PROCEDURE SetGain(VAR g: GAIN; row, col: AXIS; k: REAL);
  PROCEDURE Gain(g: GAIN);
  PROCEDURE DefaultGain();
  PROCEDURE CorrDef(): CORRECTION;
  PROCEDURE SetCorr(VAR c: CORRECTION; row: AXIS; s: IR; v: REAL);
  PROCEDURE Correction(c: CORRECTION);
  PROCEDURE DefaultCorrection();

  PROCEDURE Reached(a: AXIS): ENDCOND;
  PROCEDURE ForceAbove(a: AXIS; f: REAL): ENDCOND;
  PROCEDURE DistBelow(s: IR; d: REAL): ENDCOND;
  PROCEDURE After(t: REAL): ENDCOND;
  PROCEDURE Either(c1, c2: ENDCOND): ENDCOND;
  PROCEDURE CompMove(s: SENSOR; ref: FRAME; target: FRAME; setpoint: SETPOINT; end: ENDCOND);
  PROCEDURE Status(): STATUS;
  PROCEDURE Tolerate(on: BOOLEAN);
  PROCEDURE ForceLimit(f: FORCE);
  PROCEDURE StableGain(a: AXIS): REAL;

  PROCEDURE WriteStatus(s: STATUS);
  PROCEDURE WriteAxis(a: AXIS);
  PROCEDURE WriteIR(s: IR);
END Robot.
"""

SENSOR_NAMES = {FORCE_SENSOR: "ForceSensor", PROX_SENSOR: "ProxSensor"}
SETPOINT_OF_SENSOR = {FORCE_SENSOR: "FORCE", PROX_SENSOR: "DISTANCES"}


def robot(ctx: NativeContext):
    """The session's runtime Robot, told which source line is running (for the trace): the line
    number in the program, FILE:LINE in a user module (docs/contract.md, the trace's `line`)."""
    r = ctx.robot
    file = ctx.code_file() if ctx.code_file is not None else None
    r.control.source_line = ctx.line if file is None else f"{file}:{ctx.line}"
    return r


def check_compmove(args: list[ArgInfo]) -> list[tuple[int, str]]:
    """The setpoint must match the sensor: FORCE for ForceSensor, DISTANCES for ProxSensor."""
    sensor, setpoint = args[0], args[3]
    if not sensor.is_const or sensor.const_value not in SETPOINT_OF_SENSOR:
        return []
    wanted = SETPOINT_OF_SENSOR[sensor.const_value]
    if setpoint.type_name != wanted:
        name = SENSOR_NAMES[sensor.const_value]
        return [(3, f"CompMove with {name} needs a {wanted} setpoint, not {setpoint.type_name}")]
    return []


def set_gain(_ctx: NativeContext, g: Ref, row: int, col: int, k: float) -> None:
    A.real("SetGain", "k", k, "", -A.MAX_GAIN, A.MAX_GAIN, und=True)  # Und: the default law's
    g.set(g.get().with_entry(row, col, k))


def set_corr(_ctx: NativeContext, c: Ref, row: int, s: int, v: float) -> None:
    A.real("SetCorr", "v", v, "", -A.MAX_GAIN, A.MAX_GAIN)
    c.set(c.get().with_entry(row, s, v))


def compmove(ctx: NativeContext, s: int, ref, target, setpoint, end) -> None:
    A.frame("CompMove", "ref", ref)
    A.frame("CompMove", "target", target)
    r = robot(ctx)
    if V.Sensor(s) == V.Sensor.ForceSensor:
        check_force_frames(ctx, r, ref)
        check_setpoint_rating(ctx, setpoint)
    r.compmove(V.Sensor(s), ref, target, setpoint, end)


def check_setpoint_rating(ctx: NativeContext, setpoint) -> None:
    """A warning when a force setpoint asks more than the wrist sensor can read on an axis (its
    rating, docs/sensors.md): the reading stops at the rating, so the setpoint is never met and
    the over-force check stops the motion (OverForce) on the way there."""
    from april_lang.runtime.over_force import RATED_LIMIT

    if not isinstance(setpoint, V.Force):
        return
    names = ("fx", "fy", "fz", "mx", "my", "mz")
    units = ("N", "N", "N", "N·m", "N·m", "N·m")
    over = [i for i, v in enumerate(setpoint.values) if not math.isnan(v) and abs(v) > RATED_LIMIT[i]]
    if over:
        i = over[0]
        A.warn(
            ctx,
            f"CompMove: the setpoint's {names[i]} = {A.number(setpoint.values[i])} {units[i]} is beyond the "
            f"wrist sensor's rating of {RATED_LIMIT[i]} {units[i]} on that axis: the sensor cannot read it, "
            "and the motion stops OverForce before it gets there (docs/safety.md)",
        )


FRAMES_APART_MM = 0.5  # a force CompMove's ref this far from the ForceRef frame's origin ...
FRAMES_APART_DEG = 0.5  # ... or turned this much from it measures other components (a warning)


def check_force_frames(ctx: NativeContext, r, ref) -> None:
    """A warning when a force CompMove's ref is not the ForceRef frame (the sensor frame before
    any ForceRef): the motion's setpoint, K and end condition are then in one frame while the
    over-force check against ForceLimit (and ReadForce) is in the other, where the components
    are turned and the torques taken about another point (docs/contract.md, Frames and signs)."""
    named = r.settings.force_ref_mm is not None
    force_frame = r.settings.force_ref_mm if named else r.control.sensor_in_flange_mm
    apart = np.linalg.inv(force_frame) @ np.asarray(ref, dtype=float)
    offset = float(np.linalg.norm(apart[:3, 3]))
    cos_turn = (float(np.trace(apart[:3, :3])) - 1.0) / 2.0
    turn = math.degrees(math.acos(max(-1.0, min(1.0, cos_turn))))
    if offset < FRAMES_APART_MM and turn < FRAMES_APART_DEG:
        return
    which = "the ForceRef frame" if named else "the sensor frame (no ForceRef was given)"
    how = [f"torques about a point {offset:.1f} mm away"] if offset >= FRAMES_APART_MM else []
    how += [f"axes turned {turn:.1f} degrees"] if turn >= FRAMES_APART_DEG else []
    A.warn(
        ctx,
        f"CompMove: ref is not {which}: the setpoint and end condition are in ref, ForceLimit and "
        f"ReadForce in the ForceRef frame, with {' and '.join(how)}; call ForceRef with the same "
        "frame as ref unless that is meant",
    )


def speed(ctx: NativeContext, v: float) -> None:
    v = A.positive("Speed", "v", v, "mm/s", A.MAX_SPEED)
    A.check_speed_unit(ctx, "Speed", v)
    robot(ctx).speed(v)


def move(name: str):
    """Move, MoveS, Tool, ForceRef, ProxDef: a FRAME, finite."""
    methods = {
        "Move": "move",
        "MoveS": "moves",
        "Tool": "tool",
        "ForceRef": "force_ref",
        "ProxDef": "prox_def",
    }

    def call(ctx: NativeContext, f) -> None:
        A.frame(name, "f", f)
        if name in ("Move", "MoveS"):
            A.check_target_unit(ctx, name, f)
        getattr(robot(ctx), methods[name])(f)

    return call


def movej(ctx: NativeContext, *q: float) -> None:
    q = A.reals("MoveJ", "q1 q2 q3 q4 q5 q6", q, "degrees", A.MAX_ANGLE)
    A.check_angle_units(ctx, "MoveJ", "q1 q2 q3 q4 q5 q6", q)
    robot(ctx).movej(*q)


def appro(ctx: NativeContext, f, d: float) -> None:
    A.frame("Appro", "f", f)
    d = A.real("Appro", "d", d, "mm", -A.MAX_LENGTH, A.MAX_LENGTH)
    A.check_target_unit(ctx, "Appro", f)
    A.check_length_unit(ctx, "Appro", "d", d)
    robot(ctx).appro(f, d)


def depart(ctx: NativeContext, d: float) -> None:
    d = A.real("Depart", "d", d, "mm", -A.MAX_LENGTH, A.MAX_LENGTH)
    A.check_length_unit(ctx, "Depart", "d", d)
    robot(ctx).depart(d)


def delay(ctx: NativeContext, t: float) -> None:
    t = A.real("Delay", "t", t, "s", 0.0, A.MAX_TIME)
    robot(ctx).delay(t)


def six(values: tuple[float, ...]) -> tuple[float, float, float, float, float, float]:
    """The six numbers of a FORCE or DISTANCES (the interface gives every one of them)."""
    a, b, c, d, e, f = (float(v) for v in values)
    return a, b, c, d, e, f


def force_def(_ctx: NativeContext, *f: float) -> V.Force:
    names = "fx fy fz mx my mz"
    return V.Force(six(A.reals("ForceDef", names, f, "N or N·m", A.MAX_FORCE, und=True)))


def distance_def(_ctx: NativeContext, *d: float) -> V.Distances:
    names = "dRF dLF dRC dLC dRE dLE".split()
    checked = (
        A.real("DistanceDef", n, v, "mm", 0.0, A.MAX_DISTANCE, und=True)
        for n, v in zip(names, d, strict=True)
    )
    return V.Distances(six(tuple(checked)))


def gain_def(_ctx: NativeContext, *k: float) -> V.Gain:
    return V.Gain.diagonal(A.reals("GainDef", "k1 k2 k3 k4 k5 k6", k, "", A.MAX_GAIN, und=True))


def force_above(_ctx: NativeContext, a: int, f: float) -> V.ForceAbove:
    return V.ForceAbove(a, A.real("ForceAbove", "f", f, "N or N·m", 0.0, A.MAX_FORCE))


def dist_below(_ctx: NativeContext, s: int, d: float) -> V.DistBelow:
    return V.DistBelow(s, A.real("DistBelow", "d", d, "mm", 0.0, A.MAX_DISTANCE))


def after(_ctx: NativeContext, t: float) -> V.After:
    return V.After(A.real("After", "t", t, "s", 0.0, A.MAX_TIME))


MODULE = NativeModule(
    name="Robot",
    interface=INTERFACE,
    procs={
        "Speed": speed,
        "Move": move("Move"),
        "MoveS": move("MoveS"),
        "MoveJ": movej,
        "Ready": lambda c: robot(c).ready(),
        "Appro": appro,
        "Depart": depart,
        "Here": lambda c: robot(c).here(),
        "Joint": lambda c, i: robot(c).joint(i),
        "Tool": move("Tool"),
        "Delay": delay,
        "IsUnd": lambda _c, x: V.is_und(x),
        "ForceRef": move("ForceRef"),
        "ProxDef": move("ProxDef"),
        "ForceDef": force_def,
        "DistanceDef": distance_def,
        "GainDef": gain_def,
        "SetGain": set_gain,
        "Gain": lambda c, g: robot(c).set_gain(g),
        "DefaultGain": lambda c: robot(c).default_gain(),
        "CorrDef": lambda _c: V.Correction.zero(),
        "SetCorr": set_corr,
        "Correction": lambda c, x: robot(c).set_correction(x),
        "DefaultCorrection": lambda c: robot(c).default_correction(),
        "Reached": lambda _c, a: V.Reached(a),
        "ForceAbove": force_above,
        "DistBelow": dist_below,
        "After": after,
        "Either": lambda _c, a, b: V.Either(a, b),
        "CompMove": compmove,
        "Status": lambda c: int(robot(c).status()),
        "Tolerate": lambda c, on: robot(c).tolerate(on),
        "ForceLimit": lambda c, f: robot(c).force_limit(f),
        "StableGain": lambda c, a: robot(c).stable_gain(a),
        # Printing an enumeration's value by name needs no robot: the cell is not started.
        "WriteStatus": lambda c, s: c.write(V.Status(s).name),
        "WriteAxis": lambda c, a: c.write(V.AXES[a]),
        "WriteIR": lambda c, s: c.write(V.IR_SENSORS[s]),
    },
    constants={
        "ForceSensor": (FORCE_SENSOR, "SENSOR"),
        "ProxSensor": (PROX_SENSOR, "SENSOR"),
        "Und": (UND, "REAL"),
    },
    unions={"SETPOINT": ("FORCE", "DISTANCES")},
    checks={"CompMove": check_compmove},
)
