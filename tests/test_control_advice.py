"""Issue 23, advice a user can take: the stiffness estimate behind StableGain settles on the soft
samples of the lab cell (rubber 13.6 N/mm, foam 2.8 N/mm through the robot's compliance:
docs/workcell.md) whether the peg presses still or slides, and the Unstable stop names the gain
StableGain then gives. One cell per period, shared by this module's tests."""

from __future__ import annotations

import re

import numpy as np
import pytest

from april_lang.runtime import frames, stability
from april_lang.runtime.errors import SafetyStop
from april_lang.runtime.robot import Robot
from april_lang.runtime.values import After, Force, Gain, Reached, Sensor
from sim.simcell import SimCell

TRUE_STIFFNESS = {"sample_rubber_pad": 13.6, "sample_foam_pad": 2.8}  # N/mm, docs/workcell.md
PRESS = Force((0, 0, 5.0, 0, 0, 0))


def over(robot: Robot, name: str, dy: float, height: float) -> np.ndarray:
    """The peg pointing down over the sample's centre, dy mm along y, height mm above its top."""
    p = robot.obj(name)[:3, 3]
    return frames.trans(p[0], p[1] + dy, p[2] + 5.0 + height, 0.0, 180.0, 0.0)  # 10 mm thick


@pytest.fixture(scope="module", params=[4, 28])
def estimates(request) -> dict[str, list[float]]:
    """For each sample: the estimate StableGain advises from after 2 s and after 6 s pressing
    still (from 15 mm above), then after sliding 30 mm across it at 10 mm/s."""
    cell = SimCell(seed=1)
    seen: dict[str, list[float]] = {}
    try:
        robot = Robot(cell, period_ms=request.param, seed=1)
        tip = robot.peg_tip()
        robot.tool(tip)
        robot.force_ref(tip)
        robot.speed(10.0)
        for name in TRUE_STIFFNESS:
            robot.move(over(robot, name, -15.0, 15.0))
            got = []
            for seconds in (2.0, 4.0):
                robot.compmove(Sensor.ForceSensor, tip, robot.here(), PRESS, After(seconds))
                got.append(robot.contact_stiffness or float("nan"))
            robot.compmove(Sensor.ForceSensor, tip, over(robot, name, 15.0, 0.0), PRESS, Reached(1))
            got.append(robot.contact_stiffness or float("nan"))
            seen[name] = got
            robot.depart(20.0)
        robot.close()
    finally:
        cell.close()
    return seen


@pytest.mark.parametrize("name", sorted(TRUE_STIFFNESS))
def test_the_estimate_settles_within_30_percent_pressing_still_and_sliding(estimates, name):
    for value in estimates[name]:  # after 2 s, after 6 s pressing, after sliding
        assert value == pytest.approx(TRUE_STIFFNESS[name], rel=0.3)


def test_the_unstable_stop_names_the_gain_stable_gain_gives():
    cell = SimCell(seed=1)
    try:
        robot = Robot(cell, period_ms=28, seed=1)
        tip = robot.peg_tip()
        robot.tool(tip)
        robot.force_ref(tip)
        robot.move(over(robot, "sample_foam_pad", 0.0, 3.0))
        robot.compmove(Sensor.ForceSensor, tip, robot.here(), PRESS, After(2.0))  # learn the pad
        critical = stability.critical_gain(
            stability.loop_parameters(robot.control), robot.contact_stiffness or 0.0
        )
        robot.gain(Gain.diagonal([0.0, 0.0, 4.0 * critical, 0.0, 0.0, 0.0]))
        with pytest.raises(SafetyStop) as stop:
            robot.compmove(Sensor.ForceSensor, tip, robot.here(), PRESS, After(4.0))
        advised = robot.stable_gain(2)
        robot.close()
    finally:
        cell.close()
    message = str(stop.value)
    assert message.startswith("Unstable")
    said = re.search(r"use ([0-9.]+) \(StableGain\(Z\)\)", message)
    assert said is not None, message
    assert said.group(1) == f"{advised:.3g}"
