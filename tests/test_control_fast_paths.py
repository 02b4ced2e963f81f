"""The control loop's fast paths against the plain definitions they replace (no simulator):
each must give the very same floats, since the trace of a run may show a last-bit change
(Fig. 4a's settle at 28 ms does, from 36.7 s on). docs/performance.md, Control loop."""

from __future__ import annotations

import math
import random
from collections import deque

import numpy as np
import pytest

from april_lang.runtime import contact_estimate
from april_lang.runtime.contact_estimate import ForceWindow, SurfaceTracker, _angle
from april_lang.runtime.guard import StabilityGuard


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


def plain_steady_tilt(tracker: SurfaceTracker, along, axis, stiffness):
    """SurfaceTracker.steady_tilt as its docstring defines it, force by force from the path."""
    if len(tracker.path) < tracker.length:
        return None
    (p0, f0), (p1, f1) = tracker.path[0], tracker.path[-1]
    d = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]]
    ds = d[0] * along[0] + d[1] * along[1] + d[2] * along[2]
    dz = d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2]
    if ds < contact_estimate.MIN_PATH:
        return None
    angles = [_angle(f, along, axis) for _, f in tracker.path]
    if max(angles) - min(angles) > contact_estimate.STEADY_ANGLE:
        return None
    if stiffness is None:
        sizes = [math.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) for _, f in tracker.path]
        if max(sizes) - min(sizes) > contact_estimate.STEADY_FORCE * sum(sizes) / len(sizes):
            return None
    else:
        push0 = f0[0] * axis[0] + f0[1] * axis[1] + f0[2] * axis[2]
        push1 = f1[0] * axis[0] + f1[1] * axis[1] + f1[2] * axis[2]
        dz -= (push1 - push0) / stiffness
    return math.atan2(-dz, ds), sum(angles) / len(angles)


@pytest.mark.parametrize("stiffness", [None, 40.0])
def test_the_steady_tilt_is_the_plain_pass(stiffness):
    """steady_tilt's pass over the ForceWindow gives the plain pass's verdicts and numbers, period by
    period, windows near the bound included (the force's lean swept through STEADY_ANGLE, some
    windows spreading by it to the last bit)."""
    period = 0.004
    tracker = SurfaceTracker(period)
    rng = random.Random(7 if stiffness is None else 8)
    along, axis = [0.6, 0.0, -0.8], [0.8, 0.0, 0.6]
    kinds, near = set(), 0
    for k in range(1200):
        # the lean swings with an amplitude that steps across the bound, and now and then a
        # window is made to spread by exactly STEADY_ANGLE (its last force that far from its least)
        spread = contact_estimate.STEADY_ANGLE * (0.6, 0.98, 1.3)[k // 150 % 3]
        lean = 0.2 + 0.5 * spread * math.sin(k * 0.7) + rng.gauss(0.0, 1e-4)
        if k % 150 == 100:
            lean = (
                min(_angle(f, along, axis) for _, f in list(tracker.path)[1:]) + contact_estimate.STEADY_ANGLE
            )
        size = 5.0 + rng.gauss(0.0, 0.1)
        f = [size * (math.sin(lean) * a + math.cos(lean) * z) for a, z in zip(along, axis, strict=True)]
        position = [0.5 * k * a for a in along]  # 0.5 mm a period along the surface
        tracker.path.append((position, f))
        tracker.forces.push(f)
        got = tracker.steady_tilt(along, axis, stiffness)
        angles = [_angle(f, along, axis) for _, f in tracker.path]
        near += abs(max(angles) - min(angles) - contact_estimate.STEADY_ANGLE) < 1e-12
        assert got == plain_steady_tilt(tracker, along, axis, stiffness)
        kinds.add(got is None)
    assert kinds == {True, False} and near > 0


def test_the_force_sensor_draws_its_noise_as_one_draw_per_read_would():
    from sim.sensors.force import NOISE_BLOCK, ForceTorqueSensor

    sensor = ForceTorqueSensor(np.random.default_rng(5))
    plain = np.random.default_rng(5)
    for _ in range(NOISE_BLOCK + 10):  # across a block's end
        assert sensor._gauge_noise().tolist() == plain.normal(0.0, sensor._noise_counts, 6).tolist()


def test_the_trace_writes_its_rows_in_batches_as_it_would_one_by_one(tmp_path):
    """Rows across batch boundaries, a status and a stop set on the last row written, a note on
    the next row (two at once on one), a flush in the middle: each line as the contract's row,
    formatted alone."""
    from april_lang.runtime.trace import COLUMNS, ROWS_PER_WRITE, Trace
    from april_lang.runtime.values import Force

    path = tmp_path / "t.csv"
    trace = Trace(str(path))
    trace.setpoint = Force((0.0, 0.0, 5.0, 0.0, 0.0, 0.0))
    trace.controlled = np.array([False, False, True, False, False, False])
    rng = np.random.default_rng(2)
    expected = []
    for k in range(2 * ROWS_PER_WRITE + 7):
        t, pose, wrench, q = 0.001 * k, rng.normal(size=6) * 100, rng.normal(size=6), rng.normal(size=6) * 90
        ir = None if k % 3 else np.array([12.5, 1.0e6, 3.0, 40.0, 1.0e6, 7.25])
        note = "corner preview: 3.0 mm/s of 10.0" if k % 70 == 13 else ""
        if note:
            trace.note(note)
            if k == 13:
                trace.note("a second, on the same row")
                note += "; a second; on the same row"
        trace.row(t, tuple(pose.tolist()), wrench, ir, None if k % 5 else 250.0, "CompMove", 41, "", q)
        status = stop = ""
        if k % 100 == 99:
            status, stop = "EndReached", "Unstable: fz oscillates, 3 Hz"
            trace.mark_status(status)
            trace.mark_stop(stop)
        if k == ROWS_PER_WRITE + 3:
            trace.flush()
        cells = [f"{t:.4f}"] + [f"{v:.3f}" for v in pose] + [f"{v:.3f}" for v in wrench[:3]]
        cells += [f"{v:.4f}" for v in wrench[3:]]
        cells += [""] * 6 if ir is None else ["" if d >= 1.0e6 else f"{d:.3f}" for d in ir]
        cells += ["" if k % 5 else "250.000", "CompMove", "41", status] + [f"{v:.3f}" for v in q]
        cells += ["0.000", "0.000", "5.000", "0.000", "0.000", "0.000"] + [""] * 6  # the setpoint
        cells += ["fz", stop.replace(",", ";"), note]
        expected.append(",".join(cells))
    trace.close()
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(COLUMNS)
    assert lines[1:] == expected


def test_the_law_gives_what_its_numpy_form_gives():
    """damping.force_correction works Fd − Fc in plain floats: the same floats as numpy's."""
    from april_lang.runtime import damping

    rng = np.random.default_rng(4)
    for _ in range(200):
        gain = rng.normal(size=(6, 6))
        setpoint = rng.normal(size=6) * 5
        setpoint[rng.random(6) < 0.3] = np.nan
        measured = rng.normal(size=6) * 5
        error = np.where(np.isnan(setpoint), 0.0, setpoint - measured)
        assert damping.force_correction(gain, setpoint, measured.tolist()) == (gain @ error).tolist()
