"""Sensor models of the workcell: the wrist force/torque sensor, the six infrared
proximity sensors and the ultrasonic range finder of the paper (section 2.2).

Each model takes its own numpy Generator, so a seed fixes its noise stream, and
casts rays (pybullet rayTestBatch) only when it is sampled.
"""

from sim.sensors.force import ForceTorqueSensor
from sim.sensors.infrared import InfraredArray
from sim.sensors.materials import DEFAULT_MATERIAL, MATERIALS, Material
from sim.sensors.ultrasound import Ultrasound

__all__ = ["DEFAULT_MATERIAL", "MATERIALS", "ForceTorqueSensor", "InfraredArray", "Material", "Ultrasound"]
