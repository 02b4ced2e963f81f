"""Where the force loop starts to oscillate: measured in the simulated cell against the model.

For each control period (1, 4, 28 ms) and effective contact stiffness (2, 20, 100, 200 N/mm),
every box of the cell is given that stiffness (met directly: no robot compliance in series,
so that 200 N/mm, stiffer than this arm and sensor allow, can be reached too) and the
onset gain k33 is found by bisection: the peg presses 5 N on the contour's first flat, a
CompMove with a safe gain settles it for 1 s, then a CompMove with the trial gain holds for
2 s, and the trial is unstable when the standard deviation of fz over its last second is
above ONSET_STD (the noise-driven wander of a stable loop stays below a quarter of it; an
oscillation limited by the 50 mm/s correction bound does not), or a safety stop ends it.
The model's critical gain (april_lang/runtime/stability.py) is printed beside it, with the
ratio measured / model (the bar: within ±30 %).

    .venv/bin/python bench/stability.py [--periods 1,4,28] [--stiffness 2,20,100,200] [--seed 1]
"""

from __future__ import annotations

import argparse
import csv
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

from april_lang.runtime import frames  # noqa: E402
from april_lang.runtime.robot import Robot  # noqa: E402
from april_lang.runtime.stability import critical_gain, loop_parameters  # noqa: E402
from april_lang.runtime.values import After, Force, Gain, Sensor  # noqa: E402
from sim.contact import Surface  # noqa: E402
from sim.simcell import SimCell  # noqa: E402

ONSET_STD = 0.25  # N
PRESS = 5.0  # N
DOWN = (0.0, 180.0, 0.0)


def on_flat(robot: Robot, height_mm: float) -> np.ndarray:
    c = robot.obj("contour")
    p = c[:3, 3] + c[:3, :3] @ np.array([0.0, 30.0, height_mm])
    return frames.trans(*p, *DOWN)


def hold_std(stiffness: float, period_ms: int, gain: float, settle_gain: float, seed: int) -> float:
    """std of fz (N) over the last second of a 2 s hold at `gain`; inf on a safety stop."""
    cell = SimCell(seed=seed)
    cell.set_surfaces(Surface(stiffness * 1e3, 0.0), series_compliance=0.0)
    fd, trace = tempfile.mkstemp(suffix=".csv")
    os.close(fd)
    try:
        robot = Robot(cell, period_ms=period_ms, trace_path=trace)
        tip = robot.peg_tip()
        robot.tool(tip)
        robot.force_ref(tip)
        robot.move(on_flat(robot, 0.05 - PRESS / stiffness))
        robot.tolerate(True)
        here = on_flat(robot, 0.0)
        setpoint = Force((0.0, 0.0, PRESS, 0.0, 0.0, 0.0))
        robot.gain(Gain.diagonal([0.0, 0.0, settle_gain, 0.0, 0.0, 0.0]))
        robot.compmove(Sensor.ForceSensor, tip, here, setpoint, After(1.0))
        robot.gain(Gain.diagonal([0.0, 0.0, gain, 0.0, 0.0, 0.0]))
        status = robot.compmove(Sensor.ForceSensor, tip, here, setpoint, After(2.0))
        robot.close()
        if status.name != "EndTime":
            return float("inf")
        with open(trace, newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["motion"] == "CompMove"]
        t = np.array([float(r["t"]) for r in rows])
        fz = np.array([float(r["fz"]) for r in rows])
        return float(fz[t > t[-1] - 1.0].std())
    finally:
        cell.close()
        os.unlink(trace)


def measured_onset(stiffness: float, period_ms: int, model: float, seed: int, steps: int) -> float:
    """The bisected onset gain between model/4 and 4·model."""
    settle = model / 10.0
    lo, hi = model / 4.0, model * 4.0
    for _ in range(steps):
        mid = (lo * hi) ** 0.5
        if hold_std(stiffness, period_ms, mid, settle, seed) > ONSET_STD:
            hi = mid
        else:
            lo = mid
    return (lo * hi) ** 0.5


def model_onset(stiffness: float, period_ms: int) -> float:
    cell = SimCell()
    try:
        robot = Robot(cell, period_ms=period_ms)
        return critical_gain(loop_parameters(robot.control), stiffness)
    finally:
        cell.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--periods", default="1,4,28")
    ap.add_argument("--stiffness", default="2,20,100,200")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--steps", type=int, default=7, help="bisection steps (each halves the log range)")
    args = ap.parse_args()
    print(f"{'period ms':>9} {'S N/mm':>7} {'model k':>9} {'measured k':>11} {'measured/model':>15}")
    worst = 0.0
    for period in [int(p) for p in args.periods.split(",")]:
        for stiffness in [float(s) for s in args.stiffness.split(",")]:
            model = model_onset(stiffness, period)
            measured = measured_onset(stiffness, period, model, args.seed, args.steps)
            ratio = measured / model
            worst = max(worst, abs(ratio - 1.0))
            print(f"{period:>9} {stiffness:>7g} {model:>9.3g} {measured:>11.3g} {ratio:>15.2f}", flush=True)
    print(f"largest deviation of the model from the measured onset: {worst * 100:.0f} % (bar: 30 %)")


if __name__ == "__main__":
    main()
