"""Issue 23: the default law's landing (runtime/landing.py) and corner preview
(runtime/corner_preview.py) on the aluminium contour. One Table 1(a) run per period, shared by
the tests of this module (the figures are read from its trace), and the two parts' own
geometry on the cell's solids without stepping anything."""

from __future__ import annotations

import math

import numpy as np
import pytest

from april_lang.runtime import corner_preview, landing
from april_lang.runtime.approach import Solids
from april_lang.runtime.robot import Robot
from bench.corners import FD, table1a
from sim.simcell import SimCell

PERIODS = (1, 4, 28)


@pytest.fixture(scope="module")
def runs() -> dict[int, tuple[str, dict[str, float]]]:
    return {period: table1a(period, seed=1, speed=10.0) for period in PERIODS}


@pytest.mark.parametrize("period", PERIODS)
def test_the_approach_from_15_mm_touches_within_2_s_and_lands_softly(runs, period):
    status, got = runs[period]
    assert status == "EndReached"
    assert got["touch"] <= 2.0  # 5.6, 6.3 and 13.1 s with the law's approach alone
    assert got["landing"] <= 2 * FD


@pytest.mark.parametrize("period", PERIODS)
def test_the_corners_keep_the_contact_and_the_peaks_within_twice_the_setpoint(runs, period):
    _, got = runs[period]
    assert got["least"] >= 0.5 and got["below"] == 0.0
    assert got["peak"] <= 2 * FD  # 9.5, 9.8 and 16.1 N without the preview
    assert got["slopes"] <= 0.3


@pytest.mark.parametrize("period", PERIODS)
def test_the_flats_are_at_the_sensor_s_noise(runs, period):
    # 0.042/0.046/0.083 N at seed 1 (0.15 N at 28 ms before the tracked normal was filtered)
    assert runs[period][1]["flats"] <= 0.1


@pytest.mark.parametrize("period", PERIODS)
def test_speed_40_completes_in_contact_within_four_times_the_setpoint(period):
    status, got = table1a(period, seed=1, speed=40.0)
    assert status == "EndReached"  # OverForce at 28 ms in every run before the preview
    assert got["least"] >= 0.5 and got["below"] == 0.0
    assert got["peak"] <= 4 * FD  # 24-29 N at 1 and 4 ms before
    # the trace says where the preview slowed it: a note where each hold begins and one where
    # it lets go (the last may still hold at the end), one hold at least per concave corner
    assert got["slowed"] >= 3 and got["let_go"] in (got["slowed"], got["slowed"] - 1)


@pytest.mark.parametrize("period", PERIODS)
def test_stable_gain_as_the_program_s_own_k_completes_table_1a(period):
    """K(Z,Z) := StableGain(Z), the rest of K zero: the paper's law with the program's K, its
    nominal motion shaped as the default law's is (ContactLost at 1 and 4 ms, OverForce at
    28 ms before)."""
    status, got = table1a(period, seed=1, speed=10.0, stable_gain=True)
    assert status == "EndReached"
    assert got["least"] >= 0.5 and got["below"] == 0.0
    assert got["peak"] <= 3 * FD


# ---------------------------------------------------------------- the parts on the cell's solids


@pytest.fixture(scope="module")
def solids() -> tuple[Solids, np.ndarray]:
    cell = SimCell(seed=1)
    try:
        scene = cell.scene()
        assert scene is not None
        found = Solids.of_scene(scene)
        assert found is not None
        origin = Robot(cell, period_ms=28).obj("contour")[:3, 3]  # mm
    finally:
        cell.close()
    return found, origin  # the contour's frame is the world's turned by nothing: y along it


def flange_at(point_mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A flange pose (m) whose tip (a point 0.1 m below it, homogeneous) is at point_mm."""
    flange = np.eye(4)
    flange[:3, 3] = point_mm / 1000.0 + [0.0, 0.0, 0.1]
    return flange, np.array([0.0, 0.0, -0.1, 1.0])


def test_the_landing_runs_fast_in_free_space_and_at_the_law_s_speed_in_the_last_half_millimetre(solids):
    found, origin = solids
    flange_tip = [flange_at(origin + [0.0, 30.0, h]) for h in (15.0, 2.0, 0.4)]
    part = landing.Landing(found, flange_tip[0][1], time_constant=0.15, cap=46.0)
    far, near, last = (part.extra_speed(f, 1.15) for f, _ in flange_tip)
    assert far == pytest.approx(min(46.0, 1.15 + 14.5 / 0.15) - 1.15)
    assert 0.0 < near < far
    assert last == 0.0  # within LANDING_MARGIN: the law's own approach


def test_the_landing_s_gap_is_the_ball_s_past_an_edge_not_the_tip_s():
    """The round peg's ball rolled 3.7 mm past the end of the contour's block, its tip 1.9 mm
    under the block's top: the tip point is 3.7 mm from the block, the ball presses its edge."""
    cell = SimCell(seed=1)
    try:
        tool = cell.equip("peg")
        found = Solids.of_scene(cell.scene())
        assert found is not None
        origin = Robot(cell, period_ms=28).obj("contour")[:3, 3]
        tip = np.asarray(tool.tip)[:, 3]
        end = landing.tool_end(cell, tool.name, tip)
    finally:
        cell.close()
    assert end is not None and 0.005 in end[1].tolist()  # the ball, 5 mm
    flange = np.diag([-1.0, 1.0, -1.0, 1.0])  # the tool pointing down
    flange[:3, 3] = (origin + [0.0, 323.7, -1.9]) / 1000.0 + [0.0, 0.0, tip[2]]
    ball = landing.Landing(found, tip, time_constant=0.15, cap=46.0, end=end)
    point = landing.Landing(found, tip, time_constant=0.15, cap=46.0)
    assert point.gap(flange) == pytest.approx(3.7, abs=0.05)
    assert ball.gap(flange) == pytest.approx(math.hypot(3.7, 5.0 - 1.9) - 5.0, abs=0.05)
    assert ball.extra_speed(flange, 1.15) == 0.0  # pressing the edge: the law's approach alone


def test_the_preview_slows_before_a_concave_corner_and_not_on_a_plain_face(solids):
    found, origin = solids
    down = [0.0, 0.0, -1.0]  # the flats' normal into the surface
    flange, tip = flange_at(origin + [0.0, 30.0, 0.0])
    preview = corner_preview.CornerPreview(found, tip, time_constant=0.16)
    assert preview.speed_limit(flange, down, [0.0, 1.0, 0.0], 10.0, 1.15) == 10.0  # 30 mm to go
    flange, _ = flange_at(origin + [0.0, 58.0, 0.0])  # 2 mm before the 20° up-slope
    slow = preview.speed_limit(flange, down, [0.0, 1.0, 0.0], 10.0, 1.15)
    corner = corner_preview.CORNER_FORCE * 1.15 / math.sin(math.radians(20.0))
    assert slow == pytest.approx(corner, rel=0.15)
    # a tracked normal 10° off the face it is on bounds the speed as a corner does
    off = [0.0, math.sin(math.radians(10.0)), -math.cos(math.radians(10.0))]
    flange, _ = flange_at(origin + [0.0, 30.0, 0.0])
    tilted = preview.speed_limit(flange, off, [0.0, 1.0, 0.0], 10.0, 1.15)
    assert tilted == pytest.approx(
        corner_preview.CORNER_FORCE * 1.15 / math.sin(math.radians(10.0)), rel=0.05
    )
