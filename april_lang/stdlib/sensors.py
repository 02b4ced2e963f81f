"""Sensors: the wrist force/torque sensor, the six IR sensors and the ultrasound (docs/reference.md)."""

from __future__ import annotations

from april_lang.stdlib.native import NativeModule
from april_lang.stdlib.robot import robot

NO_ECHO = 1.0e6  # runtime/values.py's NO_ECHO, as a literal: a compile does not import the runtime

INTERFACE = """
DEFINITION MODULE Sensors;
  FROM Robot IMPORT FORCE, DISTANCES, AXIS, IR;
  PROCEDURE ReadForce(): FORCE;
  PROCEDURE Component(f: FORCE; a: AXIS): REAL;
  PROCEDURE ReadProx(): DISTANCES;
  PROCEDURE ProxValue(d: DISTANCES; s: IR): REAL;
  PROCEDURE Ultrasound(): REAL;
  PROCEDURE Tare();
  PROCEDURE Surface(name: ARRAY OF CHAR);
END Sensors.
"""

MODULE = NativeModule(
    name="Sensors",
    interface=INTERFACE,
    procs={
        "ReadForce": lambda c: robot(c).read_force(),
        "Component": lambda _c, f, a: f.values[a],
        "ReadProx": lambda c: robot(c).read_prox(),
        "ProxValue": lambda _c, d, s: d.values[s],
        "Ultrasound": lambda c: robot(c).ultrasound(),
        "Tare": lambda c: robot(c).tare(),
        "Surface": lambda c, name: robot(c).surface(name),
    },
    constants={"NoEcho": (NO_ECHO, "REAL")},
)
