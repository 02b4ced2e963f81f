"""The trace's rows kept as numbers and written by a writer process of their own (trace_rows.py,
trace_writer.py): the text is that of each row made and formatted alone, the copy and flush go
on across the hand-over, a fault of the writer is an error of the trace, and every end of a run
(a Ctrl-C to its process group, the run killed) leaves the rows it wrote complete."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from april_lang.runtime import frames
from april_lang.runtime.trace import COLUMNS, HEADER, ROWS_PER_WRITE, Trace
from april_lang.runtime.trace_writer import FileWriter, WriterProcess
from april_lang.runtime.values import Force

SETPOINT_CELLS = ["0.000", "0.000", "5.000", "0.000", "0.000", "0.000"] + [""] * 6 + ["fz"]


def made_rows(trace: Trace, count: int, start: int = 0) -> list[str]:
    """Put count made rows in the trace; their lines as the contract's rows, formatted alone."""
    rng = np.random.default_rng(start)
    lines = []
    for k in range(start, start + count):
        t, pose, wrench, q = 0.001 * k, rng.normal(size=6) * 100, rng.normal(size=6), rng.normal(size=6) * 90
        trace.row(t, tuple(pose.tolist()), wrench, None, None, "CompMove", 41, "", q)
        cells = [f"{t:.4f}"] + [f"{v:.3f}" for v in pose] + [f"{v:.3f}" for v in wrench[:3]]
        cells += [f"{v:.4f}" for v in wrench[3:]] + [""] * 7 + ["CompMove", "41", ""]
        cells += [f"{v:.3f}" for v in q] + SETPOINT_CELLS + ["", ""]  # stop, note
        lines.append(",".join(cells))
    return lines


def force_trace(path: Path, hand_over_at: int) -> Trace:
    trace = Trace(str(path))
    trace.hand_over_at = hand_over_at
    trace.setpoint = Force((0.0, 0.0, 5.0, 0.0, 0.0, 0.0))
    trace.controlled = np.array([False, False, True, False, False, False])
    return trace


def lines_of(path: Path) -> list[str]:
    return path.read_text().splitlines()


def test_the_copy_and_flush_go_on_across_the_hand_over(tmp_path):
    """A copy started in this process goes on in the writer process (appended to), and a flush
    has every row so far in the file, in either process."""
    path, copy = tmp_path / "t.csv", tmp_path / "copy.csv"
    trace = force_trace(path, ROWS_PER_WRITE)
    expected = made_rows(trace, 10)
    trace.copy_to(str(copy))
    expected += made_rows(trace, ROWS_PER_WRITE + 20, start=10)
    trace.flush()
    assert isinstance(trace.writer, WriterProcess)
    assert lines_of(Path(trace.path))[1:] == expected  # flushed: all there while the run goes on
    expected += made_rows(trace, 3 * ROWS_PER_WRITE, start=len(expected))
    trace.stop_copy()
    expected += made_rows(trace, 5, start=len(expected))
    trace.close()
    assert lines_of(path) == [HEADER.strip()] + expected
    assert lines_of(copy) == [HEADER.strip()] + expected[10 : len(expected) - 5]


def test_a_trace_kept_in_this_process_writes_the_same(tmp_path):
    path = tmp_path / "t.csv"
    trace = Trace(str(path), writer_process=False)
    trace.setpoint = Force((0.0, 0.0, 5.0, 0.0, 0.0, 0.0))
    trace.controlled = np.array([False, False, True, False, False, False])
    expected = made_rows(trace, 4 * ROWS_PER_WRITE + 3)
    assert isinstance(trace.writer, FileWriter)
    trace.close()
    assert lines_of(path) == [",".join(COLUMNS)] + expected


@pytest.mark.parametrize("in_process", [True, False])
def test_a_batch_sent_again_after_a_ctrl_c_is_written_once(tmp_path, in_process):
    """A Ctrl-C's handler raises anywhere: here between a batch's sending and its rows' taking
    off, so that the next write sends them again; the writer writes each row once."""
    path = tmp_path / "t.csv"
    trace = force_trace(path, ROWS_PER_WRITE if not in_process else 10**9)
    expected = made_rows(trace, 2 * ROWS_PER_WRITE + 1)  # (the writer process has taken over)
    assert isinstance(trace.writer, FileWriter if in_process else WriterProcess)
    writer = trace.writer
    send = writer.rows

    def interrupted(first: int, batch: tuple) -> None:
        send(first, batch)
        raise KeyboardInterrupt

    writer.rows = interrupted  # type: ignore[method-assign]
    while True:  # rows until one fills the batch: its write is interrupted, the row not put in
        try:
            expected += made_rows(trace, 1, start=len(expected))
        except KeyboardInterrupt:
            break
    writer.rows = send  # type: ignore[method-assign]
    expected += made_rows(trace, 5, start=len(expected))  # that row again, the batch sent again
    trace.close()
    assert lines_of(path) == [HEADER.strip()] + expected


def test_the_writer_process_runs_this_april_lang_whatever_the_current_folder(tmp_path, monkeypatch):
    """Another april_lang in the current folder (a checkout) is not the writer's."""
    (tmp_path / "april_lang").mkdir()
    (tmp_path / "april_lang" / "__init__.py").write_text("raise ImportError('not this one')\n")
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "t.csv"
    trace = force_trace(path, 0)
    expected = made_rows(trace, 3 * ROWS_PER_WRITE)
    assert isinstance(trace.writer, WriterProcess)
    trace.close()
    assert lines_of(path) == [HEADER.strip()] + expected


class Faulty:
    """A maker the writer process cannot even unpickle (this test module is not its to import)."""

    key = -1

    def numbers(self, flange_m, raw, q):
        raise AssertionError("not called here")


def test_a_fault_of_the_writer_process_is_an_error_of_the_trace(tmp_path):
    path = tmp_path / "t.csv"
    trace = force_trace(path, 0)
    made_rows(trace, ROWS_PER_WRITE + 2)  # the first batch: then the writer process takes over
    assert isinstance(trace.writer, WriterProcess)
    for k in range(ROWS_PER_WRITE + 2):
        trace.period_row(0.001 * k, np.eye(4), np.zeros(6), np.zeros(6), None, None, "CompMove", 1, Faulty())
    with pytest.raises(OSError, match="cannot write the trace"):
        trace.close()
    assert not path.exists()  # the target untouched, no part file left
    assert os.listdir(tmp_path) == []


# ---------------------------------------------------------------- a CompMove's period rows


def test_a_compmoves_rows_are_those_of_each_row_made_alone(tmp_path):
    """The period rows kept as readings and made in the writer process: each line is what the
    readings give worked and formatted on their own, as a row made in the period gives."""
    from april_lang.runtime.robot import Robot
    from april_lang.runtime.values import Reached, Sensor
    from sim.simcell import SimCell

    cell = SimCell(seed=0)
    robot = Robot(cell, period_ms=1, trace_path=str(tmp_path / "t.csv"))
    try:
        assert robot.trace is not None
        robot.trace.hand_over_at = 2 * ROWS_PER_WRITE
        tip = robot.peg_tip()
        robot.tool(tip)
        robot.force_ref(tip)
        robot.speed(10.0)
        c = robot.obj("contour")

        def on_contour(y_mm: float, height_mm: float) -> np.ndarray:
            return frames.trans(*(c[:3, 3] + c[:3, :3] @ np.array([0.0, y_mm, height_mm])), 0.0, 180.0, 0.0)

        robot.move(on_contour(10.0, 3.0))
        seen: list = []
        keep = robot.trace.period_row

        def period_row(t, flange_m, raw, q, ir, us, motion, line, maker):
            seen.append(
                (t, flange_m.copy(), raw.copy(), q.copy(), robot.motion, robot.control.force_reader.bias)
            )
            keep(t, flange_m, raw, q, ir, us, motion, line, maker)

        robot.trace.period_row = period_row  # type: ignore[method-assign]
        robot.compmove(
            Sensor.ForceSensor, tip, on_contour(25.0, 0.0), Force((0, 0, 5.0, 0, 0, 0)), Reached(1)
        )
        assert isinstance(robot.trace.writer, WriterProcess)
        path = robot.trace.target
    finally:
        robot.close()
    assert len(seen) > 3 * ROWS_PER_WRITE
    rows = [r for r in csv.reader(open(path, newline="")) if r[COLUMNS.index("motion")] == "CompMove"]
    assert len(rows) == len(seen)
    for row, (t, flange_m, raw, q, motion, bias) in zip(rows, seen, strict=True):
        flange = flange_m.copy()
        flange[:3, 3] /= frames.MM
        wrench = motion.cms @ robot.control.force_reader.compensated(raw, flange_m)
        assert robot.control.force_reader.bias is bias
        pose = frames.decompose(flange @ motion.frame)
        cells = [f"{t:.4f}"] + [f"{v:.3f}" for v in pose] + [f"{v:.3f}" for v in wrench[:3]]
        cells += [f"{v:.4f}" for v in wrench[3:]] + [f"{v:.3f}" for v in np.degrees(q)]
        assert row[:13] + row[23:29] == cells


# ---------------------------------------------------------------- the ends of a run

LONG_DELAY = (
    "MODULE L;\nFROM InOut IMPORT WriteString, WriteLn;\nFROM Robot IMPORT Delay;\nBEGIN\n"
    '  Delay(0.1); WriteString("moving"); WriteLn;\n  Delay(3000.0)\nEND L.\n'
)


def start_run(tmp_path: Path) -> tuple[subprocess.Popen, Path]:
    """`april run` of a long Delay at 1 ms, in a process group of its own, once its writer
    process has taken the trace over."""
    path, trace = tmp_path / "l.april", tmp_path / "l.csv"
    path.write_text(LONG_DELAY)
    proc = subprocess.Popen(
        [sys.executable, "-m", "april_lang", "run", str(path), "--period", "1", "--trace", str(trace)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert proc.stdout is not None
    assert proc.stdout.readline() == "moving\n"
    deadline = time.monotonic() + 60
    while not writer_children(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert writer_children(proc.pid), "no writer process"
    time.sleep(0.3)  # rows for it to write
    return proc, trace


def writer_children(pid: int) -> list[int]:
    found = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            found += [int(c) for c in f.read().split()]
    return [c for c in found if "trace_writer" in Path(f"/proc/{c}/cmdline").read_text()]


def check_rows(lines: list[str]) -> list[dict[str, str]]:
    """Every line whole, a row every period (the stop's own row may repeat the last instant)."""
    rows = list(csv.DictReader(lines))
    assert all(len(r) == len(COLUMNS) and None not in r for r in rows)
    t = np.array([float(r["t"]) for r in rows])
    gaps = np.nonzero(np.abs(np.diff(t[:-1]) - 0.001) > 1.0e-4)[0]
    assert not gaps.size, [(rows[i]["t"], rows[i + 1]["t"], rows[i + 1]["motion"]) for i in gaps]
    return rows


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="needs Linux's /proc")
def test_a_ctrl_c_to_the_process_group_leaves_the_trace_complete(tmp_path):
    """Ctrl-C at a terminal signals the run's whole process group: the run stops as for Ctrl-C,
    and the writer process, in a session of its own, writes every row before it ends."""
    proc, trace = start_run(tmp_path)
    try:
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 3, err
    assert "runtime error: interrupted" in err
    rows = check_rows(trace.read_text().splitlines())
    assert len(rows) > 2 * ROWS_PER_WRITE
    assert rows[-1]["status"] == "Interrupted" and rows[-1]["motion"] == "Delay"


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="needs Linux's /proc")
def test_the_writer_process_ends_when_the_run_is_killed(tmp_path):
    """A run killed (no handler can run) leaves no writer process behind, and its rows whole in
    the trace: the writer process, on its input's end, writes what it was sent and puts the file
    in place (issue 24: the rows written were lost in a hidden part file)."""
    proc, trace = start_run(tmp_path)
    (writer,) = writer_children(proc.pid)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=60)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and _running(writer):
        time.sleep(0.1)
    assert not _running(writer)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".part")]
    text = trace.read_text()
    assert text.endswith("\n")
    assert len(check_rows(text.splitlines())) >= ROWS_PER_WRITE


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False
