"""How the golden-file tests run an APRIL program: in-process through april_lang.driver.run_source
when it exists (fast: no interpreter start-up per program), else as a subprocess
`python -m april_lang run FILE`, exactly as a user would.

Set APRIL_TEST_SUBPROCESS=1 to force the subprocess path (end-to-end through the CLI; slower).
Every run gets its own source, stdin and output buffers: nothing mutable is shared between tests.
A run that takes longer than TIMEOUT_S fails as a timeout instead of hanging the suite (in-process
through SIGALRM, which the VM turns into an interrupt of the running program, like Ctrl-C).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
TIMEOUT_S = 120


class Timeout(AssertionError):
    pass


@dataclass
class Outcome:
    status: int
    stdout: str
    stderr: str


def _driver():
    if os.environ.get("APRIL_TEST_SUBPROCESS"):
        return None
    try:
        from april_lang import driver
    except ImportError:
        return None
    return driver if hasattr(driver, "run_source") else None


def run_april(path: Path, stdin: str = "", args: list[str] | None = None) -> Outcome:
    """Run one program file; args are extra `april run` options (they force the subprocess path)."""
    driver = _driver()
    if driver is not None and not args:
        source = path.read_text()
        with Deadline(TIMEOUT_S, path):
            result = driver.run_source(source, filename=str(path), stdin=stdin)
        return Outcome(result.status, result.stdout, result.stderr)
    return run_april_subprocess(path, stdin, args or [])


class Deadline:
    """Interrupt an in-process run after `seconds` (main thread only; elsewhere no limit)."""

    def __init__(self, seconds: float, path: Path):
        self.seconds, self.path, self.fired, self.armed = seconds, path, False, False

    def _fire(self, signum, frame) -> None:
        self.fired = True
        raise KeyboardInterrupt

    def __enter__(self) -> Deadline:
        try:
            self.previous = signal.signal(signal.SIGALRM, self._fire)
        except ValueError:  # not the main thread
            return self
        self.armed = True
        signal.setitimer(signal.ITIMER_REAL, self.seconds)
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        if self.armed:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self.previous)
        if self.fired:
            raise Timeout(f"{self.path.name}: no result after {self.seconds} s (endless loop?)")
        return False


def check_april(path: Path) -> Outcome:
    """`april check FILE`, in-process through the CLI's main (no stdin: check runs nothing)."""
    import io

    from april_lang import cli

    out, err = io.StringIO(), io.StringIO()
    status = cli.main(["check", str(path)], out=out, err=err, stdin=io.StringIO(""))
    return Outcome(status, out.getvalue(), err.getvalue())


def run_april_subprocess(path: Path, stdin: str = "", args: list[str] | None = None) -> Outcome:
    cmd = [sys.executable, "-m", "april_lang", "run", *(args or []), str(path)]
    try:
        proc = subprocess.run(cmd, input=stdin.encode(), capture_output=True, timeout=TIMEOUT_S, cwd=REPO)
    except subprocess.TimeoutExpired:
        raise Timeout(f"{path.name}: no result after {TIMEOUT_S} s (endless loop?)") from None
    stdout, stderr = proc.stdout.decode(errors="replace"), proc.stderr.decode(errors="replace")
    return Outcome(proc.returncode, stdout, stderr)


def read_optional(path: Path, default: str = "") -> str:
    return path.read_text() if path.exists() else default
