"""`april run --gui` with a real display: pybullet's window on a virtual X server (Xvfb).

Skipped where xvfb-run is not installed (.ci/run installs it when it can)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

PROGRAM = """MODULE Gui;
FROM InOut IMPORT WriteString, WriteLn;
FROM Frames IMPORT WriteFrame;
FROM Robot IMPORT MoveJ, Delay, Here;
BEGIN
  WriteString("before"); WriteLn;
  MoveJ(10.0, 80.0, -80.0, 0.0, 10.0, 0.0); Delay(0.2);
  WriteFrame(Here()); WriteLn
END Gui.
"""


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run is not installed")
def test_gui_window_runs_the_program_and_keeps_its_output_clean(tmp_path):
    prog = tmp_path / "gui.april"
    prog.write_text(PROGRAM)
    args = [sys.executable, "-m", "april_lang", "run", str(prog)]
    headless = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, timeout=120)
    snapshot = tmp_path / "gui.png"
    gui = subprocess.run(
        ["xvfb-run", "-a", *args, "--gui", "--snapshot", str(snapshot)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=180,
    )
    assert gui.returncode == 0, gui.stderr
    # pybullet's GUI chatter never reaches the program's output: the same bytes as headless.
    assert gui.stdout == headless.stdout
    assert gui.stdout.startswith("before\n") and len(gui.stdout.splitlines()) == 2
    assert snapshot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
