"""The control loop's fast paths against the plain definitions they replace (no simulator):
each must give the very same floats, since the trace of a run may show a last-bit change
(Fig. 4a's settle at 28 ms does, from 36.7 s on). docs/performance.md, Control loop."""

from __future__ import annotations

import math
import random
from collections import deque

import numpy as np
import pytest

from april_lang.runtime.contact_estimate import ForceWindow, _angle
from april_lang.runtime.guard import StabilityGuard, WindowRange


@pytest.mark.parametrize("length", [1, 4, 11, 300])
def test_window_range_is_the_max_and_min_of_the_window(length):
    rng = random.Random(length)
    window: deque[float] = deque(maxlen=length)
    extremes = WindowRange(length)
    for k in range(5 * length + 50):
        # runs of equal values and plateaus test the ties, the noise the rest
        v = float(rng.randint(-3, 3)) if k % 7 < 3 else rng.gauss(0.0, 1.0)
        window.append(v)
        extremes.push(v)
        assert (extremes.high(), extremes.low()) == (max(window), min(window))


def test_the_guard_sees_what_the_full_pass_sees():
    """The guard lets a window under the floor go without its pass: the same verdicts, period by
    period, as the pass over every window (a ringing that grows, then one that dies away)."""
    period = 0.004
    fast = StabilityGuard([2], [0, 0, 5.0, 0, 0, 0], period)
    plain = StabilityGuard([2], [0, 0, 5.0, 0, 0, 0], period)
    history: deque[float] = deque(maxlen=plain.length)
    rng = random.Random(3)
    verdicts = []
    for k in range(2000):
        t = k * period
        size = 0.1 + 2.0 * min(t, 2.0) if t < 4.0 else 4.0 * math.exp(-(t - 4.0))
        e = size * math.sin(2 * math.pi * 6.0 * t) + rng.gauss(0.0, 0.05)
        history.append(e)
        full = plain.oscillation(list(history), plain.floor[0]) if len(history) == plain.length else None
        seen = fast.update([e], False)
        assert (seen.frequency, seen.amplitude) == full if seen is not None else full is None
        verdicts.append(seen is not None)
    assert any(verdicts) and not all(verdicts[plain.length :])  # both kinds of window met


@pytest.mark.parametrize("length", [4, 11, 300])
def test_force_window_gives_the_angles_and_sizes_force_by_force(length):
    rng = random.Random(length)
    window = ForceWindow(length)
    forces: deque[list[float]] = deque(maxlen=length)
    along, axis = [0.6, 0.0, -0.8], [0.8, 0.0, 0.6]
    for k in range(3 * length + 5):
        f = [rng.gauss(0.0, 2.0), rng.gauss(0.0, 0.5), rng.gauss(5.0, 1.0)]
        forces.append(f)
        window.push(f)
        assert window.angles(along, axis) == [_angle(f, along, axis) for f in forces]
        assert window.sizes() == [math.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) for f in forces]
        if k == 2 * length:
            forces.clear()
            window.clear()


def test_the_force_sensor_draws_its_noise_as_one_draw_per_read_would():
    from sim.sensors.force import NOISE_BLOCK, ForceTorqueSensor

    sensor = ForceTorqueSensor(np.random.default_rng(5))
    plain = np.random.default_rng(5)
    for _ in range(NOISE_BLOCK + 10):  # across a block's end
        assert sensor._gauge_noise().tolist() == plain.normal(0.0, sensor._noise_counts, 6).tolist()
