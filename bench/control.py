"""Benchmark of the damping-control runtime: Table 1(a) contour following on the real cell.

For each control period (1 ms and 28 ms), in one run:
  * controlled: the runtime's CompMove over the contour (Speed 10 mm/s, fzd = 5 N,
    Reached(Y)) from a tool 15 mm above the flat start; wall time and simulated time
    give the real-time factor (simulated s per wall s);
  * bare: a fresh cell brought to the same start, then the same simulated time stepped
    with the very twists the controller sent, replayed tick by tick (same contact, same
    physics, no runtime), so that controlled / bare is the runtime's overhead.

Each pair is run --repeat times (default 3), alternating, and the fastest of each counts;
both wall time and this process's CPU time are measured (on a shared machine the CPU
time is the steadier figure: other processes do not add to it).
Bars (issue 4): RTF >= 10 at 1 ms; overhead <= 2x bare stepping. The last two columns split
the controlled run: the bare cell's microseconds per 1 ms tick, and what the runtime adds per
control period (controlled minus bare, over the periods).

    .venv/bin/python bench/control.py [--trace] [--repeat N]
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

# Run as a script, this folder comes first on sys.path and bench/sim.py would hide the sim
# package: take the folder out (python -m bench.control needs no such help).
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

from april_lang.runtime import frames  # noqa: E402
from april_lang.runtime.robot import Robot  # noqa: E402
from april_lang.runtime.values import Force, Reached, Sensor  # noqa: E402
from sim.simcell import SimCell  # noqa: E402

DOWN = (0.0, 180.0, 0.0)
SIM_TICK_S = 0.001  # SimCell's default tick


def contour_pose(robot: Robot, y_mm: float, height_mm: float) -> np.ndarray:
    c = robot.obj("contour")
    p = c[:3, 3] + c[:3, :3] @ np.array([0.0, y_mm, height_mm])
    return frames.trans(*p, *DOWN)


def to_start(cell: SimCell, period_ms: int, trace: str | None) -> Robot:
    robot = Robot(cell, period_ms=period_ms, trace_path=trace)
    tip = robot.peg_tip()
    robot.tool(tip)
    robot.force_ref(tip)
    robot.speed(10.0)
    robot.move(contour_pose(robot, 10.0, 15.0))
    return robot


def controlled(period_ms: int, trace: bool) -> tuple[float, float, float, list[tuple[int, np.ndarray]]]:
    """(wall s, CPU s, simulated s, [(tick index, twist)]) of one Table 1(a) follow."""
    cell = SimCell(seed=0)
    path = tempfile.mktemp(suffix=".csv") if trace else None
    robot = to_start(cell, period_ms, path)
    sent: list[tuple[float, np.ndarray]] = []  # (sim time, twist): tick indices made after timing
    command, clock = cell.command_cartesian_velocity, cell.time

    def record(twist: np.ndarray) -> None:
        sent.append((clock(), twist.copy()))
        command(twist)

    cell.command_cartesian_velocity = record  # type: ignore[method-assign]
    tip = robot.peg_tip()
    target = contour_pose(robot, 310.0, 0.0)
    t0, wall0, cpu0 = cell.time(), time.perf_counter(), time.process_time()
    robot.compmove(Sensor.ForceSensor, tip, target, Force((0, 0, 5.0, 0, 0, 0)), Reached(1))
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    sim = cell.time() - t0
    robot.close()
    cell.close()
    return wall, cpu, sim, [(round((t - t0) / cell.tick), twist) for t, twist in sent]


def bare(period_ms: int, sim_seconds: float, sent: list[tuple[int, np.ndarray]]) -> tuple[float, float]:
    """(wall s, CPU s) of stepping a fresh cell for sim_seconds with the recorded twists."""
    cell = SimCell(seed=0)
    to_start(cell, period_ms, None).close()
    ticks = round(sim_seconds / cell.tick)
    commands = dict(sent)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    for k in range(ticks):
        twist = commands.get(k)
        if twist is not None:
            cell.command_cartesian_velocity(twist)
        cell.step(cell.tick)
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    cell.close()
    return wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trace", action="store_true", help="write the trace CSV during the controlled runs")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each pair; the fastest counts (default 3)")
    args = ap.parse_args()
    print(
        f"Table 1(a) contour following, Speed 10 mm/s, fzd 5 N, trace {'on' if args.trace else 'off'}, "
        f"best of {args.repeat}"
    )
    print(
        f"{'period':>7} {'time':>4} {'sim s':>7} {'ctrl s':>7} {'RTF':>6} {'bare s':>7} {'bare RTF':>8} "
        f"{'overhead':>8} {'us/tick':>8} {'runtime us/period':>17}"
    )
    for period_ms in (1, 28):
        best = {"wall": [math.inf, math.inf], "cpu": [math.inf, math.inf]}
        for _ in range(max(1, args.repeat)):
            wall, cpu, sim, sent = controlled(period_ms, args.trace)
            bare_wall, bare_cpu = bare(period_ms, sim, sent)
            best["wall"] = [min(best["wall"][0], wall), min(best["wall"][1], bare_wall)]
            best["cpu"] = [min(best["cpu"][0], cpu), min(best["cpu"][1], bare_cpu)]
        ticks, periods = round(sim / SIM_TICK_S), round(sim / (period_ms / 1000.0))
        for clock, (ctrl_s, bare_s) in best.items():
            print(
                f"{period_ms:>5}ms {clock:>4} {sim:7.2f} {ctrl_s:7.2f} {sim / ctrl_s:6.1f} {bare_s:7.2f} "
                f"{sim / bare_s:8.1f} {ctrl_s / bare_s:7.2f}x {bare_s / ticks * 1e6:8.1f} "
                f"{(ctrl_s - bare_s) / periods * 1e6:17.1f}"
            )
    print("bars: RTF >= 10 at 1 ms; overhead <= 2x bare stepping")


if __name__ == "__main__":
    main()
