"""`april run --plot/--snapshot/--trace/--gui` from the command line, and the plot itself."""

from __future__ import annotations

import csv
import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest

from april_lang.runtime import plot
from april_lang.runtime.errors import RuntimeFault
from april_lang.runtime.trace import COLUMNS

ROOT = Path(__file__).resolve().parent.parent
PROGRAM = ROOT / "programs/guarded_approach.april"  # a Move, then a guarded CompMove onto the contour
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def april(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "april_lang", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=300,
    )


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from a PNG's IHDR chunk, after checking the signature."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    length, kind = struct.unpack(">I4s", data[8:16])
    assert (length, kind) == (13, b"IHDR")
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("run")
    files = {"trace": out / "t.csv", "plot": out / "p.png", "snapshot": out / "s.png"}
    result = april(
        "run", str(PROGRAM), "--trace", str(files["trace"]), "--plot", str(files["plot"]),
        "--snapshot", str(files["snapshot"]),
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    return files


def test_plot_is_a_png_of_the_figure_size(run: dict[str, Path]) -> None:
    assert png_size(run["plot"]) == (12 * 90, 8 * 90)  # figsize (12, 8) inches at 90 dpi
    assert run["plot"].stat().st_size > 30_000  # four panels of curves, not a blank image


def test_snapshot_is_a_png_of_the_cell(run: dict[str, Path]) -> None:
    width, height = png_size(run["snapshot"])
    assert (width, height) == (800, 600)
    assert run["snapshot"].stat().st_size > 10_000


def test_trace_has_the_spec_columns_and_the_setpoints(run: dict[str, Path]) -> None:
    with open(run["trace"], newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0].keys()) == list(COLUMNS)
    compmove = [r for r in rows if r["motion"] == "CompMove"]
    others = [r for r in rows if r["motion"] != "CompMove"]
    assert compmove and others
    assert {(r["fx_d"], r["fz_d"], r["mz_d"]) for r in compmove} == {("0.000", "5.000", "0.000")}
    assert {r["d_RF_d"] for r in compmove} == {""}  # a force motion: no distance setpoint
    assert {r["fz_d"] for r in others} == {""}


def test_the_plot_of_an_empty_trace_says_so(tmp_path: Path) -> None:
    trace = tmp_path / "empty.csv"
    trace.write_text(",".join(COLUMNS) + "\n")
    plot.plot_trace(str(trace), str(tmp_path / "e.png"))
    assert png_size(tmp_path / "e.png") == (12 * 90, 8 * 90)


def test_the_motion_spans_cover_the_trace(run: dict[str, Path]) -> None:
    rows = plot.read_trace(str(run["trace"]))
    spans = plot.motion_spans(rows)
    assert [name for name, _, _ in spans] == ["Move", "CompMove"]
    assert spans[0][1] == 0 and spans[-1][2] == len(rows) - 1


def test_without_matplotlib_a_message_says_how_to_get_it(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now raises ImportError
    with pytest.raises(RuntimeFault, match=r"needs matplotlib.*pip install 'april-lang\[plot\]'"):
        plot.plot_trace(str(tmp_path / "none.csv"), str(tmp_path / "none.png"))


def test_gui_without_a_display_is_a_clear_error() -> None:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    result = april("run", str(PROGRAM), "--gui", env=env)
    assert result.returncode != 0
    assert "needs a display" in result.stderr and "DISPLAY" in result.stderr
    assert "Traceback" not in result.stderr
