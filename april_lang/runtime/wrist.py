"""What the runtime makes of the raw sensor readings: the force sensor's gravity
compensation and tare, and the IR readings turned into distances through a
surface's calibration curve.
"""

from __future__ import annotations

import numpy as np

from april_lang.runtime import frames
from april_lang.runtime.values import NO_ECHO
from sim.backend import RobotBackend, ToolInfo

GRAVITY = np.array([0.0, 0.0, -9.81])


def load_wrench(tool: ToolInfo, sensor_rot_world: np.ndarray) -> np.ndarray:
    """What the tool's weight adds to the reading, in the sensor frame (N, N·m).

    The reading is the force the tool applies to its environment; hanging still, the
    sensor holds the tool up, i.e. (under that sign convention) the tool 'applies'
    −m·g through the sensor: a force of m·9.81 N upward in the world."""
    # −m·Rᵀ·g with g = (0, 0, −9.81): m·9.81 times the world's +Z in sensor axes (R's third row)
    f = (tool.mass * -GRAVITY[2]) * sensor_rot_world[2]
    return np.concatenate([f, frames.cross(tool.com, f)])


class ForceReader:
    """The wrist sensor with the equipped tool's load removed and a tare bias."""

    def __init__(self, backend: RobotBackend):
        self.backend = backend
        self.sensor_in_flange = backend.sensor_frame()
        self.sensor_rot = self.sensor_in_flange[:3, :3]  # a view, sliced once
        self.tool = backend.equipped()
        self.bias = np.zeros(6)
        self._weight_tool: ToolInfo | None = None  # the tool _weight and _com were made for
        self._weight = 0.0
        self._com = [0.0, 0.0, 0.0]

    def sensor_rotation(self, flange: np.ndarray) -> np.ndarray:
        return flange[:3, :3] @ self.sensor_in_flange[:3, :3]

    def compensated(self, raw: np.ndarray, flange: np.ndarray) -> np.ndarray:
        """Sensor-frame wrench without the tool's weight and the tare bias."""
        if self.tool is not self._weight_tool:  # m·9.81 and the com as floats, once per tool
            self._weight_tool = self.tool
            self._weight = self.tool.mass * -GRAVITY[2]
            self._com = [float(c) for c in self.tool.com]
        # load_wrench in plain floats: the same IEEE operations, a fraction of numpy's call cost
        w = self._weight
        r20, r21, r22 = (flange[:3, :3] @ self.sensor_rot)[2].tolist()
        f0, f1, f2 = w * r20, w * r21, w * r22
        c0, c1, c2 = self._com
        load = np.array([f0, f1, f2, c1 * f2 - c2 * f1, c2 * f0 - c0 * f2, c0 * f1 - c1 * f0])
        return raw - load - self.bias

    def load_matrix(self) -> np.ndarray:
        """6×3 L with compensated(raw, flange) = raw − L·z − bias, z the world's +Z in flange
        axes (the third row of the flange's rotation): load_wrench as a linear map, which a
        control loop folds with its other constant maps (one product per period)."""
        rs_t = self.sensor_rot.T  # z in sensor axes is Rsᵀ·z
        return (self.tool.mass * -GRAVITY[2]) * np.vstack([rs_t, frames.skew(self.tool.com) @ rs_t])

    def tare(self, raw: np.ndarray, flange: np.ndarray) -> None:
        self.bias = np.zeros(6)
        self.bias = self.compensated(raw, flange)

    def equip(self, tool: ToolInfo) -> None:
        self.tool = tool


class ProxReader:
    """IR readings -> distances (mm) through the calibration of the surface in force."""

    def __init__(self, backend: RobotBackend):
        self.backend = backend
        self.max_range_mm = backend.ir_max_range() * 1000.0
        self.surface = ""
        self.readings = np.zeros(1)
        self.distances_mm = np.zeros(1)
        self.set_surface(backend.ir_materials()[0])

    def set_surface(self, material: str) -> None:
        readings, distances = self.backend.ir_calibration(material)
        order = np.argsort(readings)
        self.surface = material
        self.readings = np.asarray(readings, float)[order]
        self.distances_mm = np.asarray(distances, float)[order] * 1000.0

    def distances(self, raw: np.ndarray) -> np.ndarray:
        """Six distances in mm; NO_ECHO where nothing reflects (below the curve's range)."""
        d = np.interp(raw, self.readings, self.distances_mm)
        return np.where((raw <= 0.0) | (raw < self.readings[0]), NO_ECHO, d)
