"""Benchmark of the damping-control runtime: Table 1(a) contour following on the real cell.

For each control period (1 ms and 28 ms), in one run:
  * controlled: the runtime's CompMove over the contour (Speed 10 mm/s, fzd = 5 N,
    Reached(Y)) from a tool 15 mm above the flat start, with the trace off and with it on;
    wall time and simulated time give the real-time factor (simulated s per wall s);
  * bare: a fresh cell brought to the same start, then the same simulated time stepped
    with the very twists the controller sent, replayed tick by tick (same contact, same
    physics, no runtime), so that controlled / bare is the runtime's overhead;
  * the trace writer's share of a period: (traced − untraced) / traced.
Then the whole process: `april run programs/table1a.april --period 1 --trace CSV` (start-up,
compiling, the Move to the start and the CompMove), its simulated time over its wall time,
beside pybullet alone stepping the same URDF at 1 kHz for as long (stepSimulation, nothing else).

Each set is run --repeat times (default 3), alternating, and the fastest of each counts;
both wall time and this process's CPU time are measured (on a shared machine the CPU
time is the steadier figure: other processes do not add to it).
Bars (issue 17): whole process with the trace >= 20x real time at 1 ms; runtime overhead
<= 1.5x bare stepping; the trace writer <= 5 % of a period. The columns us/tick and
runtime us/period split the controlled run: the bare cell's microseconds per 1 ms tick, and
what the runtime adds per control period (controlled minus bare, over the periods).

    .venv/bin/python bench/control.py [--repeat N] [--periods 1,28] [--no-process]
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

# Run as a script, this folder comes first on sys.path and bench/sim.py would hide the sim
# package: take the folder out (python -m bench.control needs no such help).
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import pybullet as pb  # noqa: E402

from april_lang.runtime import frames  # noqa: E402
from april_lang.runtime.robot import Robot  # noqa: E402
from april_lang.runtime.values import Force, Reached, Sensor  # noqa: E402
from sim.make_urdf import URDF_PATH  # noqa: E402
from sim.simcell import SimCell  # noqa: E402

DOWN = (0.0, 180.0, 0.0)
SIM_TICK_S = 0.001  # SimCell's default tick
PROGRAMS = _HERE.parent / "programs"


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
    folder = tempfile.TemporaryDirectory()
    path = os.path.join(folder.name, "trace.csv") if trace else None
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
    robot.flush()  # the trace's last rows written: part of the period's cost
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    sim = cell.time() - t0
    robot.close()
    cell.close()
    folder.cleanup()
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


def whole_process() -> tuple[float, float, float]:
    """(wall s, CPU s, simulated s) of `april run programs/table1a.april --period 1 --trace`."""
    with tempfile.TemporaryDirectory() as folder:
        trace = os.path.join(folder, "table1a.csv")
        command = [sys.executable, "-m", "april_lang", "run", "table1a.april", "--period", "1"]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall0 = time.perf_counter()
        args = [*command, "--seed", "1", "--trace", trace]
        subprocess.run(args, cwd=PROGRAMS, check=True, capture_output=True)
        wall = time.perf_counter() - wall0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        with open(trace, encoding="utf-8") as f:
            last = list(csv.reader(f))[-1]
        return wall, cpu, float(last[0])


def pybullet_alone(sim_seconds: float) -> tuple[float, float]:
    """(wall s, CPU s) of pybullet stepping the arm's URDF at 1 kHz for sim_seconds, nothing else."""
    client = pb.connect(pb.DIRECT)
    pb.setTimeStep(SIM_TICK_S, physicsClientId=client)
    pb.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
    flags = pb.URDF_USE_INERTIA_FROM_FILE
    pb.loadURDF(str(URDF_PATH), useFixedBase=True, flags=flags, physicsClientId=client)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    for _ in range(round(sim_seconds / SIM_TICK_S)):
        pb.stepSimulation(physicsClientId=client)
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    pb.disconnect(client)
    return wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3, help="runs of each set; the fastest counts (default 3)")
    ap.add_argument("--periods", default="1,28", help="control periods, ms (default 1,28)")
    ap.add_argument("--no-process", action="store_true", help="leave out the whole-process run")
    args = ap.parse_args()
    repeat = max(1, args.repeat)
    print(f"Table 1(a) contour following, Speed 10 mm/s, fzd 5 N, best of {repeat}")
    print(
        f"{'period':>7} {'time':>4} {'sim s':>6} {'RTF':>6} {'RTF trace':>9} {'bare RTF':>8} "
        f"{'overhead':>8} {'+trace':>7} {'trace share':>11} {'us/tick':>8} {'runtime us/period':>17}"
    )
    for period_ms in [int(p) for p in args.periods.split(",")]:
        best = {clock: [math.inf, math.inf, math.inf] for clock in ("wall", "cpu")}  # plain, traced, bare
        for _ in range(repeat):
            wall, cpu, sim, sent = controlled(period_ms, False)
            traced_wall, traced_cpu, _, _ = controlled(period_ms, True)
            bare_wall, bare_cpu = bare(period_ms, sim, sent)
            got = {"wall": (wall, traced_wall, bare_wall), "cpu": (cpu, traced_cpu, bare_cpu)}
            for clock in best:
                best[clock] = [min(b, g) for b, g in zip(best[clock], got[clock], strict=True)]
        ticks, periods = round(sim / SIM_TICK_S), round(sim / (period_ms / 1000.0))
        for clock, (plain_s, traced_s, bare_s) in best.items():
            print(
                f"{period_ms:>5}ms {clock:>4} {sim:6.2f} {sim / plain_s:6.1f} {sim / traced_s:9.1f} "
                f"{sim / bare_s:8.1f} {plain_s / bare_s:7.2f}x {traced_s / bare_s:6.2f}x "
                f"{(traced_s - plain_s) / traced_s:10.1%} {bare_s / ticks * 1e6:8.1f} "
                f"{(plain_s - bare_s) / periods * 1e6:17.1f}"
            )
    if not args.no_process:
        runs = [(whole_process(), None) for _ in range(repeat)]
        (wall, cpu, sim), _ = min(runs, key=lambda r: r[0][0])
        alone_wall, alone_cpu = min((pybullet_alone(sim) for _ in range(repeat)), key=lambda r: r[0])
        print(
            f"whole process, programs/table1a.april at 1 ms with --trace: {sim:.2f} s simulated, "
            f"{sim / wall:.1f}x real time wall ({sim / cpu:.1f}x CPU); pybullet alone stepping the URDF "
            f"{sim / alone_wall:.1f}x wall ({sim / alone_cpu:.1f}x CPU): the process runs at "
            f"{alone_wall / wall:.2f} of it"
        )
    print("bars: the whole process >= 20x real time at 1 ms with the trace; overhead <= 1.5x;", end=" ")
    print("the trace writer <= 5 % of a period")


if __name__ == "__main__":
    main()
