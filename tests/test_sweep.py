"""`april sweep` (april_lang/sweep.py) and the Params library module: the product of variations, a
row per run, a swept value reaching the program through Param, the same rows with -j 1 and -j 2,
and Table 1(a) locally and on a local Ray cluster (skipped when ray is not installed)."""

from __future__ import annotations

import csv
import importlib.util
import io
import subprocess
import sys
from pathlib import Path

import pytest

from april_lang import cli, sweep

PROGRAMS = Path(__file__).resolve().parents[1] / "programs"
# A plain program (no simulator): it prints its parameters and fails with a runtime error when
# k is above 2, so that the exit status varies with the swept value.
KNOB = """MODULE Knob;
FROM InOut IMPORT WriteString, WriteLn;
FROM RealInOut IMPORT WriteReal;
FROM Params IMPORT Param, IsSet;
VAR a: ARRAY [0..1] OF INTEGER; k: REAL;
BEGIN
  k := Param("k", 1.0);
  WriteReal(k, 1); WriteLn;
  IF IsSet("gain") THEN WriteString("gain given") ELSE WriteString("no gain") END; WriteLn;
  a[TRUNC(k)] := 1
END Knob.
"""


def april(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(list(argv), out, err, io.StringIO(""))
    return status, out.getvalue(), err.getvalue()


def rows_of(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def untimed(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    return [{k: v for k, v in r.items() if k not in sweep.TIMING_COLUMNS} for r in rows]


@pytest.fixture
def knob(tmp_path) -> Path:
    path = tmp_path / "knob.april"
    path.write_text(KNOB)
    return path


def test_param_reads_set_values_and_defaults(knob):
    assert april("run", str(knob)) == (0, "1.000000\nno gain\n", "")
    status, out, _ = april("run", str(knob), "--set", "k=0.5", "--set", "gain=3")
    assert (status, out) == (0, "0.500000\ngain given\n")
    assert april("run", str(knob), "--set", "k=big")[0] == 2
    assert april("run", str(knob), "--set", "=1")[0] == 2


def test_a_row_per_variation_in_product_order(knob):
    status, out, err = april("sweep", str(knob), "--seed", "1-2", "--set", "k=0.5,2.5,1", "-j", "1")
    assert status == 0, err
    rows = rows_of(out)
    assert [(r["period"], r["seed"], r["k"]) for r in rows] == [
        ("28", s, k) for s in ("1", "2") for k in ("0.5", "2.5", "1")
    ]
    assert [r["exit_status"] for r in rows] == ["0", "3", "0"] * 2
    assert rows[1]["error"].startswith("knob.april:10:") and "runtime error: array index" in rows[1]["error"]
    assert list(rows[0])[:5] == ["period", "seed", "k", "exit_status", "error"]
    assert list(rows[0])[-1] == "wall_s"
    assert "\r" not in err  # no progress bar off a terminal


def test_max_instructions_bounds_each_run(tmp_path):
    path = tmp_path / "spin.april"
    path.write_text(
        "MODULE Spin;\nFROM Params IMPORT Param;\nVAR i, n: INTEGER;\n"
        "BEGIN\n  n := TRUNC(Param('n', 1.0));\n  i := 0;\n  WHILE i < n DO INC(i) END\nEND Spin.\n"
    )
    status, out, err = april(
        "sweep", str(path), "--set", "n=10,1000000", "--max-instructions", "5000", "-j", "1"
    )
    assert status == 0, err
    rows = rows_of(out)
    assert [r["exit_status"] for r in rows] == ["0", "3"]
    assert rows[1]["error"].startswith("spin.april:7:")
    assert "the run reached the --max-instructions limit of 5000 instructions" in rows[1]["error"]


def test_jobs_2_gives_the_rows_of_jobs_1(knob, tmp_path):
    one = april("sweep", str(knob), "--set", "k=0,1,2,3", "-j", "1")
    two = april("sweep", str(knob), "--set", "k=0,1,2,3", "-j", "2", "-o", str(tmp_path / "two.csv"))
    assert one[0] == two[0] == 0
    assert untimed(rows_of(one[1])) == untimed(rows_of((tmp_path / "two.csv").read_text()))


def test_plot_writes_a_png(knob, tmp_path):
    png = tmp_path / "sweep.png"
    status, _, err = april(
        "sweep", str(knob), "--set", "k=0,1,2,3", "--seed", "1,2", "-j", "1", "--plot", str(png)
    )
    assert status == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--period", "4-1"], "--period"),
        (["--seed", "x"], "--seed"),
        (["--set", "k"], "--set"),
        (["--set", "k=1,two"], "'two' is not a number"),
        (["-j", "0"], "positive"),
        (["--max-instructions", "0"], "--max-instructions must be a positive number"),
    ],
)
def test_usage_errors(knob, argv, words):
    status, _, err = april("sweep", str(knob), *argv)
    assert status == 2 and words in err


def test_parse_lists():
    assert sweep.parse_ints("1,4,28", "--period") == ["1", "4", "28"]
    assert sweep.parse_ints("1-3,7", "--seed") == ["1", "2", "3", "7"]
    assert sweep.parse_set("k33=2,4.5") == ("k33", ["2", "4.5"])


def test_progress_bar_on_a_terminal_only():
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    shown, hidden = Terminal(), io.StringIO()
    for stream in (shown, hidden):
        bar = sweep.Progress(stream, 2)
        bar.step()
        bar.step()
    assert "\r[" in shown.getvalue() and "2/2 runs" in shown.getvalue()
    assert hidden.getvalue() == ""


def test_cell_files_travel_with_the_run(knob, tmp_path):
    """--cell FILE is passed on to `april run --cell` (a file of the run's own folder)."""
    cell = tmp_path / "lab.json"
    cell.write_text("{}\n")
    (job,) = sweep.plan(knob, cells=[str(cell)])
    assert job.variation["cell"] == str(cell)
    assert job.files["cell1/lab.json"] == "{}\n"
    assert job.args[job.args.index("--cell") + 1] == "cell1/lab.json"


TABLE1A = ["--period", "1,4,28", "--seed", "1-3", "--max-steps", "800"]


@pytest.mark.skipif(
    importlib.util.find_spec("ray") is None, reason="ray is not installed (april-lang[cluster])"
)
def test_table1a_locally_and_on_ray_gives_the_same_rows(tmp_path):
    program = str(PROGRAMS / "table1a.april")
    status, out, err = april("sweep", program, *TABLE1A, "-j", "2")
    assert status == 0, err
    local = rows_of(out)
    assert len(local) == 9 and {r["period"] for r in local} == {"1", "4", "28"}
    compmove = [r for r in local if r["period"] == "28"]
    assert all(r["cm1_line"] == "41" and float(r["cm1_fz_peak"]) > 4.0 for r in compmove)
    csv_path = tmp_path / "ray.csv"
    cmd = [sys.executable, "-m", "april_lang", "sweep", program, *TABLE1A, "-j", "2", "--ray", "local"]
    done = subprocess.run([*cmd, "-o", str(csv_path)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert untimed(rows_of(csv_path.read_text())) == untimed(local)


def test_a_sweep_over_a_cell_file_runs_in_that_cell(tmp_path):
    cell = str(PROGRAMS / "follow_surfaces.toml")
    program = str(PROGRAMS / "follow_surfaces.april")
    status, out, err = april("sweep", program, "--cell", cell, "--max-steps", "30", "-j", "1")
    assert status == 0, err
    (row,) = rows_of(out)
    assert row["cell"] == cell and row["exit_status"] == "3" and "--max-steps" in row["error"]
    bad = tmp_path / "bad.toml"
    bad.write_text("[table\n")
    status, _, err = april("sweep", program, "--cell", str(bad))
    assert status == 2 and "bad.toml:1:" in err
