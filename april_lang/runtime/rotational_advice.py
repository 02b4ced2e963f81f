"""The loop model on a rotational axis: the gain StableGain(RX..RZ) and the guard advise there.

A rotational compliant axis of CompMove, ω = k·(Md − M) about an axis through the compliance
frame's origin, is the same sampled loop as a translational one (stability.py: the twist
filter, the servo, the sensor's reading a tick old and the load's inertia left after CompMove
removes what it commanded), in degrees, deg/s and N·m:

- the load's inertia about the axis, the tool's load taken as CompMove takes it (a point mass at
  its centre of mass): I = m·d², d the centre of mass's distance from the axis (0.0075 kg·m²
  about the round peg's tip). The model's load term m·a (N, a in mm/s²) becomes I·α (N·m, α in
  deg/s²): a load_mass of I·(π/180)/10⁻³.
- the contact's rotational stiffness: the contact's stiffness S (N/mm, as estimated; before a
  touch the stiffest the arm can meet) at the tool end's radius r from the axis, S·r², in
  N·m/deg. That is the stiffest the tool's end can meet, a contact at its rim that neither
  rolls nor slides; a ball rolling on a face is far softer (F·R, 0.05 N·m/rad at 10 N), so the
  advice is safe on either. r is the largest ball of the tool's end in the backend's scene
  (landing.tool_end: 5 mm for both pegs), END_RADIUS without a scene.

The advised gain is stability.advised_gain of that loop: the critical gain over GAIN_MARGIN, or
less where the step response from the loop's own approach overshoots by more than LANDING_PEAK.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from april_lang.runtime import frames, landing, stability

if TYPE_CHECKING:
    from april_lang.runtime.controller import Controller

END_RADIUS = 10.0  # mm: the tool end's radius for a backend without a scene


def parameters(robot: Controller, ref: np.ndarray, axis: int) -> stability.LoopParameters:
    """The loop of rotational axis `axis` (3..5) of the compliance frame `ref` (relative to the
    flange, mm) with the tool now held."""
    tool = robot.force_reader.tool
    in_flange = robot.sensor_in_flange_mm
    com = in_flange[:3, 3] + in_flange[:3, :3] @ (np.asarray(tool.com) / frames.MM)  # flange, mm
    in_ref = frames.inverse(ref)
    r = (in_ref[:3, :3] @ com + in_ref[:3, 3]) * frames.MM  # compliance frame, m
    e = np.eye(3)[axis - 3]
    d2 = float(r @ r - (r @ e) ** 2)
    inertia = float(tool.mass) * d2  # kg·m²
    return replace(stability.loop_parameters(robot), load_mass=inertia * math.radians(1.0) / 1e-3)


def end_radius(robot: Controller) -> float:
    """mm: the largest ball of the held tool's end (landing.tool_end), END_RADIUS without a scene."""
    backend = robot.backend
    tool = backend.equipped()
    end = landing.tool_end(backend, tool.name, np.asarray(tool.tip)[:, 3])
    if end is None or len(end[1]) == 0 or float(end[1].max()) <= 0.0:
        return END_RADIUS
    return float(end[1].max()) / frames.MM


def stiffness(translational: float, radius: float) -> float:
    """N·m/deg: the contact's stiffness `translational` (N/mm) at `radius` (mm) from the axis."""
    return translational * radius * radius * 1e-3 * math.radians(1.0)


def advised_gain(robot: Controller, ref: np.ndarray, axis: int, translational: float) -> float:
    """(deg/s)/(N·m): the gain the loop model advises on rotational `axis` of `ref` for a
    contact of stiffness `translational` (N/mm)."""
    return stability.advised_gain(parameters(robot, ref, axis), stiffness(translational, end_radius(robot)))


def critical_gain(robot: Controller, ref: np.ndarray, axis: int, translational: float) -> float:
    """(deg/s)/(N·m): where the loop on rotational `axis` starts to oscillate."""
    return stability.critical_gain(parameters(robot, ref, axis), stiffness(translational, end_radius(robot)))
