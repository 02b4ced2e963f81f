"""Frames arithmetic of the runtime, and the arm model it plans with (sim/kinematics.py, the
one PUMA 560 kinematics, as sim/puma560.py makes it) against the tests' own DH oracle
(tests/dh_oracle.py); no simulator needed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from april_lang.runtime import frames
from sim.kinematics import ArmModel
from sim.puma560 import MODEL as arm
from tests.dh_oracle import LIMITS_DEG, LOWER, NAMED_DEG, REFERENCE_P, TABLE, UPPER, reference_fk


def random_q(rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(LOWER, UPPER)


@pytest.mark.parametrize("name", NAMED_DEG)
def test_named_poses_match_the_reference_sheet(name):
    t = arm.forward(np.radians(NAMED_DEG[name]))
    assert np.allclose(t[:3, 3], REFERENCE_P[name], atol=2e-4)


def test_forward_kinematics_matches_an_independent_dh_model():
    rng = np.random.default_rng(7)
    for _ in range(200):
        q = random_q(rng)
        assert np.allclose(arm.forward(q), reference_fk(q), atol=1e-12)


def test_the_model_is_the_reference_sheets_table():
    assert np.allclose(arm.dh, [(d, a, math.radians(alpha)) for d, a, alpha in TABLE], atol=1e-12)
    assert np.allclose(np.degrees(arm.lower), [lo for lo, _ in LIMITS_DEG])
    assert np.allclose(np.degrees(arm.upper), [hi for _, hi in LIMITS_DEG])
    assert np.allclose(np.degrees(arm.ready), NAMED_DEG["qr"])
    with pytest.raises(ValueError):
        arm.ready[0] = 1.0  # shared by all who ask for it: read-only


def test_the_model_refuses_a_table_its_inverse_kinematics_cannot_solve():
    bent = np.array(arm.dh)
    bent[4, 1] = 0.01  # a5 ≠ 0: the wrist is no longer spherical
    with pytest.raises(ValueError, match="PUMA's geometry"):
        ArmModel(bent, arm.lower, arm.upper, arm.ready)


def test_jacobian_is_the_derivative_of_forward_kinematics():
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = random_q(rng)
        jac = arm.jacobian(q)
        t0 = arm.forward(q)
        h = 1e-7
        for i in range(6):
            dq = np.zeros(6)
            dq[i] = h
            t1 = arm.forward(q + dq)
            v = (t1[:3, 3] - t0[:3, 3]) / h
            w = frames.rotation_vector(t1[:3, :3] @ t0[:3, :3].T) / h
            assert np.allclose(jac[:3, i], v, atol=1e-5)
            assert np.allclose(jac[3:, i], w, atol=1e-5)


def test_ik_round_trips_and_prefers_the_present_configuration():
    rng = np.random.default_rng(11)
    for _ in range(500):
        q = random_q(rng)
        if abs(np.linalg.det(arm.jacobian(q))) < 1e-3:
            continue  # near a singularity two solutions merge: either is right
        target = arm.forward(q)
        res = arm.solve(target, q + rng.normal(0, 0.02, 6), LOWER, UPPER)
        assert res.status == "Ok"
        assert np.allclose(arm.forward(res.q), target, atol=1e-9)
        assert np.allclose(res.q, q, atol=1e-6)


def test_ik_finds_all_eight_configurations():
    q = np.radians([10, 40, -100, 20, 30, 40])
    sols = arm.all_solutions(arm.forward(q), q)
    assert len(sols) == 8
    distinct = {tuple(np.round(s, 6)) for s in sols}
    assert len(distinct) == 8
    for s in sols:
        assert np.allclose(arm.forward(s), arm.forward(q), atol=1e-9)


def test_ik_says_out_of_reach_for_far_poses():
    far = frames.to_si(frames.trans(2000, 0, 500))
    res = arm.solve(far, arm.ready, LOWER, UPPER)
    assert res.status == "OutOfReach" and res.q is None
    inside = frames.to_si(frames.trans(0, 0, 600))  # on the shoulder axis, within d3 of it
    assert arm.solve(inside, arm.ready, LOWER, UPPER).status == "OutOfReach"


def test_ik_says_joint_limit_when_every_configuration_passes_one():
    q = np.radians([0, 90, -90, 0, 0, 0])
    target = arm.forward(q)
    tight_lower, tight_upper = LOWER.copy(), UPPER.copy()
    tight_lower[1] = tight_upper[1] = math.radians(10)  # joint 2 frozen at 10°, away from 90°
    res = arm.solve(target, q, tight_lower, tight_upper)
    assert res.status == "JointLimit"


# ---------------------------------------------------------------- frames

angles = st.floats(-179, 179)
coords = st.floats(-1000, 1000)


@settings(max_examples=200, deadline=None)
@given(coords, coords, coords, angles, st.floats(-89.5, 89.5), angles)
def test_decompose_inverts_trans(x, y, z, rx, ry, rz):
    got = frames.decompose(frames.trans(x, y, z, rx, ry, rz))
    assert np.allclose(got, (x, y, z, rx, ry, rz), atol=1e-6)


@pytest.mark.parametrize("ry", [90.0, -90.0])
def test_decompose_at_gimbal_lock_puts_the_rotation_in_rx(ry):
    f = frames.trans(1, 2, 3, 30, ry, 20)
    x, y, z, rx, ry2, rz = frames.decompose(f)
    assert rz == 0.0 and ry2 == pytest.approx(ry)
    assert np.allclose(frames.trans(x, y, z, rx, ry2, rz), f, atol=1e-9)


def test_trans_is_translation_then_fixed_axis_rotation():
    f = frames.trans(10, 20, 30, 90, 0, 0)
    assert np.allclose(f[:3, 3], (10, 20, 30))
    assert np.allclose(f[:3, :3] @ [0, 1, 0], [0, 0, 1])  # Rx(90) takes y to z
    g = frames.trans(0, 0, 0, 90, 90, 0)  # Ry(90)·Rx(90): x first, then y
    assert np.allclose(g[:3, :3], frames.rot_y(90) @ frames.rot_x(90))


def test_rot_frames_are_pure_rotations():
    f = frames.rotz(90)
    assert np.allclose(f[:3, 3], 0) and np.allclose(f @ [1, 0, 0, 1], [0, 1, 0, 1])
    assert np.allclose(
        frames.rotx(30) @ frames.roty(20), frames.trans(0, 0, 0, 30, 0, 0) @ frames.trans(0, 0, 0, 0, 20, 0)
    )


def test_inverse_compose_shift_distance():
    a = frames.trans(100, -50, 20, 10, 20, 30)
    assert np.allclose(frames.compose(a, frames.inverse(a)), np.eye(4), atol=1e-12)
    b = frames.shift(a, 1, 2, 3)
    assert np.allclose(b[:3, :3], a[:3, :3]) and np.allclose(b[:3, 3] - a[:3, 3], (1, 2, 3))
    assert frames.distance(a, b) == pytest.approx(math.sqrt(14))


def test_wrench_transform_equals_a_direct_computation():
    rng = np.random.default_rng(5)
    for _ in range(50):
        a_from_b = frames.trans(*rng.uniform(-200, 200, 3), *rng.uniform(-180, 180, 3))
        f_b, m_b = rng.normal(size=3), rng.normal(size=3)
        # the force f_b acts at the point r_b (in b) together with a pure couple m0
        r_b = rng.normal(size=3) * 0.1
        m0 = m_b - np.cross(r_b, f_b)
        got = frames.wrench_transform(a_from_b) @ np.concatenate([f_b, m_b])
        rot, p = a_from_b[:3, :3], a_from_b[:3, 3] / 1000.0
        r_a = rot @ r_b + p
        f_a = rot @ f_b
        m_a = np.cross(r_a, f_a) + rot @ m0
        assert np.allclose(got, np.concatenate([f_a, m_a]), atol=1e-12)


def test_twist_point_shift_matches_rigid_body_motion():
    rng = np.random.default_rng(9)
    v, w = rng.normal(size=3), rng.normal(size=3)
    offset = rng.normal(size=3)
    h = 1e-7
    # move the origin point and the offset point by the rigid motion for a short time
    rot = frames.rotation_from_vector(w * h)
    moved = rot @ offset + v * h
    expected_v = (moved - offset) / h
    got = frames.shift_twist_point(np.concatenate([v, w]), offset)
    assert np.allclose(got[:3], expected_v, atol=1e-5) and np.allclose(got[3:], w)


def test_interpolate_ends_and_midpoint():
    a = frames.trans(0, 0, 0, 0, 0, 0)
    b = frames.trans(100, 0, 0, 0, 0, 90)
    assert np.allclose(frames.interpolate(a, b, 0.0), a)
    assert np.allclose(frames.interpolate(a, b, 1.0), b)
    mid = frames.decompose(frames.interpolate(a, b, 0.5))
    assert np.allclose(mid, (50, 0, 0, 0, 0, 45), atol=1e-9)


def test_unit_conversions_round_trip():
    f = frames.trans(100, 200, 300, 10, 20, 30)
    assert np.allclose(frames.to_si(f)[:3, 3], (0.1, 0.2, 0.3))
    assert np.allclose(frames.from_si(frames.to_si(f)), f)
