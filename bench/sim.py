"""How fast the simulated cell runs: simulated seconds per wall second at 1 kHz physics.

    .venv/bin/python bench/sim.py [--seconds S]      (or: python -m bench.sim)

Two scenes, each bare (no sensor read), with all sensors (force, six IR, ultrasound) read
every 4 ms, and every 1 ms, all in the same run so the ratios compare:

  hold       the arm holds a pose with the peg over the table (free space)
  compliant  the peg presses on the contour and slides along it under a Cartesian
             velocity command (what a CompMove does every tick: DLS Jacobian, contact)

The bar (issue 3): at least 20x real time with the sensors read every 4 ms. Each row is
the best of --repeats runs (other jobs on the machine only slow a run down), wall-clock and
CPU time of this process taken separately; the CPU figures hold up on a loaded machine.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

# Run as a script, this file's folder comes first on sys.path and its own name would hide
# the sim package: take the folder out (python -m bench.sim needs no such help).
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

from sim.cell import CONTOUR_RISE, WORK_POSE_DEG  # noqa: E402
from sim.puma560 import MODEL  # noqa: E402
from sim.simcell import SimCell  # noqa: E402

TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])


def joints_for_tip(sim: SimCell, tip: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = TOOL_DOWN
    t[:3, 3] = tip - TOOL_DOWN @ sim.equipped().tip[:3, 3]
    q = MODEL.solve(t, np.radians(WORK_POSE_DEG)).q
    if q is None:
        raise SystemExit(f"bench set-up: no joint solution for the tip at {tip}")
    return q


def set_up(sim: SimCell, scene: str) -> None:
    contour = sim.objects()["contour"][:3, 3]
    if scene == "hold":
        sim.reset_joints(joints_for_tip(sim, contour + np.array([0.0, 0.05, 0.06])))
    else:  # on the flat top, pressed 2.5 mm (5 N), sliding along +Y at 10 mm/s
        sim.reset_joints(joints_for_tip(sim, contour + np.array([0.0, 0.125, CONTOUR_RISE - 0.0025])))
        sim.command_cartesian_velocity(np.array([0.0, 0.010, 0.0, 0.0, 0.0, 0.0]))
    sim.step(0.05)


def run(sim: SimCell, seconds: float, sensor_period: float | None) -> tuple[float, float]:
    """Simulated seconds per wall second, and per CPU second of this process, over
    `seconds` of simulated time (the CPU figure leaves out other jobs on the machine)."""
    ticks = int(round(seconds / sim.tick))
    every = ticks + 1 if sensor_period is None else int(round(sensor_period / sim.tick))
    start, cpu = time.perf_counter(), time.process_time()
    for k in range(1, ticks + 1):
        sim.step(sim.tick)
        if k % every == 0:
            sim.read_force()
            sim.read_ir()
            sim.read_ultrasound()
    return seconds / (time.perf_counter() - start), seconds / (time.process_time() - cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per measurement")
    parser.add_argument("--repeats", type=int, default=5, help="measurements per row; the best is shown")
    args = parser.parse_args()
    sim = SimCell(seed=0)
    print(
        f"physics and servo tick {sim.tick * 1000:.0f} ms; best of {args.repeats} runs "
        f"of {args.seconds:g} s simulated per row"
    )
    print(
        f"{'scene':<10} {'sensors':<12} {'sim s / wall s':>15} {'sim s / CPU s':>14} "
        f"{'CPU ms per sim s':>17} {'wall us per tick':>17}"
    )
    results = {}
    for scene in ("hold", "compliant"):
        for label, period in (("none", None), ("every 4 ms", 0.004), ("every 1 ms", 0.001)):
            ratio, cpu_ratio = 0.0, 0.0
            for _ in range(args.repeats):
                set_up(sim, scene)
                wall, cpu = run(sim, args.seconds, period)
                ratio, cpu_ratio = max(ratio, wall), max(cpu_ratio, cpu)
            results[(scene, label)] = ratio, cpu_ratio
            print(
                f"{scene:<10} {label:<12} {ratio:>14.1f}x {cpu_ratio:>13.1f}x "
                f"{1000 / cpu_ratio:>17.1f} {1e6 * sim.tick / ratio:>17.0f}"
            )
    sim.close()
    bar, cpu_bar = results[("hold", "every 4 ms")]
    verdict = "met" if bar >= 20 else "NOT met"
    print(
        f"bar: >= 20x real time with sensors every 4 ms (hold): {bar:.1f}x wall "
        f"({cpu_bar:.1f}x CPU) -> {verdict}"
    )


if __name__ == "__main__":
    main()
