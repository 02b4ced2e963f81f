"""Figures of a run, read from its trace CSV (docs/contract.md): what `april sweep` writes one row of per run
and what a golden test's NAME.checks file bounds.

    sim_time                  the simulated time of the last period, s
    status                    the Status of the last motion that ended (empty when none did)
    cmK_line                  the source line of the K-th CompMove of the run (K from 1): a number
                              in the program, FILE:LINE (text) in a user module
    cmK_status                why it ended (EndReached, ContactLost, ...)
    cmK_end_reached           1 when its end condition ended it (any End... status), else 0
    cmK_time                  how long it ran, s
    cmK_AXIS_rms, cmK_AXIS_peak
                              RMS and peak |measured - setpoint| over the motion's periods, for
                              every axis whose setpoint is not Und: AXIS is fx..mz for a force
                              motion, d_RF..d_LE for a proximity motion (periods where the sensor
                              reads NoEcho take no part)
    cmK_contact_losses        force motions: how often contact was lost after it was made, with the
                              runtime's thresholds (made at half the setpoint on a non-zero setpoint
                              axis, lost when every such axis is below a fifth of it or 0.5 N),
                              however short the loss (ContactLost needs 0.5 s of it)

Rows are grouped into motions by the trace's `status` cell, which is set on the period a motion
ended in (and on the periods after a safety stop that hold the arm, which stay with the motion).
Values are floats, ints or strings; `format_value` writes them the same way everywhere.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

from april_lang.runtime.contact_thresholds import CONTACT_GONE, CONTACT_GONE_MIN, CONTACT_MADE
from april_lang.runtime.trace_line import source_line

FORCE_AXES = ("fx", "fy", "fz", "mx", "my", "mz")
IR_AXES = ("d_RF", "d_LF", "d_RC", "d_LC", "d_RE", "d_LE")

Value = float | int | str


@dataclass
class Motion:
    """The trace rows of one CompMove."""

    line: str
    rows: list[dict[str, str]] = field(default_factory=list)
    status: str = ""


def read_trace(path: str | Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="ascii") as f:
        return list(csv.DictReader(f))


def compmoves(rows: list[dict[str, str]]) -> list[Motion]:
    """The CompMoves of a trace, in order."""
    motions: list[Motion] = []
    current: Motion | None = None
    for row in rows:
        if row["motion"] != "CompMove":
            current = None
            continue
        last = motions[-1] if motions else None
        if (
            current is None
            and last
            and last.status
            and (row["line"], row["status"]) == (last.line, last.status)
        ):
            last.rows.append(row)  # the periods after a stop, the arm held, bear the stop's status
            continue
        if current is None or current.line != row["line"]:
            current = Motion(row["line"])
            motions.append(current)
        current.rows.append(row)
        if row["status"]:
            current.status = row["status"]
            current = None
    return motions


def trace_figures(rows: list[dict[str, str]]) -> dict[str, Value]:
    figures: dict[str, Value] = {
        "sim_time": float(rows[-1]["t"]) if rows else 0.0,
        "status": next((r["status"] for r in reversed(rows) if r["status"]), ""),
    }
    for k, motion in enumerate(compmoves(rows), start=1):
        figures.update({f"cm{k}_{name}": v for name, v in motion_figures(motion).items()})
    return figures


def motion_figures(motion: Motion) -> dict[str, Value]:
    rows = motion.rows
    file, line = source_line(motion.line)
    figures: dict[str, Value] = {
        "line": line if file is None else motion.line,
        "status": motion.status,
        "end_reached": int(motion.status.startswith("End")),
        "time": float(rows[-1]["t"]) - float(rows[0]["t"]),
    }
    force = any(rows[0][f"{a}_d"] for a in FORCE_AXES)
    for axis in FORCE_AXES if force else IR_AXES:
        errors = [float(r[axis]) - float(r[f"{axis}_d"]) for r in rows if r[axis] and r[f"{axis}_d"]]
        if rows[0][f"{axis}_d"]:
            figures[f"{axis}_rms"] = math.sqrt(sum(e * e for e in errors) / len(errors)) if errors else 0.0
            figures[f"{axis}_peak"] = max((abs(e) for e in errors), default=0.0)
    if force:
        figures["contact_losses"] = contact_losses(rows)
    return figures


def contact_losses(rows: list[dict[str, str]]) -> int:
    """How often the contact force went from made to gone (the runtime's thresholds, no delay)."""
    setpoints = [(a, abs(float(rows[0][f"{a}_d"]))) for a in FORCE_AXES if rows[0][f"{a}_d"]]
    axes = [(a, CONTACT_MADE * s, max(CONTACT_GONE * s, CONTACT_GONE_MIN)) for a, s in setpoints if s > 0]
    if not axes:
        return 0
    losses, in_contact = 0, False
    for row in rows:
        f = {a: abs(float(row[a])) for a, _, _ in axes}
        if not in_contact and any(f[a] >= need for a, need, _ in axes):
            in_contact = True
        elif in_contact and all(f[a] < low for a, _, low in axes):
            in_contact = False
            losses += 1
    return losses


def format_value(v: Value) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)
