"""links/robot_file.py: the robot file read and checked, every error at its FILE:LINE:COL, and
`april run --robot` refusing a bad file or a period of part cycles before anything moves."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from april_lang import cli
from links.robot_file import RobotFileError, load_robot_file
from sim import puma560 as P

REPO = Path(__file__).resolve().parent.parent
GOOD = """\
[arm]
model = "puma560"
egm = "127.0.0.1:6510"

[wrist]
netft = "127.0.0.1:49152"
counts_per_force = 1000000
counts_per_torque = 1000
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "robot.toml"
    path.write_text(text)
    return path


def test_the_served_robot_file_reads():
    robot = load_robot_file(REPO / "robots" / "served.toml")
    assert robot.arm.model is P.MODEL
    assert robot.arm.cycle == pytest.approx(0.004)
    assert robot.proximity is not None


def test_a_minimal_file_gets_the_stated_defaults(tmp_path):
    robot = load_robot_file(write(tmp_path, GOOD))
    assert robot.arm.egm.pair() == ("127.0.0.1", 6510)
    assert robot.arm.cycle == pytest.approx(0.004) and robot.arm.lost_cycles == 3
    assert np.array_equal(robot.wrist.mounting, P.SENSOR_FRAME)
    assert robot.wrist.counts_per_torque == 1000.0
    assert np.array_equal(robot.arm.velocity_limits, P.VELOCITY_LIMIT)
    assert robot.proximity is None
    assert [robot.cycles_per_period(p) for p in (4, 8, 28)] == [1, 2, 7]
    for part in (1, 2, 6, 30.5):
        with pytest.raises(ValueError, match="not a whole number"):
            robot.cycles_per_period(part)


def test_a_mounting_turns_the_sensor_frame(tmp_path):
    text = GOOD + "mounting = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, 90.0] }\n"
    frame = load_robot_file(write(tmp_path, text)).wrist.mounting
    assert np.allclose(frame[:3, 3], [0.0, 0.0, 0.1])
    assert np.allclose(frame[:3, 0], [0.0, 1.0, 0.0])  # x turned onto y


def test_a_dh_table_of_the_pumas_geometry_makes_a_model(tmp_path):
    rows = ", ".join(f"[{j.d}, {j.a}, {np.degrees(j.alpha)}]" for j in P.DH)
    lower = ", ".join(str(v) for v in np.degrees(P.LOWER))
    upper = ", ".join(str(v) for v in np.degrees(P.UPPER))
    text = GOOD.replace(
        'model = "puma560"\n',
        f"dh = [{rows}]\nlower = [{lower}]\nupper = [{upper}]\nready = [0, 90, -90, 0, 0, 0]\n"
        "velocity_limits = [90, 90, 90, 180, 180, 180]\n"
        "acceleration_limits = [200, 200, 200, 500, 500, 500]\n"
        "effective_mass = 12.5\n",
    )
    robot = load_robot_file(write(tmp_path, text))
    assert np.allclose(robot.arm.model.forward(P.QR), P.MODEL.forward(P.QR))
    assert robot.arm.effective_mass == 12.5
    assert np.allclose(np.degrees(robot.arm.velocity_limits), [90, 90, 90, 180, 180, 180])


@pytest.mark.parametrize(
    ("change", "line", "column", "words"),
    [
        (('egm = "127.0.0.1:6510"', 'egm = "localhost:6510"'), 3, 1, "arm.egm: the host must be an IPv4"),
        (('egm = "127.0.0.1:6510"', 'egm = "127.0.0.1:70000"'), 3, 1, "the port must be 1 to 65535"),
        (
            ('egm = "127.0.0.1:6510"', 'egm = "127.0.0.1:6510"\ncycle = 0.5'),
            4,
            1,
            "arm.cycle: must be between 1",
        ),
        (
            ('egm = "127.0.0.1:6510"', 'egm = "127.0.0.1:6510"\ntimeout = 2.5'),
            4,
            1,
            "a whole number of cycles",
        ),
        (('model = "puma560"', 'model = "kr16"'), 2, 1, "arm.model: expected one of 'puma560'"),
        (("counts_per_torque = 1000", "counts_per_torque = -3"), 8, 1, "wrist.counts_per_torque: must be"),
        (("counts_per_torque = 1000", 'counts_per_torque = "a lot"'), 8, 1, "expected a number"),
        (("counts_per_torque = 1000\n", ""), 5, 1, "wrist: missing field 'counts_per_torque'"),
        (('netft = "127.0.0.1:49152"', 'netft = "127.0.0.1:6510"'), 6, 1, "the same address as arm.egm"),
        (
            ('netft = "127.0.0.1:49152"', 'netft = "127.0.0.1:49152"\nrate = 7'),
            7,
            1,
            "wrist.rate: unknown field",
        ),
        (
            ('model = "puma560"', 'model = "puma560"\nvelocity_limits = [99, 1, 1, 1, 1, 1]'),
            3,
            1,
            "above the model",
        ),
        (('model = "puma560"', 'model = "puma560"\njoint_sign = [1, 1, 0, 1, 1, 1]'), 3, 1, "1 or -1"),
        (('netft = "127.0.0.1:49152"', 'netft = "127.0.0.1:49152"\nsign = 0.5'), 7, 1, "wrist.sign: 1 or -1"),
        (("[wrist]", "[wrist"), 5, 7, "Expected ']'"),
    ],
)
def test_each_error_names_its_line_and_field(tmp_path, change, line, column, words):
    path = write(tmp_path, GOOD.replace(*change))
    with pytest.raises(RobotFileError) as caught:
        load_robot_file(path)
    assert str(caught.value).startswith(f"{path}:{line}:")
    assert words in str(caught.value)


def test_a_missing_file_is_an_error_at_its_start(tmp_path):
    with pytest.raises(RobotFileError, match=r"nowhere.toml:1:1: error: no such file"):
        load_robot_file(tmp_path / "nowhere.toml")


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(argv, out=out, err=err, stdin=io.StringIO())
    return status, out.getvalue(), err.getvalue()


def test_april_run_refuses_a_bad_robot_file_or_period_before_anything_moves(tmp_path):
    program = str(REPO / "programs" / "hello.april")
    bad = write(tmp_path, GOOD.replace("counts_per_force = 1000000", "counts_per_force = 0"))
    status, out, err = run(["run", program, "--robot", str(bad)])
    assert status == 2 and out == ""
    assert err.startswith(f"{bad}:7:1: error: wrist.counts_per_force")
    good = write(tmp_path, GOOD)
    status, out, err = run(["run", program, "--robot", str(good), "--period", "1"])
    assert status == 2 and out == ""
    assert "--period 1 ms is not a whole number of the robot's 4 ms EGM cycles" in err
    status, _, err = run(["sweep", program, "--robot", str(good), "--period", "4,6"])
    assert status == 2 and "--period 6 ms" in err
    status, _, err = run(["sweep", program, "--robot", str(good), "-j", "2"])
    assert status == 2 and "one at a time" in err


def short_arm_file(tmp_path: Path) -> Path:
    """A robot file whose arm is the PUMA's geometry with its upper arm and forearm halved:
    the lab cell's objects, 0.6 m from the base's axis, are out of its reach."""
    table = np.array([[j.d, j.a, np.degrees(j.alpha)] for j in P.DH])
    table[1, 1] *= 0.5  # a2
    table[3, 0] *= 0.5  # d4
    rows = ", ".join(f"[{d}, {a}, {alpha}]" for d, a, alpha in table)
    lower = ", ".join(str(v) for v in np.degrees(P.LOWER))
    upper = ", ".join(str(v) for v in np.degrees(P.UPPER))
    ready = ", ".join(str(v) for v in np.degrees(P.MODEL.ready))
    text = GOOD.replace(
        'model = "puma560"\n',
        f"dh = [{rows}]\nlower = [{lower}]\nupper = [{upper}]\nready = [{ready}]\n"
        "velocity_limits = [90, 90, 90, 180, 180, 180]\n"
        "acceleration_limits = [200, 200, 200, 500, 500, 500]\n",
    )
    return write(tmp_path, text)


def test_the_workcell_is_checked_against_the_robot_files_arm(tmp_path):
    """The reach and the start pose are the robot's arm's, not the simulated PUMA's: the lab
    cell the PUMA reaches is refused for a shorter arm, before any socket is opened."""
    from sim.workcell import DEFAULT_CELL, WorkcellError, load_workcell

    robot = load_robot_file(short_arm_file(tmp_path))
    load_workcell(DEFAULT_CELL)  # the PUMA 560 reaches every object
    with pytest.raises(WorkcellError, match=r"objects\[0\]\.position: out of the arm's reach"):
        load_workcell(DEFAULT_CELL, robot.arm.model)
    program = tmp_path / "p.april"
    program.write_text("MODULE p;\nBEGIN\nEND p.\n")
    out, err = io.StringIO(), io.StringIO()
    code = cli.main(["run", str(program), "--robot", str(short_arm_file(tmp_path))], out, err)
    assert code == 2, err.getvalue()
    assert "out of the arm's reach" in err.getvalue() and "with the arm of" in err.getvalue()
    assert "lab_cell.toml:" in err.getvalue()
