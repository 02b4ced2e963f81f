"""The cell tick's plain-float paths against the numpy forms they replace: the very same floats
(a last-bit change shows in a trace). docs/performance.md, Control loop, the sim tick."""

from __future__ import annotations

import numpy as np
import pytest

from sim import puma560 as P
from sim.arm import _stepped_within_limits, _within_limits, dls_matrix, scale_to_limits
from sim.simcell import SimCell


@pytest.fixture(scope="module")
def cell():
    sim = SimCell(seed=0)
    yield sim
    sim.close()


def test_the_stepped_set_point_is_numpys_sum_within_the_limits():
    rng = np.random.default_rng(17)
    span = P.UPPER - P.LOWER
    for _ in range(2000):
        q = P.LOWER + rng.uniform(-0.1, 1.1, 6) * span  # some beyond the limits
        step = rng.normal(0.0, 10.0 ** rng.integers(-8, 0), 6)
        want = _within_limits(q + step)
        got = _stepped_within_limits(q.tolist(), step.tolist())
        assert np.array_equal(np.array(got), want)
        assert all(type(v) is float for v in got)
    at_limits = _stepped_within_limits(P.UPPER.tolist(), [0.0] * 6)
    assert at_limits == P.UPPER.tolist()


def test_the_alter_tick_moves_the_set_point_as_its_numpy_form(cell):
    servo = cell.servo
    twist = np.array([0.0002, -0.00015, 0.0005, 0.001, -0.0005, 0.00025])  # J⁺ kept 3 ticks at 1×
    for fast, ticks in ((1.0, 3), (8000.0, 1)):  # within the speed limits, and scaled down to them
        cell.hold()
        cell.command_cartesian_velocity(twist * fast)
        q = servo.target
        velocity = scale_to_limits(dls_matrix(servo.jacobian_at(q.tolist())) @ (twist * fast))
        for _ in range(ticks):  # J⁺ made on the first tick, kept while the set-point moves < ALTER_DRIFT
            servo.tick_update()
            q = _within_limits(q + velocity * servo.tick)
            assert np.array_equal(servo.target, q)
            assert np.array_equal(servo.target_velocity, velocity)
        limited = np.abs(velocity) / P.VELOCITY_LIMIT
        assert limited.max() == pytest.approx(1.0) if fast > 1.0 else limited.max() < 1.0
    cell.hold()


def test_the_set_point_reads_back_as_it_was_set(cell):
    servo = cell.servo
    q = np.array([0.1, -0.2, 0.3, 1e-17, -0.0, 2.5])
    servo.target = q
    assert np.array_equal(servo.target, q)
    assert isinstance(servo.target, np.ndarray) and servo.target is not servo.target
    cell.hold()


def test_the_sensor_read_is_its_numpy_form_clipped_or_not():
    """ForceTorqueSensor.read leaves out the final clip while no channel can take a component
    past its rating: the same reading, bit for bit, as the signal chain written in full."""
    from sim.sensors.force import ADC_MAX, ADC_MIN, RATED, ForceTorqueSensor

    fast, plain = ForceTorqueSensor(np.random.default_rng(5)), ForceTorqueSensor(np.random.default_rng(5))
    rng, clipped = np.random.default_rng(6), 0
    for _ in range(3000):
        wrench = RATED * rng.uniform(-1.0, 1.0, 6) * 10.0 ** rng.uniform(-3.0, 0.5)  # some beyond the ratings
        counts = plain._gauge_noise() + plain._counts_per_newton @ wrench
        counts = np.clip(np.rint(counts), ADC_MIN, ADC_MAX)
        want = np.clip(plain._k_per_count @ counts, -RATED, RATED)
        got = fast.read(wrench)
        assert np.array_equal(got, want) and np.array_equal(fast.last_counts, counts)
        clipped += bool(np.any(np.abs(plain._k_per_count @ counts) > RATED))
    assert 100 < clipped < 2900  # both paths were taken


def test_the_cells_rigid_bodies_meet_rays_as_multibodies_did(monkeypatch):
    """The cell's static bodies are rigid bodies (pybullet's maximal coordinates: no dynamics
    in the step); rays and the broad phase see them as the multibodies they were, bit for bit."""
    import pybullet as pb

    from sim.cell import build_cell

    rigid, multi, real = pb.connect(pb.DIRECT), pb.connect(pb.DIRECT), pb.createMultiBody
    try:
        build_cell(rigid)
        monkeypatch.setattr(pb, "createMultiBody", lambda *a, useMaximalCoordinates=False, **k: real(*a, **k))
        build_cell(multi)
        rng = np.random.default_rng(2)
        starts = rng.uniform([-0.2, -1.0, 0.0], [1.2, 1.0, 1.2], (1000, 3))
        ends = (starts + rng.normal(0.0, 0.5, (1000, 3))).tolist()
        hits = [
            pb.rayTestBatch(starts.tolist(), ends, numThreads=1, physicsClientId=c) for c in (rigid, multi)
        ]
        assert hits[0] == hits[1]
        assert sum(hit[0] >= 0 for hit in hits[0]) > 100  # many met a box
        low, high = [0.3, -0.4, 0.3], [0.9, 0.4, 0.6]
        near = [pb.getOverlappingObjects(low, high, physicsClientId=c) for c in (rigid, multi)]
        assert near[0] == near[1] and len(near[0]) > 1
    finally:
        pb.disconnect(rigid)
        pb.disconnect(multi)


def test_numpys_dot_is_its_matmul_on_the_ticks_shapes():
    """The servo's J⁺·twist and the sensor's two products use ndarray.dot (the same BLAS call
    as @, with less of numpy's wrapping around it): the same floats."""
    rng = np.random.default_rng(8)
    for _ in range(3000):
        a = rng.normal(0.0, 10.0 ** rng.integers(-6, 4), (6, 6))
        x = rng.normal(0.0, 10.0 ** rng.integers(-6, 4), 6)
        assert np.array_equal(a.dot(x), a @ x)


def test_a_teleport_into_a_touch_touches_on_the_first_tick(cell):
    """The broad phase is made again by the tool's travel, not by a count of ticks: a tool
    put at once into the table (reset_joints, 0.4 m from where it was) feels it on the next
    tick, as testing every sphere against every box does."""
    import pybullet as pb

    from sim.cell import TABLE_TOP, WORK_POSE_DEG
    from sim.contact import sphere_depths
    from sim.puma560 import MODEL

    down = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
    for _ in range(3):  # the broad phase made at READY, and counted on a few ticks
        cell.reset_joints(P.QR)
        cell.step(cell.tick)
        t = np.eye(4)
        t[:3, :3] = down
        t[:3, 3] = np.array([0.70, -0.15, TABLE_TOP - 0.002]) - down @ cell.equipped().tip[:3, 3]
        cell.reset_joints(MODEL.solve(t, np.radians(WORK_POSE_DEG)).q)
        state = cell._state
        r = np.array(pb.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        spheres = cell._contact.spheres
        want = sphere_depths(
            np.array(state[4]) + spheres.centers @ r.T, spheres.radii, cell._contact.obstacles
        )
        cell.step(cell.tick)
        assert want and cell.contact() is not None and cell.contact().points == len(want)
    cell.hold()
    cell.reset_joints(P.QR)
