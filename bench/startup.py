"""Start-up benchmark: whole processes, against `python -c pass` measured in the same run.

    .venv/bin/python bench/startup.py [--repeat 20] [--profile]

  pass        python -c pass                      (the same interpreter: the floor)
  hello-cold  april run programs/hello.april      (no cached compile: parse, check, compile, translate,
                                                   store the program cache's entry, run)
  hello-warm  april run programs/hello.april      (the compile taken from the program cache, run)
  check       april check programs/table1a.april  (the front end on a robot program; nothing runs)
  repl        april repl, fed ':quit'              (the session ready for its first input, then gone)
  repl-input  april repl, fed an import, a statement and ':quit'  (what the first input adds: the
                                                   front end, imported by it, and its compile)

The program cache (april_lang/program_cache.py) is a folder of this benchmark's own: emptied before
each hello-cold, filled for hello-warm. Each command is run once to warm Python's bytecode caches
(PYTHONDONTWRITEBYTECODE is dropped for these processes), then `--repeat` times, the commands
interleaved so that a change in the machine's load falls on all of them; the median wall time of
each is printed with its ratio to `pass` (the bar of issue 17: hello and repl at most 2x).
--profile adds the modules whose import costs the most in one hello of each kind (python -X
importtime). Measure in a regular install (pip install .): an editable one flatters the ratios.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BAR = 2.0


def commands() -> dict[str, tuple[list[str], str]]:
    """name -> (argv, standard input)."""
    script = Path(sys.executable).parent / "april"  # the installed command, beside this interpreter
    april = [str(script)] if script.exists() else [sys.executable, "-m", "april_lang"]
    return {
        "pass": ([sys.executable, "-c", "pass"], ""),
        "hello-cold": ([*april, "run", "programs/hello.april"], ""),
        "hello-warm": ([*april, "run", "programs/hello.april"], ""),
        "check": ([*april, "check", "programs/table1a.april"], ""),
        "repl": ([*april, "repl"], ":quit\n"),
        "repl-input": ([*april, "repl"], 'FROM InOut IMPORT WriteString;\nWriteString("hi")\n:quit\n'),
    }


def editable_install() -> bool:
    """april_lang installed editable (pip install -e): its finder is imported by site into every
    process of the interpreter, `python -c pass` too, which flatters every ratio (about 10 ms of
    imports, pathlib and urllib among them, on the floor); the README installs it regularly."""
    import sysconfig

    site = Path(sysconfig.get_paths()["purelib"])
    return any(site.glob("__editable__*april_lang*")) or any(site.glob("__editable__*april-lang*"))


def environment(cache: str) -> dict[str, str]:
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # a user's machine caches bytecode
    env.pop("APRIL_NO_CACHE", None)
    env["APRIL_CACHE_DIR"] = cache
    return env


def run_once(name: str, argv: list[str], stdin: str, env: dict[str, str]) -> tuple[float, float]:
    """(wall time, CPU time of the process: user + system) of one run."""
    if name.endswith("-cold"):
        shutil.rmtree(env["APRIL_CACHE_DIR"], ignore_errors=True)  # (before the clock starts)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(argv, input=stdin, capture_output=True, text=True, cwd=ROOT, env=env)
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed ({done.returncode}):\n{done.stderr}")
    return elapsed, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def measure(repeat: int, cache: str) -> dict[str, tuple[float, float]]:
    """name -> (median wall time, median CPU time)."""
    env = environment(cache)
    todo = commands()
    for name, (argv, stdin) in todo.items():
        run_once(name, argv, stdin, env)  # warm: bytecode written, files in the page cache
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in todo}
    for _ in range(repeat):
        for name, (argv, stdin) in todo.items():
            times[name].append(run_once(name, argv, stdin, env))
    return {
        name: (statistics.median(t[0] for t in ts), statistics.median(t[1] for t in ts))
        for name, ts in times.items()
    }


def import_profile(cache: str, cold: bool, count: int = 12) -> list[tuple[int, int, str]]:
    """The modules of one `april run hello.april` whose imports cost most: (self us, cumulative us, name).
    -P: the installed april_lang, not the one of the folder the benchmark runs in."""
    env = environment(cache)
    argv = [sys.executable, "-P", "-X", "importtime", "-c", "from april_lang.cli import entry; entry()"]
    argv += ["run", "programs/hello.april"]
    if cold:
        shutil.rmtree(cache, ignore_errors=True)
    else:
        subprocess.run(argv, capture_output=True, cwd=ROOT, env=env)  # the entry of this very command
    rows = imports(argv, env)
    floor = {name for _, _, name in imports([sys.executable, "-X", "importtime", "-c", "pass"], env)}
    rows = [row for row in rows if row[2] not in floor]  # what `python -c pass` imports too: site's
    return sorted(rows, key=lambda row: -row[1])[:count]


def imports(argv: list[str], env: dict[str, str]) -> list[tuple[int, int, str]]:
    done = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT, env=env)
    rows = []
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        own, total, name = (part.strip() for part in line[len("import time:") :].split("|"))
        rows.append((int(own), int(total), name))
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--profile", action="store_true", help="also the costliest imports of hello")
    args = parser.parse_args()
    cache = tempfile.mkdtemp(prefix="april-bench-cache-")
    try:
        report(args, cache)
    finally:
        shutil.rmtree(cache, ignore_errors=True)
    return 0


def report(args: argparse.Namespace, cache: str) -> None:
    measured = measure(args.repeat, cache)
    medians = {name: wall for name, (wall, _) in measured.items()}
    floor, cpu_floor = measured["pass"]
    print(f"median of {args.repeat} runs each, interleaved; python {sys.version.split()[0]}")
    print("wall: elapsed time (the bar); CPU: the process's user + system time (less sensitive to load)")
    print(f"{'command':11} {'wall ms':>8} {'x pass':>8} {'CPU ms':>8} {'x pass':>8}")
    for name, (wall, cpu) in measured.items():
        print(f"{name:11} {wall * 1e3:8.1f} {wall / floor:8.2f} {cpu * 1e3:8.1f} {cpu / cpu_floor:8.2f}")
    if not os.path.isdir(cache) or not os.listdir(cache):
        print("note: no cache entry was written (an april without the program cache, or APRIL_NO_CACHE):")
        print("hello-warm compiled the program as hello-cold did")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average at the end: {load:.1f} on {os.cpu_count()} CPUs")
    for hello in ("hello-cold", "hello-warm"):
        worst = max(medians[hello], medians["repl"]) / floor
        verdict = "ok" if worst <= BAR else "over"
        print(f"{hello} and repl at most {worst:.2f}x python -c pass (bar {BAR:.0f}x): {verdict}")
    if editable_install():
        print("note: an editable install (pip install -e): the floor pays its finder's imports, so these")
        print("ratios are lower than a regular install's (pip install .); measure in one of those")
    if args.profile:
        for cold in (True, False):
            kind = "cold (no cache entry)" if cold else "warm (from the cache)"
            print(f"\nimports of `april run hello.april`, {kind} (python -X importtime), costliest first:")
            print(f"{'cumulative ms':>14} {'self ms':>8}  module")
            for own, total, name in import_profile(cache, cold):
                print(f"{total / 1e3:14.1f} {own / 1e3:8.1f}  {name.strip()}")


if __name__ == "__main__":
    sys.exit(main())
