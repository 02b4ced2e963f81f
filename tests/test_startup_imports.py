"""What the start of a command imports (bench/startup.py times it; these hold the facts it rests
on, not timings): a run of a cached program no front end, `april check` of a robot program no
numpy, `april repl` before its first input no front end; and the robot library's literals, which
stand in for the runtime's values so that a compile need not import them, are the runtime's."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FRONT_END = ("april_lang.parser", "april_lang.checker", "april_lang.compiler", "april_lang.vm.translator")
HEAVY = ("numpy", "argparse", "re", "threading", "collections", "april_lang.ast")


def floor() -> set[str]:
    """What the interpreter imports before any command (site; an editable install's finder: re ...)."""
    done = subprocess.run(
        [sys.executable, "-c", "import sys; print(*sys.modules)"], capture_output=True, text=True
    )
    return set(done.stdout.split())


def imported_by(argv: list[str], stdin: str = "", env: dict[str, str] | None = None) -> set[str]:
    """The modules of a command's process when it ends (after its main returned), less the floor's."""
    script = (
        "import sys\nfrom april_lang.cli import main\nstatus = main(sys.argv[1:])\n"
        "sys.stdout.flush()\nprint('\\nMODULES', status, ' '.join(sorted(sys.modules)))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script, *argv], input=stdin, capture_output=True, text=True, cwd=ROOT,
        env={**os.environ, **(env or {})}, timeout=120,
    )  # fmt: skip
    last = done.stdout.splitlines()[-1].split()
    assert last[:2] == ["MODULES", "0"], done.stderr
    return set(last[2:]) - floor()


def test_a_cached_run_of_a_plain_program_imports_neither_front_end_nor_re_nor_threading(
    tmp_path: Path,
) -> None:
    env = {"APRIL_CACHE_DIR": str(tmp_path)}
    cold = imported_by(["run", "programs/hello.april"], env=env)
    assert set(FRONT_END) <= cold and "numpy" not in cold and "argparse" not in cold
    warm = imported_by(["run", "programs/hello.april"], env=env)
    assert warm & {*FRONT_END, *HEAVY} == set()


def test_check_of_a_robot_program_imports_no_numpy() -> None:
    modules = imported_by(["check", "programs/table1a.april"])
    assert "april_lang.checker" in modules and "april_lang.stdlib.robot" in modules
    assert "numpy" not in modules and "april_lang.runtime.values" not in modules


def test_the_repl_before_its_first_input_imports_no_front_end() -> None:
    assert imported_by(["repl"], stdin=":quit\n") & {*FRONT_END, *HEAVY} == set()
    assert set(FRONT_END) <= imported_by(["repl"], stdin="FROM InOut IMPORT WriteString;\n:quit\n")


def test_the_robot_library_literals_are_the_runtime_values() -> None:
    from april_lang.runtime import values as V
    from april_lang.stdlib import robot, sensors

    assert (robot.FORCE_SENSOR, robot.PROX_SENSOR) == (int(V.Sensor.ForceSensor), int(V.Sensor.ProxSensor))
    assert math.isnan(robot.UND) and math.isnan(V.UND)
    assert sensors.NO_ECHO == V.NO_ECHO


def test_a_run_at_a_terminal_that_moves_no_arm_starts_no_status_line(tmp_path: Path) -> None:
    """The live status line (status_line.py) starts with the run's robot: hello at a terminal starts
    no thread and imports no threading (standard error, here, a stream that says it is a terminal)."""
    script = (
        "import io, sys\nfrom april_lang.cli import main\n"
        "class Terminal(io.StringIO):\n    def isatty(self): return True\n"
        "status = main(['run', 'programs/hello.april'], io.StringIO(), Terminal(), io.StringIO())\n"
        "print(status, 'threading' in sys.modules)\n"
    )
    env = {**os.environ, "APRIL_CACHE_DIR": str(tmp_path), "TERM": "xterm"}
    env.pop("APRIL_NO_STATUS", None)
    runs = [
        subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, env=env)
        for _ in range(2)
    ]
    baseline = "threading" in floor()
    assert [r.stdout for r in runs] == [f"0 {baseline}\n"] * 2, runs[0].stderr
