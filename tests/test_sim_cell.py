"""The cell: objects where docs/workcell.md says, reachable, with materials; sensors wired in;
determinism; pictures."""

from __future__ import annotations

import zlib

import numpy as np
import pybullet as pb
import pytest

from sim.backend import IR_NAMES
from sim.cell import PROFILE_Y, TABLE_TOP, WORK_POSE_DEG, contour_height
from sim.puma560 import MODEL
from sim.simcell import SimCell

TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
SEED = np.radians(WORK_POSE_DEG)
QR = np.radians([0, 90, -90, 0, 0, 0])


@pytest.fixture(scope="module")
def sim():
    cell = SimCell(seed=5)
    yield cell
    cell.close()


def ray_down(sim: SimCell, x: float, y: float) -> tuple[int, float]:
    """(body, height) of the first surface under (x, y), from 1 m above the table."""
    body, _, fraction, _, _ = pb.rayTest([x, y, 1.4], [x, y, 0.0], physicsClientId=sim.client)[0]
    return body, 1.4 - 1.4 * fraction


def rot_x(deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def flange_for_tip(sim: SimCell, tip_world: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = tip_world - rotation @ sim.equipped().tip[:3, 3]
    return t


# ------------------------------------------------------------ where things are


def test_the_named_objects_are_where_the_docs_say(sim):
    objects = sim.objects()
    assert {"table", "contour", "plate", "hole"} <= set(objects)
    assert len([n for n in objects if n.startswith("sample_")]) >= 3
    # the numbers of docs/workcell.md
    assert np.allclose(objects["table"][:3, 3], [0.60, -0.05, 0.40])
    assert np.allclose(objects["contour"][:3, 3], [0.55, -0.31, 0.44])
    assert np.allclose(objects["plate"][:3, 3], [0.55, 0.20, 0.42])
    assert np.allclose(objects["hole"][:3, 3], [0.55, 0.17, 0.42])
    for name, frame in objects.items():
        assert np.allclose(frame[:3, :3], np.eye(3)), name  # +Z up, axes of the world
        if name not in ("hole", "table"):  # the frame is on the top surface
            assert ray_down(sim, frame[0, 3], frame[1, 3])[1] == pytest.approx(frame[2, 3], abs=1e-4), name
    assert ray_down(sim, 0.70, -0.15)[1] == pytest.approx(objects["table"][2, 3], abs=1e-4)


def test_the_contour_profile_runs_along_its_y_with_the_documented_heights(sim):
    origin = sim.objects()["contour"][:3, 3]
    ys = np.linspace(0.002, 0.318, 80)
    # Bullet's ray test rounds a box's convex edges by a fraction of a millimetre: leave
    # out 3 mm either side of the breakpoints
    ys = ys[np.min(np.abs(ys[:, None] - np.array(PROFILE_Y)[None]), axis=1) > 0.003]
    measured = np.array([ray_down(sim, origin[0], origin[1] + y)[1] - origin[2] for y in ys])
    expected = np.array([contour_height(y) for y in ys])
    assert np.abs(measured - expected).max() < 2e-4
    slope = np.degrees(np.arctan((contour_height(0.11) - contour_height(0.07)) / 0.04))
    assert 10.0 <= slope <= 30.0
    assert expected.max() > 0.015 and expected[0] == 0.0 and expected[-1] == 0.0
    assert ray_down(sim, origin[0], origin[1] + 0.33)[1] == pytest.approx(TABLE_TOP, abs=1e-4)  # it ends


def test_the_hole_is_a_hole_with_less_than_a_millimetre_of_clearance(sim):
    hole = sim.objects()["hole"][:3, 3]
    for dx, dy in ((0, 0), (0.0052, 0), (0, -0.0052), (-0.0052, 0.0052)):
        _, z = ray_down(sim, hole[0] + dx, hole[1] + dy)
        assert z == pytest.approx(TABLE_TOP, abs=1e-4)  # down to the table: through the plate
    for dx, dy in ((0.0056, 0), (0, -0.0056)):
        _, z = ray_down(sim, hole[0] + dx, hole[1] + dy)
        assert z == pytest.approx(hole[2], abs=1e-4)  # the plate's top
    # the peg is 10 mm across; the hole 10.8 mm
    assert 0.0 < 2 * 0.0054 - 0.010 < 0.001


def test_every_surface_has_one_of_the_shared_material_names(sim):
    known = set(sim.ir_materials())
    assert {"aluminium", "steel", "wood", "black_plastic", "white_ceramic"} <= known
    assert sim.ir_materials()[0] == "aluminium"  # the contour's, the default calibration
    objects = sim.objects()
    expect = {
        "contour": "aluminium",
        "plate": "steel",
        "table": "wood",
        "sample_black_plastic": "black_plastic",
        "sample_white_ceramic": "white_ceramic",
        "sample_rubber_pad": "rubber_pad",
        "sample_foam_pad": "foam_pad",
    }
    for name, material in expect.items():
        x, y = objects[name][0, 3] + 0.02, objects[name][1, 3] + 0.02
        body, _ = ray_down(sim, x, y)
        assert sim.cell.material_of(body, -1) == material, name
    assert sim.cell.material_of(sim.arm, 5) is None  # the robot is not a cell surface
    assert len(set(sim.cell.materials.values())) >= 5


# ------------------------------------------------------------ reach


def test_the_whole_profile_is_reachable_with_the_peg_vertical_and_normal(sim):
    origin = sim.objects()["contour"][:3, 3]
    q = SEED
    for y in np.linspace(0.0, 0.32, 33):
        tip = origin + np.array([0.0, y, contour_height(y)])
        slope = np.degrees(np.arctan2(contour_height(y + 1e-4) - contour_height(y - 1e-4), 2e-4))
        for rotation in (TOOL_DOWN, TOOL_DOWN @ rot_x(-slope)):  # vertical; along the normal
            sol = MODEL.solve(flange_for_tip(sim, tip, rotation), q).q
            assert sol is not None, (y, slope)
        q = MODEL.solve(flange_for_tip(sim, tip, TOOL_DOWN), q).q  # follow the branch along the path


def test_the_hole_and_the_samples_are_reachable(sim):
    for name, frame in sim.objects().items():
        if name == "table":
            continue
        assert MODEL.solve(flange_for_tip(sim, frame[:3, 3] + [0, 0, 0.01], TOOL_DOWN), SEED).q is not None, (
            name
        )


def test_from_ready_a_joint_move_reaches_the_start_of_the_contour_without_touching(sim):
    sim.reset_joints(QR)
    start = sim.objects()["contour"][:3, 3] + np.array([0.0, 0.0, 0.02])
    goal = MODEL.solve(flange_for_tip(sim, start, TOOL_DOWN), SEED).q
    sim.command_joints(goal)
    touched = False
    for _ in range(400):
        sim.step(0.01)
        touched |= sim.contact() is not None
    assert not touched
    assert np.linalg.norm(sim.flange_pose()[:3, 3] - flange_for_tip(sim, start, TOOL_DOWN)[:3, 3]) < 1e-4


# ------------------------------------------------------------ sensors in the cell


def test_the_infrared_sensors_see_the_table_near_and_nothing_far(sim):
    # the peg's tip 5 mm above the table: the finger tips, where RF and LF look out, 30 mm
    sim.reset_joints(
        MODEL.solve(flange_for_tip(sim, np.array([0.70, -0.15, TABLE_TOP + 0.005]), TOOL_DOWN), SEED).q
    )
    sim.step(0.05)
    near = sim.read_ir()
    assert near[IR_NAMES.index("RF")] > 0 and near[IR_NAMES.index("LF")] > 0
    sim.reset_joints(
        MODEL.solve(flange_for_tip(sim, np.array([0.70, -0.15, TABLE_TOP + 0.2]), TOOL_DOWN), SEED).q
    )
    sim.step(0.05)
    assert np.all(sim.read_ir() == 0)  # out of range: no echo
    sim.reset_joints(QR)
    sim.step(0.05)
    assert np.all(sim.read_ir() == 0)


def test_the_ultrasound_sees_the_table_beyond_its_dead_zone(sim):
    base_height = 0.45  # of the gripper base above the table
    tip_height = base_height - (sim.equipped().tip[2, 3] - 0.12)
    sim.reset_joints(
        MODEL.solve(flange_for_tip(sim, np.array([0.70, -0.15, TABLE_TOP + tip_height]), TOOL_DOWN), SEED).q
    )
    sim.step(0.05)
    r = sim.read_ultrasound()
    assert r == pytest.approx(base_height, abs=0.005)
    sim.reset_joints(
        MODEL.solve(flange_for_tip(sim, np.array([0.70, -0.15, TABLE_TOP + 0.05]), TOOL_DOWN), SEED).q
    )
    sim.step(0.05)
    assert sim.read_ultrasound() is None  # dead zone


def run_streams(seed: int) -> list[np.ndarray]:
    cell = SimCell(seed=seed)
    try:
        q = MODEL.solve(flange_for_tip(cell, np.array([0.55, -0.31 + 0.08, 0.44 + 0.03]), TOOL_DOWN), SEED).q
        cell.reset_joints(q)
        cell.command_cartesian_velocity(np.array([0.0, 0.05, -0.02, 0.0, 0.0, 0.0]))
        out = []
        for _ in range(50):
            cell.step(0.004)
            us = cell.read_ultrasound()
            out.append(np.concatenate([cell.read_force(), cell.read_ir(), [np.nan if us is None else us]]))
        return out
    finally:
        cell.close()


def test_the_same_seed_gives_the_same_sensor_streams():
    a, b, c = run_streams(11), run_streams(11), run_streams(12)
    assert all(np.array_equal(x, y, equal_nan=True) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y, equal_nan=True) for x, y in zip(a, c, strict=True))
    assert any(np.any(x[6:12] > 0) for x in a)  # the IR did see the contour on the way


# ------------------------------------------------------------ pictures and the GUI


def test_a_snapshot_is_a_png_of_the_cell(sim, tmp_path):
    sim.reset_joints(QR)
    path = sim.snapshot(tmp_path / "cell.png", width=160, height=120)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (160, 120)
    start = data.index(b"IDAT") + 4
    length = int.from_bytes(data[start - 8 : start - 4], "big")
    raw = np.frombuffer(zlib.decompress(data[start : start + length]), dtype=np.uint8).reshape(
        120, 1 + 160 * 3
    )
    assert raw[:, 1:].std() > 10  # a picture, not a blank


def test_gui_without_a_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="DISPLAY"):
        SimCell(gui=True)
