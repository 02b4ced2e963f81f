"""The Malta-cross force/torque sensor model: calibration matrix, noise, A/D, saturation."""

import numpy as np
import pytest

from sim.sensors.force import (
    ADC_FULL_SCALE,
    ADC_LSB,
    CALIBRATION_MATRIX,
    PAPER_MAX_ERROR,
    RATED,
    SIGNAL_MATRIX,
    ForceTorqueSensor,
)

AXES = ["fx", "fy", "fz", "mx", "my", "mz"]


def sensor(seed: int = 0, noise: bool = True) -> ForceTorqueSensor:
    return ForceTorqueSensor(np.random.default_rng(seed), noise=noise)


def rated_box_corners() -> np.ndarray:
    signs = np.array(np.meshgrid(*[[-1.0, 1.0]] * 6)).reshape(6, -1).T
    return signs * RATED


def test_calibration_matrix_is_the_inverse_of_the_signal_matrix():
    np.testing.assert_allclose(CALIBRATION_MATRIX @ SIGNAL_MATRIX, np.eye(6), atol=1e-9)


def test_calibration_matrix_is_cross_coupled_not_diagonal():
    k = CALIBRATION_MATRIX
    # every component is reconstructed from at least three of the six bridges
    significant = np.abs(k) > 0.005 * np.abs(k).max(axis=1, keepdims=True)
    assert significant.sum(axis=1).min() >= 3
    # and no permutation of the channels makes it diagonal: the largest entry of each row
    # holds well under 90 % of the row's weight
    share = np.abs(k).max(axis=1) / np.abs(k).sum(axis=1)
    assert share.max() < 0.9


def test_calibration_matrix_is_well_conditioned_in_rated_units():
    # signals per rated load: a channel is not nearly a copy of another
    assert np.linalg.cond(SIGNAL_MATRIX * RATED) < 10


def test_no_channel_clips_inside_the_rated_box():
    signals = rated_box_corners() @ SIGNAL_MATRIX.T
    assert np.abs(signals).max() < ADC_FULL_SCALE


@pytest.mark.parametrize(
    "wrench",
    [
        [0, 0, 0, 0, 0, 0],
        [0, 0, 11.77, 0, 0, 0],  # a 1.2 kg tool hanging below the sensor
        [0, -8.3, -8.3, 0.41, 0, 0],  # its weight with the wrist at 45°, centre of mass 50 mm out
        [12.0, -30.0, 45.0, 1.5, -2.8, 0.9],
        [-50.0, 40.0, -20.0, -3.5, 3.0, -1.8],
    ],
)
def test_reading_at_known_wrenches_is_within_the_papers_errors(wrench):
    s = sensor(1)
    w = np.array(wrench, dtype=float)
    readings = np.array([s.read(w) for _ in range(300)])
    assert np.all(np.abs(readings - w) <= PAPER_MAX_ERROR)
    np.testing.assert_allclose(readings.mean(axis=0), w, atol=0.02)


def test_noise_statistics_are_well_below_the_papers_errors():
    s = sensor(2)
    rng = np.random.default_rng(3)
    true = rng.uniform(-0.9, 0.9, (4000, 6)) * RATED
    errors = np.array([s.read(w) for w in true]) - true
    std = errors.std(axis=0)
    assert np.all(std > 0.02 * PAPER_MAX_ERROR)  # there is noise ...
    assert np.all(std < PAPER_MAX_ERROR / 3)  # ... well inside the paper's errors
    assert np.all(np.abs(errors).max(axis=0) < PAPER_MAX_ERROR)
    assert np.all(np.abs(errors.mean(axis=0)) < 0.1 * PAPER_MAX_ERROR)  # and no bias


def test_the_reading_is_k_times_12_bit_counts():
    s = sensor(4)
    w = np.array([5.0, -3.0, 20.0, 0.3, -0.2, 0.1])
    f = s.read(w)
    np.testing.assert_allclose(f, CALIBRATION_MATRIX @ (s.last_counts * ADC_LSB), atol=1e-12)
    counts = np.linalg.solve(CALIBRATION_MATRIX, f) / ADC_LSB
    np.testing.assert_allclose(counts, np.rint(counts), atol=1e-6)
    assert np.all(np.abs(s.last_counts) < 2048)


def test_quantization_makes_a_staircase():
    s = sensor(noise=False)
    fz = np.linspace(10.0, 11.0, 1001)
    readings = np.array([s.read(np.array([0, 0, z, 0, 0, 0]))[2] for z in fz])
    levels = np.unique(readings)
    assert 3 <= len(levels) <= 100  # far fewer than 1001 inputs
    # a rising staircase; a channel with a small negative weight in K can step it back a little
    assert np.all(np.diff(readings) >= -0.01)
    assert np.median(np.diff(levels)) > 0.02  # the big steps are the fz bridges' counts, N
    bound = 0.5 * np.abs(CALIBRATION_MATRIX[2]).sum() * ADC_LSB
    assert np.abs(readings - fz).max() <= bound + 1e-12


@pytest.mark.parametrize("axis", range(6), ids=AXES)
@pytest.mark.parametrize("sign", [1.0, -1.0], ids=["+", "-"])
@pytest.mark.parametrize("overload", [1.05, 2.0, 10.0, 100.0])
def test_saturation_reads_the_rated_value_with_its_sign(axis, sign, overload):
    s = sensor(5)
    w = np.zeros(6)
    w[axis] = sign * overload * RATED[axis]
    f = s.read(w)
    assert f[axis] == sign * RATED[axis]
    if overload <= 1.05:  # the A/D has headroom: no channel clips, the others are still right
        assert not s.saturated
        others = np.arange(6) != axis
        assert np.all(np.abs(f[others]) <= PAPER_MAX_ERROR[others])
    if overload >= 10.0:
        assert s.saturated


def test_a_single_overload_saturates_correctly_whatever_else_acts():
    s = sensor(6)
    rng = np.random.default_rng(7)
    for _ in range(2000):
        w = rng.uniform(-1.0, 1.0, 6) * RATED
        axis = rng.integers(6)
        sign = rng.choice([-1.0, 1.0])
        w[axis] = sign * RATED[axis] * rng.uniform(1.01, 50.0)
        f = s.read(w)
        assert f[axis] == sign * RATED[axis]
        assert np.all(np.abs(f) <= RATED)


def test_any_overload_shows_as_some_component_at_its_rating():
    s = sensor(8)
    rng = np.random.default_rng(9)
    for _ in range(2000):
        w = rng.uniform(-1.0, 1.0, 6) * RATED
        over = rng.random(6) < 0.5
        over[rng.integers(6)] = True
        w[over] = rng.choice([-1.0, 1.0], over.sum()) * RATED[over] * rng.uniform(1.01, 50.0, over.sum())
        f = s.read(w)
        assert np.any(np.abs(f) == RATED)


def test_same_seed_same_stream_different_seed_different_stream():
    w = np.array([1.0, 2.0, 30.0, 0.1, -0.2, 0.05])
    s1, s2, s3 = sensor(11), sensor(11), sensor(12)
    a = np.array([s1.read(w) for _ in range(100)])
    b = np.array([s2.read(w) for _ in range(100)])
    c = np.array([s3.read(w) for _ in range(100)])
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
