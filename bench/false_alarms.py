"""The stability guard and the stall watch against every robot program of programs/: periods 1, 4,
28 ms, seeds 1-3.

Each program runs as `april run` does (with its NAME.args, the period and seed overridden),
and a run counts as a false alarm when it ends with an Unstable or a Stalled stop. The programs that are
meant to stop (overforce, out_of_reach) stop as their NAME.status says, and those are
reported, not counted. Prints one row per program and period (the statuses over the seeds)
and the count of false alarms (the bar: none).

    .venv/bin/python bench/false_alarms.py [--periods 1,4,28] [--seeds 1,2,3] [-j 2] [--programs fig4a,fig4c]
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROGRAMS = ROOT / "programs"


def robot_programs() -> list[Path]:
    return sorted(
        p
        for p in PROGRAMS.glob("*.april")
        if "Robot" in p.read_text() and p.with_suffix(".expected").exists()
    )


def run(program: Path, period: int, seed: int) -> tuple[int, str]:
    """(exit status, the last line of stderr) of one run."""
    extra = program.with_suffix(".args")
    args = shlex.split(extra.read_text()) if extra.exists() else []
    keep: list[str] = []
    skip = False
    for a in args:  # drop the program's own --period/--seed
        if skip:
            skip = False
            continue
        if a in ("--period", "--seed"):
            skip = True
            continue
        keep.append(a)
    command = [sys.executable, "-m", "april_lang", "run", program.name, *keep]
    command += ["--period", str(period), "--seed", str(seed)]
    # from the program's folder, as `april test` runs it (NAME.args name files beside it)
    done = subprocess.run(
        command, cwd=program.parent, capture_output=True, text=True, stdin=subprocess.DEVNULL
    )
    lines = [line for line in done.stderr.splitlines() if "error" in line]
    return done.returncode, lines[0] if lines else ""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--periods", default="1,4,28")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--programs", default="", help="only these (names without .april, comma-separated)")
    args = ap.parse_args()
    periods = [int(p) for p in args.periods.split(",")]
    seeds = [int(s) for s in args.seeds.split(",")]
    only = set(args.programs.split(",")) - {""}
    programs = [p for p in robot_programs() if not only or p.stem in only]
    jobs = [(p, period, seed) for p in programs for period in periods for seed in seeds]
    with ThreadPoolExecutor(args.j) as pool:
        results = list(pool.map(lambda job: run(*job), jobs))
    false_alarms = 0
    for (program, period, seed), (status, message) in zip(jobs, results, strict=True):
        expected = program.with_suffix(".status")
        wanted = int(expected.read_text()) if expected.exists() else 0
        alarm = "Unstable" in message or "Stalled" in message
        false_alarms += alarm
        mark = "ok" if status == wanted and not alarm else "UNEXPECTED"
        print(f"{program.stem:>18} {period:>3} ms seed {seed}: exit {status} {mark} {message}", flush=True)
    print(f"false alarms (Unstable or Stalled stops): {false_alarms} of {len(jobs)} runs (bar: 0)")


if __name__ == "__main__":
    main()
