"""The compliant contact element and the wrench the wrist sensor sees."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from sim.backend import tool_gravity_wrench
from sim.cell import TABLE_TOP, WORK_POSE_DEG
from sim.contact import (
    CONTACT_STIFFNESS,
    DEFAULT_SURFACE,
    FRICTION_MU,
    Box,
    ContactElement,
    Obstacles,
    peg_spheres,
    sphere_depths,
)
from sim.puma560 import MODEL
from sim.simcell import SimCell

TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
QR = np.radians([0, 90, -90, 0, 0, 0])
SEED = np.radians(WORK_POSE_DEG)
BARE_TABLE = (0.70, -0.15)  # a spot of the table with nothing on it


@pytest.fixture(scope="module")
def sim():
    """The contact element's mechanics, tested against the one known soft contact of
    sim/contact.py (DEFAULT_SURFACE, 2 N/mm, nothing in series); the materials' own contact
    is tests/test_workcell.py's and tests/test_rigid_contact.py's."""
    cell = SimCell(seed=1)
    cell.set_surfaces(DEFAULT_SURFACE, series_compliance=0.0)
    pb.enableJointForceTorqueSensor(cell.arm, cell.sensor_joint, True, physicsClientId=cell.client)
    yield cell
    cell.close()


def tip_pose_joints(sim: SimCell, tip, rotation=TOOL_DOWN) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = np.asarray(tip) - rotation @ sim.equipped().tip[:3, 3]
    q = MODEL.solve(t, SEED).q
    assert q is not None
    return q


def settle_at(sim: SimCell, tip, seconds: float = 0.3) -> None:
    sim.reset_joints(tip_pose_joints(sim, tip))
    sim.step(seconds)


def sensor_rotation(sim: SimCell) -> np.ndarray:
    return sim.flange_pose()[:3, :3] @ sim.sensor_frame()[:3, :3]


def mean_reading(sim: SimCell, n: int = 40) -> np.ndarray:
    return np.mean([sim.read_force() for _ in range(n)], axis=0)


# ------------------------------------------------------------ geometry alone


def test_sphere_depths_against_one_box():
    box = Obstacles([Box("b", np.eye(4), np.array([0.1, 0.1, 0.1]))])
    centers = np.array([[0.0, 0.0, 0.104], [0.0, 0.0, 0.2], [0.0, 0.05, 0.095], [0.103, 0.103, 0.0]])
    radii = np.array([0.005, 0.005, 0.002, 0.005])
    touches = {i: (d, n, p) for i, d, n, p in sphere_depths(centers, radii, box)}
    assert set(touches) == {0, 2, 3}
    d, n, p = touches[0]
    assert d == pytest.approx(0.001) and np.allclose(n, [0, 0, 1]) and np.allclose(p, [0, 0, 0.1])
    d, n, _ = touches[2]  # centre inside, 5 mm under the top face
    assert d == pytest.approx(0.007) and np.allclose(n, [0, 0, 1])
    d, n, _ = touches[3]  # beside a vertical edge: normal along the diagonal
    assert d == pytest.approx(0.005 - 0.003 * np.sqrt(2)) and np.allclose(n, [np.sqrt(0.5), np.sqrt(0.5), 0])


def test_a_sphere_deep_in_a_thin_box_pushes_out_the_way_it_came_in():
    slab = Obstacles([Box("slab", np.eye(4), np.array([0.1, 0.1, 0.01]))])  # 20 mm thick
    center, radius = np.array([[0.0, 0.0, -0.004]]), np.array([0.005])  # 14 mm under the top
    ((_, depth, n, _),) = sphere_depths(center, radius, slab)
    assert np.allclose(n, [0, 0, -1]) and depth == pytest.approx(0.011)  # the nearest face: the bottom
    ((_, depth, n, p),) = sphere_depths(center, radius, slab, {0: np.array([0.0, 0.0, 1.0])})
    assert np.allclose(n, [0, 0, 1]) and depth == pytest.approx(0.019) and np.allclose(p, [0, 0, 0.01])


def test_a_sphere_over_an_edge_between_two_boxes_feels_one_surface():
    left = Box(
        "l", np.array([[1, 0, 0, -0.05], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]), np.full(3, 0.05)
    )
    right = Box(
        "r", np.array([[1, 0, 0, 0.05], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]), np.full(3, 0.05)
    )
    touches = sphere_depths(np.array([[0.0, 0.0, 0.053]]), np.array([0.005]), Obstacles([left, right]))
    assert len(touches) == 1
    assert touches[0][1] == pytest.approx(0.002)


# ------------------------------------------------------------ the load at rest


@pytest.mark.parametrize("tool", ["peg", "sharp_peg", "none"])
def test_at_rest_the_sensor_reads_the_tools_weight_in_its_own_axes(sim, tool):
    sim.equip(tool)
    poses = [
        QR,
        tip_pose_joints(sim, (0.6, -0.15, 0.7)),
        np.radians([0, 0, -90, 0, 0, 0]),
        np.radians([20, 60, -150, 30, 60, 40]),
    ]
    for q in poses:
        sim.reset_joints(q)
        sim.step(0.2)
        expected = tool_gravity_wrench(sim.equipped(), sensor_rotation(sim))
        assert np.allclose(sim.true_wrench(), expected, atol=1e-3)
        reading = mean_reading(sim)
        assert np.abs(reading[:3] - expected[:3]).max() < 0.2
        assert np.abs(reading[3:] - expected[3:]).max() < 0.01
    sim.equip("peg")


def test_the_loads_differ_by_tool(sim):
    tools = sim.tools()
    assert set(tools) == {"peg", "sharp_peg", "none"}
    assert tools["none"].mass < tools["sharp_peg"].mass < tools["peg"].mass
    assert np.allclose(tools["none"].tip, sim.gripper_frame())
    assert tools["peg"].tip[2, 3] > sim.gripper_frame()[2, 3] + 0.02  # the peg sticks out past the fingers
    assert sim.equip("sharp_peg").name == "sharp_peg" and sim.equipped().name == "sharp_peg"
    sim.equip("peg")
    with pytest.raises(ValueError, match="peg"):
        sim.equip("hammer")


# ------------------------------------------------------------ pressing and sliding


@pytest.mark.parametrize("depth", [0.001, 0.0025, 0.005])
def test_pressing_the_peg_on_the_table_reads_the_spring_force(sim, depth):
    x, y = BARE_TABLE
    settle_at(sim, (x, y, TABLE_TOP - depth), 0.5)
    expected = CONTACT_STIFFNESS * depth  # 2.5 mm → 5 N
    gravity = tool_gravity_wrench(sim.equipped(), sensor_rotation(sim))
    contact = sim.contact()
    assert contact is not None and contact.force[2] == pytest.approx(expected, rel=0.01)
    pressed = sim.true_wrench() - gravity
    assert pressed[2] == pytest.approx(expected, rel=0.01)  # along the tool's +Z, positive
    assert np.abs(pressed[[0, 1, 3, 4, 5]]).max() < 1e-3
    assert mean_reading(sim)[2] - gravity[2] == pytest.approx(expected, abs=0.15)


def test_the_contact_is_steady_not_a_limit_cycle(sim):
    x, y = BARE_TABLE
    settle_at(sim, (x, y, TABLE_TOP - 0.0025), 0.3)
    forces = []
    for _ in range(500):
        sim.step(0.001)
        forces.append(sim.contact().force[2])
    assert np.ptp(forces) < 0.01


def test_the_wrench_agrees_with_pybullets_joint_sensor(sim):
    """pybullet's reaction at the fixed joint under the sensor (about the gripper link's
    centre of mass) is the same wrench, moved to the sensor origin."""
    x, y = BARE_TABLE
    settle_at(sim, (x, y, TABLE_TOP - 0.003), 0.3)
    sim.command_cartesian_velocity(np.array([0.0, 0.02, 0.0, 0.0, 0.0, 0.0]))
    sim.step(0.2)
    state = pb.getJointState(sim.arm, sim.sensor_joint, physicsClientId=sim.client)
    link = pb.getLinkState(sim.arm, sim.sensor_joint, physicsClientId=sim.client)
    theirs = np.array(state[2])
    com_in_sensor = np.array(link[2])  # the gripper link's inertial origin in its frame (= sensor frame)
    theirs[3:] += np.cross(com_in_sensor, theirs[:3])
    mine = sim.true_wrench()
    sim.hold()
    assert np.abs(mine[3:]).max() > 0.1  # friction makes a real moment
    assert np.allclose(mine, theirs, atol=0.02)


def test_sliding_feels_coulomb_friction_against_the_motion(sim):
    x, y = BARE_TABLE
    settle_at(sim, (x, y - 0.05, TABLE_TOP - 0.004), 0.3)
    sim.command_cartesian_velocity(np.array([0.0, 0.02, 0.0, 0.0, 0.0, 0.0]))
    sim.step(0.3)
    f = sim.contact().force
    sim.hold()
    assert f[2] == pytest.approx(CONTACT_STIFFNESS * 0.004, rel=0.02)
    assert f[1] == pytest.approx(-FRICTION_MU * f[2], rel=0.02)  # on the tool, against +y
    assert abs(f[0]) < 1e-3


def test_the_contact_only_pushes(sim):
    x, y = BARE_TABLE
    settle_at(sim, (x, y, TABLE_TOP - 0.002), 0.3)
    sim.command_cartesian_velocity(np.array([0.0, 0.0, 0.5, 0.0, 0.0, 0.0]))  # pull away fast
    normals = []
    for _ in range(20):
        sim.step(0.001)
        c = sim.contact()
        normals.append(0.0 if c is None else c.force[2])
    sim.hold()
    assert min(normals) >= 0.0
    assert normals[-1] == 0.0


def test_the_sharp_peg_touches_with_its_point(sim):
    sim.equip("sharp_peg")
    x, y = BARE_TABLE
    settle_at(sim, (x, y, TABLE_TOP - 0.0025), 0.3)
    c = sim.contact()
    assert c is not None and c.points == 1
    assert c.force[2] == pytest.approx(5.0, rel=0.05)
    sim.equip("peg")


def test_an_empty_gripper_touches_with_its_fingers(sim):
    sim.equip("none")
    x, y = BARE_TABLE
    settle_at(sim, (x, y, TABLE_TOP - 0.001), 0.3)
    c = sim.contact()
    assert c is not None and c.points == 2
    assert c.force[2] == pytest.approx(2 * CONTACT_STIFFNESS * 0.001, rel=0.05)
    sim.equip("peg")


def test_the_peg_goes_into_the_hole_and_stops_on_its_walls(sim):
    hole = sim.objects()["hole"][:3, 3]
    settle_at(sim, hole + np.array([0.0, 0.0, -0.010]), 0.3)  # 10 mm down the hole, centred
    assert sim.contact() is None  # clearance all round
    settle_at(sim, hole + np.array([0.0015, 0.0, -0.010]), 0.3)  # pushed 1.1 mm past the wall
    c = sim.contact()
    assert c is not None and c.force[0] < -1.0  # the wall pushes back along −x


def test_the_load_s_inertia_shows_when_the_arm_accelerates(sim):
    """Starting to move up at v, the reading beyond the gravity load integrates to m·v."""
    sim.reset_joints(tip_pose_joints(sim, (0.6, -0.15, 0.6)))
    sim.step(0.05)
    v = 0.05
    sim.command_cartesian_velocity(np.array([0.0, 0.0, v, 0.0, 0.0, 0.0]))
    impulse = 0.0
    for _ in range(100):
        sim.step(0.001)
        r = sensor_rotation(sim)
        extra = sim.true_wrench()[:3] - tool_gravity_wrench(sim.equipped(), r)[:3]
        impulse += (r @ extra)[2] * 0.001
    sim.hold()
    assert impulse == pytest.approx(sim.equipped().mass * v, rel=0.1)


def test_the_load_s_inertia_shows_when_the_gripper_turns_about_the_tip(sim):
    """Starting to turn at ω about the peg's tip, the reading beyond the gravity load
    integrates to m·(ω × r) with r from the tip to the load's centre of mass (the gripper's
    mostly, 112 mm up the flange axis), not to the tool link's (28 mm): the load is rigid."""
    sim.reset_joints(tip_pose_joints(sim, (0.6, -0.15, 0.6)))
    sim.step(0.05)
    flange, tool = sim.flange_pose(), sim.equipped()
    tip = (flange @ tool.tip)[:3, 3]
    com = (flange @ sim.sensor_frame() @ np.append(tool.com, 1.0))[:3]
    w = np.array([0.3, 0.0, 0.0])  # rad/s about the world's x, through the tip
    sim.command_cartesian_velocity(np.concatenate([np.cross(w, flange[:3, 3] - tip), w]))
    impulse = np.zeros(3)
    for _ in range(60):
        sim.step(0.001)
        r = sensor_rotation(sim)
        extra = sim.true_wrench()[:3] - tool_gravity_wrench(tool, r)[:3]
        impulse += (r @ extra) * 0.001
    sim.hold()
    sim.step(0.1)
    expected = tool.mass * np.cross(w, com - tip)
    assert np.linalg.norm(expected) > 0.02  # 0.73 kg at 0.3 rad/s and 112 mm: 0.025 N·s
    assert np.allclose(impulse, expected, atol=0.1 * np.linalg.norm(expected))


def test_pressing_too_hard_saturates_the_reading_at_the_rated_force(sim):
    x, y = BARE_TABLE
    settle_at(sim, (x, y, TABLE_TOP + 0.002), 0.1)
    sim.command_cartesian_velocity(np.array([0.0, 0.0, -0.02, 0.0, 0.0, 0.0]))
    pushes = []
    for _ in range(130):  # down 26 mm: 24 mm into the 30 mm table top, deeper than half of it
        sim.step(0.01)
        pushes.append(sim.contact().force[2] if sim.contact() is not None else 0.0)
    sim.hold()
    sim.step(0.1)
    true = sim.true_wrench()
    reading = sim.read_force()
    sim.reset_joints(QR)
    assert np.all(np.diff(pushes) >= -1e-6)  # it only ever pushed harder: the table never let go
    assert true[2] > 58.8
    assert reading[2] == pytest.approx(58.8)  # 6 kg, the rated maximum


def test_the_broad_and_mid_phases_leave_out_no_touch(sim):
    """The contact element's touches, tick by tick over a random walk of the tool through
    the contour and the plate, are those of every sphere against every box."""
    spheres = peg_spheres(0.025, 0.005, shaft_from=0.0)
    element = ContactElement(Obstacles(sim.cell.boxes), spheres)
    everything = Obstacles(sim.cell.boxes)
    rng, touched = np.random.default_rng(3), 0
    for start in (sim.objects()["contour"][:3, 3], sim.objects()["hole"][:3, 3]):
        position, angles = start + np.array([0.0, 0.0, -0.02]), np.zeros(3)
        for _ in range(400):
            position = position + rng.normal(0.0, 0.0015, 3)  # up to ~1.5 m/s at 1 ms
            angles = angles + rng.normal(0.0, 0.01, 3)
            rotation = pb.getMatrixFromQuaternion(pb.getQuaternionFromEuler(angles.tolist()))
            r = np.array(rotation).reshape(3, 3)
            element.may_touch(position)
            got = element.wrench(position.tolist(), rotation, position.tolist(), (0, 0, 0), (0, 0, 0))
            want = sphere_depths(position + spheres.centers @ r.T, spheres.radii, everything)
            assert (0 if got is None else got.points) == len(want)
            touched += len(want) > 0
    assert 100 < touched < 700  # it did touch, and not all the time
