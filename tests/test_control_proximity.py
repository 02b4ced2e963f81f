"""Issue 23, Table 1(b): the default proximity law's bounds (runtime/proximity_bounds.py). The
bounds' own arithmetic, and the proximity loop on the aluminium contour at 4 ms, one simulator
for the module: the empty gripper from 25 mm above the flat start across the first corner."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

from april_lang.runtime import damping
from april_lang.runtime.compmove import CompMove
from april_lang.runtime.proximity_bounds import MAX_ACCEL, MAX_TURN_ACCEL, CorrectionBounds, step_bounded
from april_lang.runtime.robot import Robot
from april_lang.runtime.values import UND, Correction, Distances, Reached, Sensor, Status
from bench.corners import on_contour, read_compmove, table1b_gripper
from sim.simcell import SimCell

D = 10.0  # mm, Table 1(b)'s first distance


def test_a_step_is_taken_up_at_the_bounded_rate_in_both_parts():
    period = 0.004
    bounds = CorrectionBounds(period)
    goal = [0.0, 0.0, 50.0, 30.0, 0.0, 0.0]  # the paper's law at its bounds, from rest
    steps = [bounds.bound(goal) for _ in range(20)]
    assert steps[0][2] == pytest.approx(MAX_ACCEL * period)
    assert steps[0][3] == pytest.approx(MAX_TURN_ACCEL * period)
    z = [s[2] for s in steps]
    assert z[-1] == 50.0 and all(b - a <= MAX_ACCEL * period + 1e-9 for a, b in zip(z, z[1:], strict=False))
    assert steps[-1][3] == 30.0


def test_a_change_within_the_bounds_is_the_law_s_own():
    bounds = CorrectionBounds(0.028)
    bounds.last = [0.0, 0.0, 5.0, 2.0, 0.0, 0.0]
    dx = [0.0, 0.0, 5.5, 2.5, 0.0, 0.0]  # what the law asks of itself on a face
    assert bounds.bound(dx) == dx


def test_a_bounded_step_keeps_its_direction():
    out = step_bounded([0.0, 0.0, 0.0], [3.0, 4.0, 0.0], 1.0)
    assert out == pytest.approx([0.6, 0.8, 0.0])
    assert math.hypot(*out) == pytest.approx(1.0)


@pytest.fixture(scope="module")
def cell():
    c = SimCell(seed=1)
    yield c
    c.close()


def gripper_robot(cell: SimCell, trace: str | None = None) -> tuple[Robot, np.ndarray]:
    return table1b_gripper(cell, 4, 1, trace)


def test_the_first_corner_at_4_ms_reads_under_1_n_and_keeps_d_on_the_flat(cell):
    """From 25 mm above the flat start to y = 55 mm: the start (RF off the contour's start, its
    no echo the end of the range) and LF's crossing of the concave corner at y = 60. The paper's
    law read 2.2 N at the start and 1.8 N at LF's crossing (the gripper's inertia)."""
    with tempfile.TemporaryDirectory() as folder:
        trace = str(Path(folder) / "t.csv")
        robot, ref = gripper_robot(cell, trace)
        setpoint = Distances((D, D, UND, UND, UND, UND))
        status = robot.compmove(Sensor.ProxSensor, ref, on_contour(robot, 55.0, D), setpoint, Reached(1))
        y0 = robot.obj("contour")[1, 3]
        robot.close()
        rows = read_compmove(Path(trace))
    assert status == Status.EndReached
    f = np.array([[float(r[k]) for k in ("fx", "fy", "fz")] for r in rows])
    assert np.linalg.norm(f, axis=1).max() <= 1.0
    y = np.array([float(r["y"]) for r in rows]) - y0
    flat = [r for r, at in zip(rows, y, strict=True) if 25.0 <= at <= 40.0]
    e = np.array([[float(r[k]) - D for k in ("d_RF", "d_LF")] for r in flat])
    assert np.sqrt(np.mean(e**2)) <= 0.1  # the sensor's noise: 0.05 mm


def test_a_program_s_own_c_is_the_paper_s_law(cell):
    robot, ref = gripper_robot(cell)
    setpoint = Distances((D, D, UND, UND, UND, UND))
    target = on_contour(robot, 55.0, D)
    default = CompMove(robot.control, Sensor.ProxSensor, ref, target, setpoint, Reached(1))
    assert default.prox_bounds is not None
    own = Correction.zero().with_entry(2, 0, -damping.C_Z).with_entry(2, 1, -damping.C_Z)
    robot.correction(own)
    move = CompMove(robot.control, Sensor.ProxSensor, ref, target, setpoint, Reached(1))
    assert move.prox_bounds is None
    ir = np.array([40.0, 25.0, 40.0, 40.0, 40.0, 40.0])
    law = own.matrix() @ np.nan_to_num(np.array(setpoint.array()) - np.minimum(ir, 40.0), nan=0.0)
    np.testing.assert_allclose(move.proximity_correction(ir), [0.0, 0.0, law[2], 0.0, 0.0, 0.0])
    robot.close()


def test_the_sensor_itself_reads_an_edge_millimetres_off(cell):
    """Why Table 1(b)'s largest-error goal is not the loop's to meet (docs/control.md, Table 1(b)
    through the corners): the gripper set level 10 mm over the flat, nothing stepped, LF's axis
    0.25 mm before and at the concave corner (y = 60 mm). The distance is 10 mm at both; the
    reading jumps by 6.9 mm."""
    robot = Robot(cell, period_ms=28, seed=1)
    robot.equip("none")
    ref = robot.tool_ref()
    robot.tool(ref)
    readings = []
    for y in (47.25, 47.5):  # the gripper's centre; LF is 12.5 mm ahead of it
        q = robot.control.solve_ik(on_contour(robot, y, D) @ np.linalg.inv(ref), robot.control.q_set)
        cell.reset_joints(q)
        readings.append(robot.control.prox_reader.distances(cell.read_ir())[1])
    robot.close()
    assert abs(readings[0] - D) < 0.3
    assert readings[1] - D > 4.0, readings
