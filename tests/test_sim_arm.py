"""The simulated PUMA 560 against the tests' own DH oracle (tests/dh_oracle.py): its links,
the arm model it publishes, the servo and the ALTER channel."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from sim.backend import ArmModel, RobotBackend
from sim.cell import WORK_POSE_DEG
from sim.simcell import SimCell
from tests.dh_oracle import LIMITS_DEG, NAMED_DEG, REFERENCE_P, reference_frames

TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])


def rotation_error_deg(r1: np.ndarray, r2: np.ndarray) -> float:
    c = (np.trace(r1.T @ r2) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def link_pose(sim: SimCell, link: int) -> np.ndarray:
    s = pb.getLinkState(sim.arm, link, computeForwardKinematics=1, physicsClientId=sim.client)
    t = np.eye(4)
    t[:3, :3] = np.array(pb.getMatrixFromQuaternion(s[5])).reshape(3, 3)
    t[:3, 3] = s[4]
    return t


@pytest.fixture(scope="module")
def sim():
    cell = SimCell(seed=0)
    yield cell
    cell.close()


def configurations() -> list[np.ndarray]:
    qs = [np.radians(v) for v in NAMED_DEG.values()]
    rng = np.random.default_rng(560)
    lo, hi = np.radians(np.array(LIMITS_DEG, dtype=float)).T
    qs += list(rng.uniform(lo, hi, size=(50, 6)))
    return qs


def test_simcell_is_a_robot_backend(sim):
    assert isinstance(sim, RobotBackend)
    lo, hi = sim.arm_model().lower, sim.arm_model().upper
    assert np.allclose(np.degrees(lo), [a for a, _ in LIMITS_DEG])
    assert np.allclose(np.degrees(hi), [b for _, b in LIMITS_DEG])
    assert np.all(sim.velocity_limits() > 0)


def test_reference_dh_model_matches_the_printed_checks():
    for name, q in NAMED_DEG.items():
        p = reference_frames(np.radians(q))[-1][:3, 3]
        assert np.allclose(p, REFERENCE_P[name], atol=1e-4), name


def test_flange_and_dh_frames_equal_the_dh_model(sim):
    links = {
        pb.getJointInfo(sim.arm, i, physicsClientId=sim.client)[12].decode(): i
        for i in range(sim.flange_link + 1)
    }
    worst_p, worst_r = 0.0, 0.0
    for q in configurations():
        sim.reset_joints(q)
        ref = reference_frames(q)
        assert np.allclose(sim.joint_positions(), q, atol=1e-12)
        poses = [link_pose(sim, links[f"dh{i}"]) for i in range(1, 6)] + [sim.flange_pose()]
        for mine, theirs in zip(poses, ref, strict=True):
            worst_p = max(worst_p, float(np.abs(mine[:3, 3] - theirs[:3, 3]).max()))
            worst_r = max(worst_r, rotation_error_deg(mine[:3, :3], theirs[:3, :3]))
    assert worst_p < 1e-5  # 0.01 mm
    assert worst_r < 1e-3  # degrees


def test_jacobian_is_the_derivative_of_the_flange_pose(sim):
    rng = np.random.default_rng(7)
    for q in [np.radians(NAMED_DEG["qn"])] + list(rng.uniform(-1.0, 1.0, size=(5, 6))):
        sim.reset_joints(q)
        j = sim.arm_model().jacobian(sim.joint_positions())
        eps = 1e-6
        for k in range(6):
            dq = np.zeros(6)
            dq[k] = eps
            t1, t0 = reference_frames(q + dq)[-1], reference_frames(q - dq)[-1]
            v = (t1[:3, 3] - t0[:3, 3]) / (2 * eps)
            dr = (t1[:3, :3] - t0[:3, :3]) / (2 * eps) @ reference_frames(q)[-1][:3, :3].T
            w = np.array([dr[2, 1], dr[0, 2], dr[1, 0]])
            assert np.allclose(j[:3, k], v, atol=1e-6)
            assert np.allclose(j[3:, k], w, atol=1e-6)
        assert np.allclose(sim.servo.jacobian_at(q.tolist()), j, atol=1e-9)  # the ALTER channel's


def working_pose(sim: SimCell, tip=(0.70, -0.15, 0.50)) -> np.ndarray:
    """Joints with the peg pointing straight down and its tip at `tip` (world, m)."""
    t = np.eye(4)
    t[:3, :3] = TOOL_DOWN
    t[:3, 3] = np.asarray(tip) - TOOL_DOWN @ sim.equipped().tip[:3, 3]
    q = sim.arm_model().solve(t, np.radians(WORK_POSE_DEG)).q
    assert q is not None
    return q


def test_a_pose_held_under_gravity_does_not_drift(sim):
    for q in (working_pose(sim), np.radians(NAMED_DEG["qs"])):
        sim.reset_joints(q)
        sim.step(0.5)
        start = sim.flange_pose()
        sim.step(10.0)
        end = sim.flange_pose()
        assert np.linalg.norm(end[:3, 3] - start[:3, 3]) < 5e-5  # 0.05 mm
        assert rotation_error_deg(end[:3, :3], start[:3, :3]) < 0.01
        # and the servo holds it where it was told to, not just somewhere still
        assert np.abs(sim.joint_positions() - q).max() < np.radians(0.01)


def test_command_joints_tracks_a_trajectory(sim):
    q0 = working_pose(sim)
    sim.reset_joints(q0)
    amplitude, period = np.radians([10, 8, 8, 15, 15, 20]), 2.0
    w = 2 * np.pi / period
    worst = 0.0
    for k in range(200):  # a 10 ms set-point stream with feed-forward velocities
        t = 0.01 * k
        sim.command_joints(q0 + amplitude * (1 - np.cos(w * t)), amplitude * w * np.sin(w * t))
        sim.step(0.01)
        reference = q0 + amplitude * (1 - np.cos(w * (t + 0.01)))  # where the trajectory is now
        worst = max(worst, float(np.abs(sim.joint_positions() - reference).max()))
    assert worst < np.radians(0.1)


def test_a_far_goal_is_approached_within_the_speed_limits(sim):
    q0 = working_pose(sim)
    sim.reset_joints(q0)
    goal = q0 + np.radians([30, -20, 20, 40, -30, 60])
    sim.command_joints(goal)
    fastest = np.zeros(6)
    for _ in range(200):
        sim.step(0.01)
        fastest = np.maximum(fastest, np.abs(sim.joint_velocities()))
    assert np.all(fastest <= sim.velocity_limits() * 1.05)
    assert np.any(fastest >= sim.velocity_limits() * 0.9)  # it did go at the limit
    assert np.abs(sim.joint_positions() - goal).max() < np.radians(0.01)


@pytest.mark.parametrize(
    "twist",
    [
        np.array([0.0, 0.05, 0.0, 0.0, 0.0, 0.0]),
        np.array([0.03, 0.0, -0.04, 0.0, 0.0, 0.0]),
        np.array([0.0, 0.0, 0.0, 0.2, 0.0, 0.0]),
    ],
)
def test_cartesian_velocity_moves_the_flange_as_commanded(sim, twist):
    sim.reset_joints(working_pose(sim))
    start = sim.flange_pose()
    sim.command_cartesian_velocity(twist)
    sim.step(0.5)
    sim.hold()
    sim.step(0.05)
    end = sim.flange_pose()
    moved = end[:3, 3] - start[:3, 3]
    # a pure rotation about the flange origin leaves the origin where it was
    assert np.allclose(moved, twist[:3] * 0.5, atol=2e-4)
    r = end[:3, :3] @ start[:3, :3].T
    turned = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) / 2
    assert np.allclose(turned, np.sin(twist[3:] * 0.5), atol=2e-3)


def test_the_cartesian_command_keeps_to_the_joint_speed_limits(sim):
    sim.reset_joints(working_pose(sim))
    sim.command_cartesian_velocity(np.array([0.0, 0.0, 0.0, 0.0, 0.0, 20.0]))  # far too fast
    fastest = np.zeros(6)
    for _ in range(20):
        sim.step(0.005)
        fastest = np.maximum(fastest, np.abs(sim.joint_velocities()))
    sim.hold()
    # the set-point keeps to the limits; the arm overshoots them a little while it
    # catches up with a set-point that started at full speed
    assert np.all(fastest <= sim.velocity_limits() * 1.1)
    assert fastest[5] > 0.9 * sim.velocity_limits()[5]


def test_the_committed_urdf_is_the_generators_output():
    from sim.make_urdf import URDF_PATH, urdf_text

    assert URDF_PATH.read_text() == urdf_text()  # regenerate with: python -m sim.make_urdf


class CalibratedCell:
    """The cell behind a backend whose arm model differs from the cell's own (joint 1 limited
    to ±10°), as a real arm's calibrated model would: the runtime must plan with it."""

    def __init__(self, cell: SimCell) -> None:
        self.cell = cell
        model = cell.arm_model()
        lower, upper = np.array(model.lower), np.array(model.upper)
        lower[0], upper[0] = np.radians(-10.0), np.radians(10.0)
        self.model = ArmModel(model.dh, lower, upper, model.ready)

    def __getattr__(self, name):
        return getattr(self.cell, name)

    def arm_model(self) -> ArmModel:
        return self.model


def test_the_runtime_plans_with_the_arm_model_its_backend_publishes(sim):
    from april_lang.runtime.errors import SafetyStop
    from april_lang.runtime.robot import Robot

    sim.reset_joints(np.radians(NAMED_DEG["qr"]))
    robot = Robot(CalibratedCell(sim), period_ms=28)
    with pytest.raises(SafetyStop, match="joint 1 = 20.00 is outside -10 .. 10"):
        robot.movej(20, 90, -90, 0, 0, 0)
    turned = reference_frames(np.radians([20, 90, -90, 0, 0, 0]))[-1]  # reachable by the cell's own model
    assert sim.arm_model().solve(turned, sim.joint_positions()).status == "Ok"
    turned_mm = turned.copy()
    turned_mm[:3, 3] *= 1000.0
    assert robot.control.solve_ik(turned_mm, sim.joint_positions()) is None
    assert robot.control.refused_status.name == "JointLimit"


class ReticentCell:
    """The cell behind a backend that knows none of the optional figures, as a real arm's
    backend may: each answers None."""

    def __init__(self, cell: SimCell) -> None:
        self.cell = cell

    def __getattr__(self, name):
        return getattr(self.cell, name)

    def max_contact_stiffness(self):
        return None

    def effective_mass(self, q, direction):
        return None

    def servo_gain(self):
        return None

    def inertia_window(self):
        return None

    def touching(self):
        return None

    def scene(self):
        return None

    def snapshot(self, path, width=800, height=600):
        return None


def test_a_backend_without_the_optional_figures_gets_the_stated_defaults(sim, tmp_path):
    from april_lang.runtime import controller, stability
    from april_lang.runtime import robot as R

    sim.reset_joints(np.radians(NAMED_DEG["qr"]))
    robot = R.Robot(ReticentCell(sim), period_ms=28, snapshot_path=str(tmp_path / "cell.png"))
    assert robot.control.max_contact_stiffness == controller.DEFAULT_STIFFNESS_BOUND
    loop = stability.loop_parameters(robot.control)
    assert loop.servo_gain == stability.SERVO_GAIN and loop.inertia_window == 1
    assert robot.run_info().scene is None and robot.control.approach.solids is None  # no slowing down
    assert robot.movej(0, 80, -90, 0, 0, 0).name == "Ok"  # it moves all the same
    with pytest.raises(OSError, match="takes no pictures"):
        robot.close()
    assert not (tmp_path / "cell.png").exists()


def test_a_backend_subclassing_the_protocol_inherits_none_for_the_optional_methods_only():
    class Bare(RobotBackend):
        pass

    bare = Bare()
    assert bare.servo_gain() is None and bare.scene() is None and bare.touching() is None
    with pytest.raises(NotImplementedError):
        bare.read_force()  # a required method left out fails loudly
