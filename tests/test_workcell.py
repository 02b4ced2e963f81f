"""The workcell's materials (mechanical and optical) and the cell built from them."""

from __future__ import annotations

import csv
import io
import textwrap
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest

from april_lang import cli
from sim import puma560 as P
from sim.backend import IR_NAMES
from sim.cell import TABLE_TOP, WORK_POSE_DEG, build_cell
from sim.sensors.materials import (
    MATERIALS,
    PEG_TIP_RADIUS,
    WORKING_FORCE,
    foam_modulus,
    hertz_stiffness,
    layer_stiffness,
    shore_a_modulus,
)
from sim.simcell import SimCell
from sim.workcell import DEFAULT_CELL, WorkcellError, default_workcell, load_workcell

TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
SEED = np.radians(WORK_POSE_DEG)
# The robot's own compliance in series with every contact (wrist sensor 1.7e6 N/m, PUMA
# servo 1.5e5 N/m): what ContactElement's series_compliance holds once SimCell passes it.
ROBOT_COMPLIANCE = 1.0 / 1.7e6 + 1.0 / 1.5e5


def effective(k: float) -> float:
    """N/m: a surface of stiffness k in series with the robot (ContactElement's arithmetic)."""
    return k / (1.0 + k * ROBOT_COMPLIANCE)


@pytest.fixture(scope="module")
def sim():
    cell = SimCell(seed=3)
    yield cell
    cell.close()


# ------------------------------------------------------------ the figures


def test_hertz_stiffness_is_the_tangent_of_hertz_s_law():
    """dF/dδ of F = 4/3·E*·√R·δ^1.5 at the working force, by a finite difference."""
    e, nu = 68.9e9, 0.33
    e_star = 1.0 / ((1 - 0.29**2) / 200e9 + (1 - nu**2) / e)

    def force(delta: float) -> float:
        return 4.0 / 3.0 * e_star * np.sqrt(PEG_TIP_RADIUS) * delta**1.5

    delta = (WORKING_FORCE / force(1.0)) ** (2.0 / 3.0)  # the depth at 5 N
    h = delta * 1e-4
    assert force(delta) == pytest.approx(WORKING_FORCE)
    assert hertz_stiffness(e, nu) == pytest.approx((force(delta + h) - force(delta - h)) / (2 * h), rel=1e-6)


def test_layer_stiffness_is_the_tangent_of_the_winkler_law():
    modulus, t = 0.26e6, 0.010

    def force(delta: float) -> float:  # the integral of E·w/t over the sphere's cap
        r = np.linspace(0.0, np.sqrt(2 * PEG_TIP_RADIUS * delta), 20001)
        w = delta - r**2 / (2 * PEG_TIP_RADIUS)
        f = modulus * w / t * 2 * np.pi * r
        return float(np.sum((f[1:] + f[:-1]) / 2 * np.diff(r)))  # the trapezoid rule

    delta = np.sqrt(WORKING_FORCE * t / (np.pi * PEG_TIP_RADIUS * modulus))
    h = delta * 1e-3
    assert force(delta) == pytest.approx(WORKING_FORCE, rel=1e-4)
    slope = (force(delta + h) - force(delta - h)) / (2 * h)
    assert layer_stiffness(modulus, t) == pytest.approx(slope, rel=1e-3)


def test_gent_and_gibson_ashby_give_handbook_moduli():
    assert shore_a_modulus(60.0) == pytest.approx(3.6e6, rel=0.02)  # Shore A 60: about 3.6 MPa
    assert shore_a_modulus(40.0) < shore_a_modulus(60.0) < shore_a_modulus(80.0)
    assert foam_modulus(0.2e9, 33.0, 920.0) == pytest.approx(0.257e6, rel=0.01)


def test_every_material_has_a_surface_against_the_peg():
    for m in MATERIALS.values():
        s = m.surface()
        assert (s.stiffness, s.damping, s.friction) == (m.stiffness, m.damping, m.friction)
        assert s.stiffness > 0 and s.damping >= 0 and 0 < s.friction < 1.5, m.name


def test_the_contour_and_the_plate_are_rigid_and_the_samples_span_soft_to_rigid():
    k = {name: effective(m.stiffness) for name, m in MATERIALS.items()}
    assert k["aluminium"] >= 50e3 and k["steel"] >= 50e3  # N/m: ≥ 50 N/mm
    assert 1e3 <= k["foam_pad"] <= 5e3  # the soft pad: 1–5 N/mm
    assert 5e3 < k["rubber_pad"] < 50e3  # between
    assert effective(MATERIALS["steel"].stiffness) == pytest.approx(136.3e3, rel=0.01)  # the robot dominates


# ------------------------------------------------------------ the cell


def test_every_box_carries_its_material_s_surface(sim):
    for box, material in zip(sim.cell.boxes, sim.cell.box_materials, strict=True):
        name = material or "grey_paint"
        assert box.surface == MATERIALS[name].surface(), box.name
    used = set(sim.cell.box_materials)
    assert {"aluminium", "steel", "rubber_pad", "foam_pad"} <= used
    assert {"sample_rubber_pad", "sample_foam_pad"} <= set(sim.objects())


def press(sim: SimCell, name: str, depth: float, seconds: float = 0.4) -> float:
    """The contact's normal force with the peg's tip held `depth` into the top of object `name`."""
    top = sim.objects()[name][:3, 3]
    t = np.eye(4)
    t[:3, :3] = TOOL_DOWN
    t[:3, 3] = top - [0.0, 0.0, depth] - TOOL_DOWN @ sim.equipped().tip[:3, 3]
    q = P.MODEL.solve(t, SEED).q
    assert q is not None
    sim.reset_joints(q)
    sim.step(seconds)
    contact = sim.contact()
    assert contact is not None
    return float(contact.force[2])


def test_the_foam_pad_presses_with_its_own_stiffness(sim):
    k = MATERIALS["foam_pad"].stiffness
    k = k / (1.0 + k * sim.series_compliance)  # with whatever the robot puts in series
    for depth in (0.001, 0.00176):
        assert press(sim, "sample_foam_pad", depth) == pytest.approx(k * depth, rel=0.01)
    assert sim.objects()["sample_foam_pad"][2, 3] == pytest.approx(TABLE_TOP + 0.010)


def test_the_contact_integrates_stably_at_the_tick_on_the_stiffest_material(sim):
    """Steel through the robot's compliance (136 N/mm, its damper all but gone): driven
    1 mm/s into the steel sample for 0.6 s, then held, the press rises smoothly to
    k_eff·depth and stays there, without ringing, at the 1 ms tick."""
    series = sim.series_compliance
    sim.series_compliance = ROBOT_COMPLIANCE  # what SimCell puts in series (issue 9)
    try:
        top = sim.objects()["sample_steel"][:3, 3]
        t = np.eye(4)
        t[:3, :3] = TOOL_DOWN
        t[:3, 3] = top + [0.0, 0.0, 0.0005] - TOOL_DOWN @ sim.equipped().tip[:3, 3]
        sim.reset_joints(P.MODEL.solve(t, SEED).q)
        sim.step(0.1)
        forces = []
        sim.command_cartesian_velocity(np.array([0.0, 0.0, -0.001, 0.0, 0.0, 0.0]))
        for _ in range(600):
            sim.step(0.001)
            forces.append(sim.contact().force[2] if sim.contact() else 0.0)
        sim.command_cartesian_velocity(np.zeros(6))
        for _ in range(500):
            sim.step(0.001)
            forces.append(sim.contact().force[2])
    finally:
        sim.series_compliance = series
    f = np.array(forces)
    k_eff = effective(MATERIALS["steel"].stiffness)
    assert 8.0 < f[-1] < 20.0  # ~0.1 mm into 136 N/mm
    assert np.ptp(f[-300:]) < 0.01  # held: steady, not a limit cycle
    assert f.max() < 1.02 * f[-1]  # no overshoot on the way in
    assert np.diff(f[:600]).min() > -1e-6  # rising all the way in: no bounce
    assert np.diff(f[:600]).max() < k_eff * 0.001 * 0.001 * 1.5  # the ramp of 1 mm/s into k_eff, per tick


# ------------------------------------------------------------ the file


def write(tmp_path: Path, text: str, name: str = "cell.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_the_lab_cell_is_the_default_file_and_its_tools_are_the_end_effector_s():
    lab = default_workcell()
    assert lab.path == str(DEFAULT_CELL) and DEFAULT_CELL.parent.name == "data"  # package data
    assert [o.name for o in lab.objects][:2] == ["contour", "plate"]
    assert lab.material_names()[0] == "aluminium"
    peg, sharp, none = lab.tools["peg"], lab.tools["sharp_peg"], lab.tools["none"]
    # the file's figures are those sim/puma560.py derives from the geometry (steel, 7850 kg/m³)
    assert (peg.mass, peg.com[2], peg.tip, peg.top, peg.radius) == (
        P.PEG_MASS,
        P.PEG_COM_Z,
        P.PEG_TIP,
        P.PEG_TOP,
        P.PEG_RADIUS,
    )
    assert (sharp.mass, sharp.com[2], sharp.cone) == (P.SHARP_PEG_MASS, P.SHARP_PEG_COM_Z, P.SHARP_CONE)
    assert none.shape == "none" and none.mass == 0.0
    assert lab.table.top == TABLE_TOP


CELL = """\
    ir_calibration = "steel"

    [[objects]]
    name = "pad"
    shape = "box"
    material = "foam_pad"
    position = [0.55, -0.22]
    size = [0.08, 0.16, 0.010]

    [[objects]]
    name = "block"
    shape = "box"
    material = "ground_steel"
    position = [0.55, 0.00]
    size = [0.08, 0.16, 0.030]
    yaw = 90.0

    [materials.ground_steel]
    diffuse = 0.12
    specular = 0.40
    shininess = 12.0
    youngs_modulus = 200e9
    poisson_ratio = 0.29
    loss_factor = 1e-4
    friction = 0.42

    [materials.wood]
    friction = 0.25
"""


def test_a_file_s_materials_are_the_library_s_with_its_own(tmp_path):
    cell = load_workcell(write(tmp_path, CELL))
    steel, own = MATERIALS["steel"], cell.materials["ground_steel"]
    assert own.stiffness == pytest.approx(steel.stiffness) and own.damping == pytest.approx(steel.damping)
    assert (own.diffuse, own.specular, own.shininess, own.friction) == (0.12, 0.40, 12.0, 0.42)
    assert cell.materials["wood"].friction == 0.25  # one figure changed ...
    assert cell.materials["wood"].stiffness == MATERIALS["wood"].stiffness  # ... the rest the library's
    assert cell.material_names()[0] == "steel"
    assert cell.table == default_workcell().table and cell.tools == default_workcell().tools


BAD = [
    (
        "[[objects]]\nname = 'a'\nshape = 'box'\nmaterial = 'steel'\nposition = [0.5, 0.0]\n"
        "size = [0.1, 0.1]\n",
        6,
        "objects[0].size",
        "expected a list of 3 numbers",
    ),
    (
        "[[objects]]\nname = 'a'\nshape = 'box'\nmaterial = 'unobtainium'\nposition = [0.5, 0.0]\n",
        4,
        "objects[0].material",
        "unknown material 'unobtainium'",
    ),
    (
        "[[objects]]\nname = 'a'\nshape = 'cylinder'\n",
        3,
        "objects[0].shape",
        "expected one of 'box', 'profile'",
    ),
    (
        "[[objects]]\nname = 'a'\nshape = 'box'\nmaterial = 'steel'\nposition = [0.5, 0.0]\n"
        "size = [0.1, 0.1, 0.01]\ncolor = 'red'\n",
        7,
        "objects[0].color",
        "unknown field",
    ),
    (
        "[[objects]]\nname = 'table'\nshape = 'box'\nmaterial = 'steel'\nposition = [0.5, 0.0]\n"
        "size = [0.1, 0.1, 0.01]\n",
        2,
        "objects[0].name",
        "a second object named 'table'",
    ),
    (
        "[materials.jelly]\ndiffuse = 0.3\nspecular = 0.0\nshininess = 1.0\nfriction = 0.5\n",
        1,
        "materials.jelly",
        "needs 'stiffness'",
    ),
    ("[materials.steel]\nstiffness = -3.0\n", 2, "materials.steel.stiffness", "greater than 0"),
    (
        "[tools.peg]\nshape = 'round'\nradius = 0.005\ntop = 0.17\ntip = 0.17\n"
        "mass = 0.03\ncom = [0, 0, 0.2]\n",
        5,
        "tools.peg.tip",
        "the tip must lie beyond",
    ),
    ("[tools.sharp]\nshape = 'none'\nmass = 0.0\ncom = [0, 0, 0]\n", 1, "tools", "no tool 'peg'"),
    (
        "[[objects]]\nname = 'c'\nshape = 'profile'\nmaterial = 'aluminium'\nposition = [0.55, -0.31]\n"
        "width = 0.1\nbase = 0.04\nprofile = [\n  0.0, 0.06,\n  0.12,\n]\nslopes = [0.0, -20.0]\n",
        12,
        "objects[0].slopes",
        "dips below its start",
    ),
    (
        "[[objects]]\nname = 'p'\nshape = 'box'\nmaterial = 'steel'\nposition = [0.5, 0.0]\n"
        "size = [0.1, 0.1, 0.01]\nhole = { offset = [0.0, 0.06], side = 0.01 }\n",
        7,
        "objects[0].hole",
        "does not fit",
    ),
    (
        "[[objects]]\nname = 'p'\nshape = 'box'\nmaterial = 'steel'\nposition = [0.5, 0.0]\n"
        "size = [0.1, 0.1, 0.01]\nhole = { offset = [0.0, 'x'], side = 0.01 }\n",
        7,
        "objects[0].hole.offset[1]",
        "expected a number",
    ),
    ("[table]\ncenter = [0.6, 0.0]\nsize = [0.6, 1.1, 0.03]\ntop = 'high'\n", 4, "table.top", "a number"),
    ("ir_calibration = 'gold'\n", 1, "ir_calibration", "unknown material 'gold'"),
]


@pytest.mark.parametrize(("text", "line", "field", "message"), BAD, ids=[b[2] for b in BAD])
def test_a_bad_file_names_the_line_and_the_field(tmp_path, text, line, field, message):
    path = write(tmp_path, text)
    with pytest.raises(WorkcellError) as caught:
        load_workcell(path)
    e = caught.value
    assert (e.path, e.line, e.where) == (str(path), line, field), str(e)
    assert message in e.message
    assert str(e).startswith(f"{path}:{line}:")


def test_toml_syntax_errors_keep_tomllib_s_position(tmp_path):
    path = write(tmp_path, '[[objects]]\nname = "pad"\nshape = "box\n')
    with pytest.raises(WorkcellError) as caught:
        load_workcell(path)
    assert (caught.value.line, caught.value.column) == (3, 13)
    with pytest.raises(WorkcellError, match="no such file"):
        load_workcell(tmp_path / "absent.toml")


# ------------------------------------------------------------ a cell of one's own


@pytest.fixture(scope="module")
def own(tmp_path_factory):
    path = write(tmp_path_factory.mktemp("cell"), CELL)
    cell = SimCell(seed=4, cell=path)
    yield cell
    cell.close()


def ray_down(sim: SimCell, x: float, y: float) -> tuple[str | None, float]:
    body, link, fraction, _, _ = pb.rayTest([x, y, 1.4], [x, y, 0.0], physicsClientId=sim.client)[0]
    return sim.cell.material_of(body, link), 1.4 - 1.4 * fraction


def test_world_obj_and_the_rays_see_the_file_s_objects(own):
    objects = own.objects()
    assert set(objects) == {"table", "pad", "block"}
    assert np.allclose(objects["pad"][:3, 3], [0.55, -0.22, TABLE_TOP + 0.010])
    assert np.allclose(objects["block"][:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1]])  # turned 90° about z
    assert ray_down(own, 0.55, -0.22) == ("foam_pad", pytest.approx(TABLE_TOP + 0.010, abs=1e-4))
    # the block is 160 mm along its own y, which the yaw turns onto the world's x
    assert ray_down(own, 0.62, 0.0) == ("ground_steel", pytest.approx(TABLE_TOP + 0.030, abs=1e-4))
    assert ray_down(own, 0.55, 0.06)[0] == "wood"  # beside it, the table
    assert ray_down(own, 0.55, -0.31)[0] == "wood"  # no contour in this cell
    assert own.ir_materials()[0] == "steel" and "ground_steel" in own.ir_materials()


def test_the_infrared_and_the_ultrasound_sensors_see_the_file_s_objects(own):
    above = 0.45 - (own.equipped().tip[2, 3] - 0.12)  # the gripper's base 0.45 m over the block
    top = TABLE_TOP + 0.030
    t = np.eye(4)
    t[:3, :3] = TOOL_DOWN
    t[:3, 3] = np.array([0.55, 0.0, top + above]) - TOOL_DOWN @ own.equipped().tip[:3, 3]
    own.reset_joints(P.MODEL.solve(t, SEED).q)
    own.step(0.05)
    assert own.read_ultrasound() == pytest.approx(0.45, abs=0.005)
    t[2, 3] -= above - 0.005  # the peg's tip 5 mm over the block: the finger tips 30 mm
    own.reset_joints(P.MODEL.solve(t, SEED).q)
    own.step(0.05)
    near = own.read_ir()
    assert near[IR_NAMES.index("RF")] > 0 and near[IR_NAMES.index("LF")] > 0


def test_the_contact_meets_each_object_with_its_material(own):
    k = MATERIALS["foam_pad"].stiffness
    k = k / (1.0 + k * own._contact.series_compliance)  # with whatever the robot puts in series
    assert press(own, "pad", 0.001) == pytest.approx(k * 0.001, rel=0.01)


def test_an_object_may_stand_on_another_and_a_profile_may_be_turned(tmp_path):
    cell = load_workcell(
        write(
            tmp_path,
            """\
            [[objects]]
            name = "base"
            shape = "box"
            material = "wood"
            position = [0.50, 0.10]
            size = [0.10, 0.10, 0.05]

            [[objects]]
            name = "on_top"
            shape = "box"
            material = "steel"
            position = [0.50, 0.10, 0.45]
            size = [0.04, 0.04, 0.01]

            [[objects]]
            name = "ramp"
            shape = "profile"
            material = "aluminium"
            position = [0.50, -0.20]
            yaw = -90.0
            width = 0.06
            base = 0.02
            profile = [0.0, 0.05, 0.10]
            slopes = [30.0, 0.0]
            """,
        )
    )
    client = pb.connect(pb.DIRECT)
    try:
        built = build_cell(client, cell)

        def down(x: float, y: float) -> tuple[str | None, float]:
            body, link, fraction, _, _ = pb.rayTest([x, y, 1.4], [x, y, 0.0], physicsClientId=client)[0]
            return built.material_of(body, link), 1.4 - 1.4 * fraction

        assert built.objects["on_top"][2, 3] == pytest.approx(0.46)
        assert down(0.50, 0.10) == ("steel", pytest.approx(0.46, abs=1e-4))
        assert down(0.50, 0.14) == ("wood", pytest.approx(0.45, abs=1e-4))
        # the ramp's +Y is the world's +X (yaw −90°: y ↦ x): up 30° for 50 mm, then flat
        rise = 0.05 * np.tan(np.radians(30.0))
        assert down(0.525, -0.20) == (
            "aluminium",
            pytest.approx(0.42 + 0.025 * np.tan(np.radians(30.0)), abs=2e-4),
        )
        assert down(0.58, -0.20) == ("aluminium", pytest.approx(0.42 + rise, abs=1e-4))
        assert down(0.58, -0.24) == ("wood", pytest.approx(TABLE_TOP, abs=1e-4))  # 60 mm wide: ±30 mm
        assert np.allclose(built.objects["ramp"][:3, 1], [1.0, 0.0, 0.0])
    finally:
        pb.disconnect(client)


def test_a_snapshot_shows_the_file_s_objects(own, sim, tmp_path):
    own.reset_joints(np.radians([0, 90, -90, 0, 0, 0]))
    sim.reset_joints(np.radians([0, 90, -90, 0, 0, 0]))
    a = own.snapshot(tmp_path / "own.png", width=160, height=120).read_bytes()
    b = sim.snapshot(tmp_path / "lab.png", width=160, height=120).read_bytes()
    assert a[:8] == b"\x89PNG\r\n\x1a\n" and a != b


# ------------------------------------------------------------ the command line


def test_april_run_with_a_bad_cell_stops_before_the_program_runs(tmp_path):
    program = write(
        tmp_path, 'MODULE M;\nFROM InOut IMPORT WriteString;\nBEGIN WriteString("ran") END M.\n', "m.april"
    )
    bad = write(tmp_path, BAD[0][0])
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(["run", str(program), "--cell", str(bad)], out=out, err=err, stdin=io.StringIO(""))
    assert status == 2 and out.getvalue() == ""
    assert (
        err.getvalue()
        == f"{bad}:6:1: error: objects[0].size: expected a list of 3 numbers, found [0.1, 0.1]\n"
    )
    status = cli.main(["repl", "--cell", str(bad)], out=out, err=err, stdin=io.StringIO(""))
    assert status == 2
    status = cli.main(["run", str(program), "--cell", str(tmp_path / "none.toml")], out=out, err=err)
    assert status == 2 and "none.toml:1:1: error: no such file" in err.getvalue()


def test_world_obj_in_a_program_sees_the_cell_file(tmp_path):
    program = write(
        tmp_path,
        """\
        MODULE M;
          FROM InOut IMPORT WriteInt, WriteLn;
          FROM Frames IMPORT PosX, PosZ;
          FROM World IMPORT Obj;
        BEGIN
          WriteInt(TRUNC(PosX(Obj("pad")) + 0.5), 1); WriteLn;
          WriteInt(TRUNC(PosZ(Obj("block")) + 0.5), 1); WriteLn
        END M.
        """,
        "m.april",
    )
    cell = write(tmp_path, CELL)
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(["run", str(program), "--cell", str(cell)], out=out, err=err, stdin=io.StringIO(""))
    assert (status, out.getvalue()) == (0, "550\n430\n"), err.getvalue()


# ------------------------------------------------------------ programs/follow_surfaces.april

PROGRAMS = Path(__file__).resolve().parents[1] / "programs"


@pytest.fixture(scope="module")
def followed(tmp_path_factory):
    """The program's stdout and its trace's CompMove rows, one list per surface."""
    trace = tmp_path_factory.mktemp("follow") / "trace.csv"
    args = (PROGRAMS / "follow_surfaces.args").read_text().split()
    args = [str(PROGRAMS / a) if a.endswith(".toml") else a for a in args]  # NAME.args names files beside it
    out, err = io.StringIO(), io.StringIO()
    program = str(PROGRAMS / "follow_surfaces.april")
    status = cli.main(["run", program, *args, "--trace", str(trace)], out=out, err=err, stdin=io.StringIO(""))
    assert status == 0, err.getvalue()
    runs: list[list[dict[str, float]]] = []
    previous = None
    with trace.open() as f:
        for row in csv.DictReader(f):
            if row["motion"] == "CompMove":
                if previous != "CompMove":
                    runs.append([])
                runs[-1].append({k: float(row[k]) for k in ("t", "x", "y", "z", "fz")})
            previous = row["motion"]
    return out.getvalue(), runs


def test_the_same_compliant_motion_follows_the_foam_pad_and_the_steel_block(followed):
    out, runs = followed
    assert out.splitlines()[0].startswith("pad: EndReached, y 60 mm")
    assert out.splitlines()[1].startswith("block: EndReached, y 60 mm")
    assert len(runs) == 2
    for run, top in zip(runs, (TABLE_TOP + 0.010, TABLE_TOP + 0.030), strict=True):
        fz = np.array([r["fz"] for r in run])
        landed = int(np.argmax(fz > 2.5))  # the first touch
        pressed = fz[landed:]
        assert pressed.min() > 1.0  # the contact held all the way
        assert np.abs(pressed[len(pressed) // 2 :] - 5.0).mean() < 0.5  # pressing 5 N while it slides
        y = np.array([r["y"] for r in run[landed:]])
        assert y.max() - y.min() > 100.0  # mm slid along the surface
        z = np.array([r["z"] for r in run[landed:]]) / 1000.0
        assert np.all(np.abs(z - top) < 0.005)  # on the surface, not through it


def test_the_tip_sinks_into_the_foam_and_not_into_the_steel(followed):
    _, (pad, block) = followed
    sunk = [
        top - np.mean([r["z"] for r in run[len(run) // 2 :]]) / 1000.0
        for run, top in ((pad, TABLE_TOP + 0.010), (block, TABLE_TOP + 0.030))
    ]
    assert sunk[0] > 0.001 and sunk[1] < 0.0002  # m: ~1.8 mm into the foam, ~0.04 mm into the steel
