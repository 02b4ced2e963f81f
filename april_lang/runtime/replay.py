"""`--replay HTML` (and the REPL's `:replay FILE`): a run replayed in the browser.

One self-contained HTML file: the page (replay_page/page.html and replay.js), three.js
(replay_page/three.min.js, built from the npm registry's package by build_three.sh) and the
run's data are all inside it, so it opens from disk with no network. The page draws the
cell's boxes and the arm from the backend's scene (sim.backend.Scene), moves the arm by the
trace's joint angles q1..q6 through the standard-DH rows, and shows the tool, the measured
force at the trace frame, the IR beams with their distances, the motion and its source line,
and the force and distance curves with a cursor at the replayed instant.

The 3-D view is decimated to at most DISPLAY_RATE frames per second of run; the curves keep
every row of the trace (the setpoints, constant over a motion, go as one segment each).
Numbers travel as base64 little-endian float32 columns (NaN where a cell is empty), about a
third of what JSON text of the same numbers takes; a column with no values is left out.
"""

from __future__ import annotations

import base64
import json
import math
import os
import re
from importlib import resources

import numpy as np

from april_lang.runtime.frames import trans
from april_lang.runtime.plot import DISTANCES, FORCES, Run, motion_spans, read_trace, safety_stops
from april_lang.runtime.trace import RunInfo
from april_lang.runtime.trace_line import source_line
from april_lang.runtime.values import IR_SENSORS

DISPLAY_RATE = 50.0  # 3-D frames per second of run, at most
PAGE = "replay_page"


def _floats(values: np.ndarray) -> str:
    """A column as base64 float32, little-endian."""
    return base64.b64encode(np.asarray(values, dtype="<f4").tobytes()).decode("ascii")


def display_rows(t: np.ndarray) -> np.ndarray:
    """The rows the 3-D view shows: the first of each 1/DISPLAY_RATE s, and the last."""
    if t.size == 0:
        return np.zeros(0, int)
    slot = np.floor((t - t[0]) * DISPLAY_RATE + 1e-6)  # 0.58 s is slot 29, not 28.99999
    keep = np.flatnonzero(np.diff(slot, prepend=-1.0) > 0)
    if keep[-1] != t.size - 1:
        keep = np.append(keep, t.size - 1)
    return keep


def _scene(info: RunInfo) -> dict:
    scene = info.scene
    if scene is None:
        return {"shapes": [], "dh": [], "ir": []}
    shapes = [
        {
            "name": s.name, "kind": s.kind, "size": list(s.size), "parent": s.parent,
            "pose": np.asarray(s.pose).reshape(-1).tolist(), "rgba": list(s.rgba), "obj": s.obj,
        }
        for s in scene.shapes
    ]  # fmt: skip
    # The arm and its IR sensors as the backend publishes them (arm_model(), ir_frames()), in the
    # trace's order of the sensors (IR_SENSORS: the d_RF ... d_LE columns)
    dh = [] if info.arm_dh is None else np.asarray(info.arm_dh).tolist()
    frames = info.ir_frames
    ir = [np.asarray(frames[name]).reshape(-1).tolist() for name in IR_SENSORS if name in frames]
    return {"shapes": shapes, "dh": dh, "ir": ir}


def _source_lines(program: str) -> list[str]:
    try:
        with open(program, encoding="utf-8") as f:
            return f.read().splitlines()
    except (OSError, UnicodeDecodeError):
        return []


def modules_of(rows: list[dict[str, str]]) -> list[str]:
    """The user modules' files the trace's `line` cells name (FILE:LINE), in order of appearance."""
    files = (source_line(row["line"])[0] for row in rows)
    return list(dict.fromkeys(file for file in files if file is not None))


def source_columns(cells: list[str], modules: list[str]) -> dict[str, list[int]]:
    """The frames' `line` cells as two columns: the line number, and its file (0: the program,
    k: modules[k - 1])."""
    parts = [source_line(cell) for cell in cells]
    index: dict[str | None, int] = {file: k for k, file in enumerate(modules, 1)}
    return {"line": [line for _, line in parts], "file": [index.get(file, 0) for file, _ in parts]}


def replay_data(rows: list[dict[str, str]], info: RunInfo) -> dict:
    """Everything the page shows, as one JSON-able dict."""
    run = Run.of(rows)
    q = np.column_stack([run_column(rows, f"q{i}") for i in range(1, 7)]) if rows else np.zeros((0, 6))
    shown = display_rows(run.t)
    force = np.column_stack([run.columns[n] for n in FORCES]) if rows else np.zeros((0, 3))
    rotations = np.array(
        [trans(0, 0, 0, *(float(rows[k][c]) for c in ("rx", "ry", "rz")))[:3, :3] for k in shown]
    )
    force_world = np.einsum("kij,kj->ki", rotations, force[shown]) if shown.size else np.zeros((0, 3))
    spans = motion_spans(rows)
    modules = modules_of(rows)
    motion_of_row = np.zeros(len(rows), int)
    for k, (_, first, last) in enumerate(spans):
        motion_of_row[first : last + 1] = k
    frames = {
        "t": _floats(run.t[shown]),
        "q": _floats(np.radians(q[shown]).reshape(-1)),
        "pos": _floats(np.column_stack([run.columns[c][shown] for c in ("x", "y", "z")]).reshape(-1)),
        "force": _floats(force_world.reshape(-1)),
        "ir": _floats(np.column_stack([run.columns[n][shown] for n in DISTANCES]).reshape(-1)),
        "motion": [int(m) for m in motion_of_row[shown]],
        **source_columns([rows[k]["line"] for k in shown], modules),
    }
    curves = {
        n: _floats(run.columns[n]) for n in (*FORCES, *DISTANCES) if not np.all(np.isnan(run.columns[n]))
    }
    return {
        "program": os.path.basename(info.program) if info.program else "REPL session",
        "period_ms": info.period_ms,
        "seed": info.seed,
        "source": _source_lines(info.program) if info.program else [],
        "modules": [{"name": name, "source": _source_lines(name)} for name in modules],
        "scene": _scene(info),
        "tool_tip": np.asarray(info.tool_tip).reshape(-1).tolist(),
        "rows": len(rows),
        "frames": frames,
        "curves": {"t": _floats(run.t), **curves},
        "motions": [{"name": n, "t0": float(run.t[a]), "t1": float(run.t[b])} for n, a, b in spans],
        "setpoints": setpoint_segments(run, spans),
        "stops": [{"t": float(run.t[k]), "message": m} for k, m in safety_stops(run)],
    }


def setpoint_segments(run: Run, spans: list[tuple[str, int, int]]) -> list[dict]:
    """The controlled setpoints, constant over a motion: one segment per motion and component."""
    segments = []
    for _, first, last in spans:
        for name in (*FORCES, *DISTANCES):
            value = run.setpoint(name)[first]
            if not math.isnan(value):
                segments.append(
                    {"name": name, "t0": float(run.t[first]), "t1": float(run.t[last]), "value": float(value)}
                )
    return segments


def run_column(rows: list[dict[str, str]], name: str) -> np.ndarray:
    return np.array([float(r[name]) if r.get(name, "") != "" else math.nan for r in rows])


def page(data: dict) -> str:
    """The HTML file: the template with three.js, the page's script and the data put in."""
    folder = resources.files("april_lang.runtime").joinpath(PAGE)
    template = folder.joinpath("page.html").read_text(encoding="utf-8")
    three = folder.joinpath("three.min.js").read_text(encoding="utf-8")
    script = folder.joinpath("replay.js").read_text(encoding="utf-8")
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")  # no early </script>
    parts = {"/*THREE*/": three, "/*REPLAY*/": script, "/*DATA*/": payload, "<!--TITLE-->": _title(data)}
    pieces = re.split("(" + "|".join(re.escape(mark) for mark in parts) + ")", template)
    return "".join(parts.get(piece, piece) for piece in pieces)  # each mark once, in one pass


def _title(data: dict) -> str:
    import html

    return html.escape(f"{data['program']}: period {data['period_ms']} ms, seed {data['seed']}")


def write_replay(trace_path: str, html_path: str, info: RunInfo | None = None) -> None:
    """Write the replay page of the trace at trace_path (OSError if html_path cannot be written)."""
    rows = read_trace(trace_path)
    text = page(replay_data(rows, info or RunInfo()))
    with open(html_path, "w", encoding="utf-8") as f:
        f.write(text)
