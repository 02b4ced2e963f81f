"""How the golden-file tests run an APRIL program: in-process through april_lang.driver.run_source
when it exists (fast: no interpreter start-up per program), else as a subprocess
`python -m april_lang run FILE`, exactly as a user would.

Set APRIL_TEST_SUBPROCESS=1 to force the subprocess path (end-to-end through the CLI; slower).
Every run gets its own source, stdin and output buffers: nothing mutable is shared between tests.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
TIMEOUT_S = 120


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
        result = driver.run_source(source, filename=str(path), stdin=stdin)
        return Outcome(result.status, result.stdout, result.stderr)
    return run_april_subprocess(path, stdin, args or [])


def run_april_subprocess(path: Path, stdin: str = "", args: list[str] | None = None) -> Outcome:
    cmd = [sys.executable, "-m", "april_lang", "run", *(args or []), str(path)]
    proc = subprocess.run(cmd, input=stdin.encode(), capture_output=True, timeout=TIMEOUT_S, cwd=REPO)
    stdout, stderr = proc.stdout.decode(errors="replace"), proc.stderr.decode(errors="replace")
    return Outcome(proc.returncode, stdout, stderr)


def read_optional(path: Path, default: str = "") -> str:
    return path.read_text() if path.exists() else default
