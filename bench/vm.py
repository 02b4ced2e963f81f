"""VM benchmark: the same compute work written once in APRIL (bench/vm/NAME.april) and once in
plain Python (bench/vm/NAME.py, the same algorithm), timed in the same run, best of 3.

    .venv/bin/python bench/vm.py [--repeat 3] [--phases] [NAME ...]

Prints, per program, two measurements and their ratios april/CPython:
  - whole process: the wall time of `april run NAME.april` against `python NAME.py` (the same
    interpreter that runs april, so the ratio measures april, not a Python version); start-up
    (imports, parse, check, compile) is in it: the best of the runs takes the compile from a
    fresh program cache that the first run fills, or with --cold compiles every time;
  - VM execution: in this process, the time of running the loaded program (Machine.run, after the
    translation) against exec of the twin's compiled code: what the VM itself costs.
then the geometric means against the bar (<= 1.5x), and start-up: the wall time of `april run
programs/hello.april` against `python -c pass` and against gm2 compiling and running the same
program (skipped with a message when gm2 is not installed).
Both versions of each program must print the same result, or the benchmark stops with an error.
With --phases, only where one process spends the time of each program: front end, translation, run.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SUITE = REPO / "bench" / "vm"
HELLO = REPO / "programs" / "hello.april"
BAR = 1.5


def april_command() -> list[str]:
    return [sys.executable, "-m", "april_lang", "run"]


# the environment of the whole processes: set in main() (the program cache's folder, or none)
ENV = dict(os.environ)


def timed(cmd: list[str], cwd: Path = REPO) -> tuple[float, str]:
    """Wall time of one whole process and what it printed; a failure stops the benchmark."""
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=ENV)
    elapsed = time.perf_counter() - start
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed with status {proc.returncode}:\n{proc.stderr}")
    return elapsed, proc.stdout


def best_of(cmd: list[str], repeat: int, cwd: Path = REPO) -> tuple[float, str]:
    runs = [timed(cmd, cwd) for _ in range(repeat)]
    return min(t for t, _ in runs), runs[0][1]


def vm_execution(name: str, repeat: int) -> tuple[float, float, str, str]:
    """In this process: the best time of the loaded APRIL program's run and of the twin's exec."""
    from april_lang.driver import Output, RunOptions, compile_source, make_context
    from april_lang.vm import Machine

    path = SUITE / f"{name}.april"
    april_t, python_t = math.inf, math.inf
    april_out = python_out = ""
    for _ in range(repeat):
        buffer = io.StringIO()
        output = Output(buffer)
        prog = compile_source(path.read_text(), str(path))
        machine = Machine(prog, make_context(output, io.StringIO(), RunOptions(), None, str(path)))
        start = time.perf_counter()
        machine.run()
        april_t = min(april_t, time.perf_counter() - start)
        output.flush()
        april_out = buffer.getvalue()
        twin = compile((SUITE / f"{name}.py").read_text(), str(SUITE / f"{name}.py"), "exec")
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            start = time.perf_counter()
            exec(twin, {"__name__": "__main__"})
            python_t = min(python_t, time.perf_counter() - start)
        python_out = printed.getvalue()
    return april_t, python_t, april_out, python_out


def phases(names: list[str], repeat: int) -> None:
    """In this process, per program, the best time of each phase: the front end (parse, check,
    compile to bytecode), the translation (bytecode into Python functions and CPython's compile of
    them: Machine()), the run."""
    from april_lang.driver import Output, RunOptions, compile_source, make_context
    from april_lang.vm import Machine

    print(f"\n{'program':<10} {'front end':>10} {'translation':>12} {'run':>9}")
    for name in names:
        path = SUITE / f"{name}.april"
        best = [math.inf, math.inf, math.inf]
        for _ in range(repeat):
            t0 = time.perf_counter()
            prog = compile_source(path.read_text(), str(path))
            t1 = time.perf_counter()
            ctx = make_context(Output(io.StringIO()), io.StringIO(), RunOptions(), None, str(path))
            machine = Machine(prog, ctx)
            t2 = time.perf_counter()
            machine.run()
            t3 = time.perf_counter()
            best = [min(b, t) for b, t in zip(best, (t1 - t0, t2 - t1, t3 - t2), strict=True)]
        print(f"{name:<10} {best[0] * 1000:8.0f} ms {best[1] * 1000:10.0f} ms {best[2]:7.3f} s")


def compute_suite(names: list[str], repeat: int) -> tuple[list[float], list[float]]:
    print(f"{'':<10} {'whole process':^29}   {'VM execution':^29}")
    head = f"{'april s':>9} {'CPython s':>10} {'ratio':>7}"
    print(f"{'program':<10} {head}   {head}   result")
    whole, execution = [], []
    for name in names:
        april_t, april_out = best_of([*april_command(), str(SUITE / f"{name}.april")], repeat)
        python_t, python_out = best_of([sys.executable, str(SUITE / f"{name}.py")], repeat)
        if april_out.split() != python_out.split():
            raise SystemExit(f"{name}: april printed {april_out!r} but Python printed {python_out!r}")
        vm_t, twin_t, vm_out, twin_out = vm_execution(name, repeat)
        if vm_out.split() != twin_out.split() or vm_out.split() != april_out.split():
            raise SystemExit(f"{name}: in-process runs printed {vm_out!r} and {twin_out!r}")
        whole.append(april_t / python_t)
        execution.append(vm_t / twin_t)
        print(
            f"{name:<10} {april_t:9.3f} {python_t:10.3f} {whole[-1]:6.2f}x   "
            f"{vm_t:9.3f} {twin_t:10.3f} {execution[-1]:6.2f}x   {april_out.strip()}"
        )
    return whole, execution


def geometric_mean(values: list[float]) -> float:
    return math.exp(sum(math.log(v) for v in values) / len(values))


def startup(repeat: int) -> None:
    april_t, _ = best_of([*april_command(), str(HELLO)], repeat)
    python_t, _ = best_of([sys.executable, "-c", "pass"], repeat)
    print(
        f"\nstart-up: april run programs/hello.april {april_t:.3f} s, "
        f"python -c pass {python_t:.3f} s ({april_t / python_t:.1f}x)"
    )
    gm2 = shutil.which("gm2")
    if gm2 is None:
        print("start-up: gm2 is not installed; skipping the gm2 comparison")
        return
    with tempfile.TemporaryDirectory() as work:
        src = Path(work) / "hello.mod"
        src.write_text(HELLO.read_text())
        compile_cmd = [gm2, "-fpim", "-flibs=log,pim,iso", "hello.mod", "-o", "hello", "-lm"]
        times = []
        for _ in range(repeat):
            compile_t, _ = timed(compile_cmd, cwd=Path(work))
            run_t, _ = timed([str(Path(work) / "hello")], cwd=Path(work))
            times.append(compile_t + run_t)
        gm2_t = min(times)
    print(
        f"start-up: gm2 compile + run of the same program {gm2_t:.3f} s "
        f"(april is {april_t / gm2_t:.2f}x of that)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--phases", action="store_true", help="only the time of each phase, in one process")
    parser.add_argument("--cold", action="store_true", help="april compiles every run (no program cache)")
    parser.add_argument("names", nargs="*", help="programs of bench/vm (default: all)")
    args = parser.parse_args()
    names = args.names or sorted(p.stem for p in SUITE.glob("*.april"))
    if args.phases:
        phases(names, args.repeat)
        return
    with tempfile.TemporaryDirectory() as cache:
        if args.cold:
            ENV["APRIL_NO_CACHE"] = "1"
            print("whole processes: april compiles every run (APRIL_NO_CACHE=1)")
        else:
            ENV["APRIL_CACHE_DIR"] = cache
            print("whole processes: the first run fills a fresh program cache, the best is a warm run")
        whole, execution = compute_suite(names, args.repeat)
        print()
        for what, ratios in (("whole process", whole), ("VM execution", execution)):
            mean = geometric_mean(ratios)
            verdict = "meets" if mean <= BAR else "MISSES"
            print(f"geometric mean april/CPython, {what}: {mean:.2f}x ({verdict} the bar of {BAR}x)")
        startup(args.repeat)


if __name__ == "__main__":
    main()
