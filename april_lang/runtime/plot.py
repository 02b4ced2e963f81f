"""`--plot PNG` (and the REPL's `:plot PNG`): a trace CSV drawn as one figure.

Four panels, units on every axis:
- forces fx, fy, fz (N) against time, each with its CompMove setpoint (dashed);
- torques mx, my, mz (N·m) against time, with theirs;
- the six IR distances (mm) against time, with theirs;
- the path in the plane of the motion: the two world axes along which the compliant
  motions (else all motions) travelled furthest, at equal scales, with strokes along the
  tool's axis that show how it turned (as the paper's Fig. 4 draws the peg).
The time panels shade each motion and name it. matplotlib is the optional extra
`april-lang[plot]`; without it the plot is refused with a message saying so.
"""

from __future__ import annotations

import csv
import math

import numpy as np

from april_lang.runtime.errors import RuntimeFault
from april_lang.runtime.values import IR_SENSORS

MISSING = (
    "drawing a plot needs matplotlib, which is not installed: pip install 'april-lang[plot]' "
    "(or pip install matplotlib)"
)
COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def _column(rows: list[dict[str, str]], name: str) -> np.ndarray:
    return np.array([float(r[name]) if r.get(name, "") != "" else math.nan for r in rows])


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise RuntimeFault(MISSING) from None
    return plt


def read_trace(trace_path: str) -> list[dict[str, str]]:
    with open(trace_path, newline="", encoding="ascii") as f:
        return list(csv.DictReader(f))


def plot_trace(trace_path: str, png_path: str) -> None:
    """Draw the trace at trace_path into png_path (an empty trace gives a figure saying so)."""
    plt = _pyplot()
    rows = read_trace(trace_path)
    fig = plt.figure(figsize=(12, 8))
    if not rows:
        fig.text(0.5, 0.5, "no motion ran: nothing to plot", ha="center", va="center", fontsize=14)
    else:
        draw(fig, rows)
    fig.savefig(png_path, dpi=90)
    plt.close(fig)


def draw(fig, rows: list[dict[str, str]]) -> None:
    t = _column(rows, "t")
    grid = fig.add_gridspec(2, 2)
    ax_f = fig.add_subplot(grid[0, 0])
    ax_m = fig.add_subplot(grid[0, 1], sharex=ax_f)
    ax_d = fig.add_subplot(grid[1, 0], sharex=ax_f)
    ax_path = fig.add_subplot(grid[1, 1])
    against_setpoints(ax_f, t, rows, ("fx", "fy", "fz"), "force (N)")
    against_setpoints(ax_m, t, rows, ("mx", "my", "mz"), "torque (N·m)")
    against_setpoints(ax_d, t, rows, tuple(f"d_{s}" for s in IR_SENSORS), "IR distance (mm)")
    ax_f.set_title("forces: measured (solid), setpoint (dashed)")
    ax_m.set_title("torques: measured (solid), setpoint (dashed)")
    ax_d.set_title("IR distances: measured (solid), setpoint (dashed)")
    for ax in (ax_f, ax_m, ax_d):
        ax.set_xlabel("t (s)")
    for ax in (ax_f, ax_m, ax_d):
        shade_motions(ax, t, rows)
    path_in_plane(ax_path, rows)
    fig.tight_layout()


def against_setpoints(
    ax, t: np.ndarray, rows: list[dict[str, str]], names: tuple[str, ...], unit: str
) -> None:
    drawn = False
    for name, colour in zip(names, COLOURS, strict=False):
        measured = _column(rows, name)
        wanted = _column(rows, name + "_d")
        if not np.all(np.isnan(measured)):
            ax.plot(t, measured, color=colour, lw=1.0, label=name)
            drawn = True
        if not np.all(np.isnan(wanted)):
            ax.plot(t, wanted, color=colour, lw=1.2, ls="--", label=f"{name} setpoint")
            drawn = True
    ax.set_ylabel(unit)
    ax.grid(True, alpha=0.3)
    if drawn:
        ax.legend(loc="best", fontsize=7, ncol=2)
    else:
        note = "not sampled (no proximity motion)"
        ax.text(0.5, 0.5, note, transform=ax.transAxes, ha="center", color="gray")


def motion_spans(rows: list[dict[str, str]]) -> list[tuple[str, int, int]]:
    """(motion, first row, last row) of each stretch of rows of one motion."""
    spans: list[tuple[str, int, int]] = []
    start = 0
    for i in range(1, len(rows) + 1):
        if i == len(rows) or rows[i]["motion"] != rows[start]["motion"] or rows[i - 1]["status"]:
            spans.append((rows[start]["motion"], start, i - 1))
            start = i
    return spans


def shade_motions(ax, t: np.ndarray, rows: list[dict[str, str]]) -> None:
    """Shade each motion; name it inside the panel when there is room for the name."""
    total = max(float(t[-1] - t[0]), 1e-9)
    for k, (name, first, last) in enumerate(motion_spans(rows)):
        alpha = 0.14 if name == "CompMove" else 0.05
        ax.axvspan(t[first], t[last], color="gray" if k % 2 else "steelblue", alpha=alpha, lw=0)
        if (t[last] - t[first]) / total > 0.012 * len(name):
            ax.annotate(
                name, (t[first], 0.01), xycoords=("data", "axes fraction"), fontsize=6, color="dimgray"
            )


def path_in_plane(ax, rows: list[dict[str, str]]) -> None:
    """The path of the trace frame in the plane of the two axes it travelled furthest along,
    at equal scales, so that the tool-axis strokes show true angles."""
    xyz = np.column_stack([_column(rows, a) for a in ("x", "y", "z")])
    compliant = np.array([r["motion"] == "CompMove" for r in rows])
    mask = compliant if compliant.any() else np.ones(len(rows), bool)
    focus = xyz[mask]
    spread = focus.max(axis=0) - focus.min(axis=0)
    i, j = sorted(np.argsort(spread)[-2:])
    names = ("x", "y", "z")
    # The other motions only where they come near the compliant ones (the approach from READY
    # would otherwise squeeze the interesting part into a corner).
    margin = max(20.0, 0.15 * float(max(spread[i], spread[j])))
    low, high = focus.min(axis=0) - margin, focus.max(axis=0) + margin
    near = np.all((xyz >= low) & (xyz <= high), axis=1)
    others = np.where((near & ~mask)[:, None], xyz, math.nan)
    ax.plot(others[:, i], others[:, j], color="darkgray", lw=1.0, label="other motions")
    chosen = np.where(mask[:, None], xyz, math.nan)
    ax.plot(
        chosen[:, i], chosen[:, j], color="tab:blue", lw=1.6, label="CompMove" if compliant.any() else "path"
    )
    peg_axes(ax, rows, mask, (i, j), spread)
    first, last = np.flatnonzero(mask)[[0, -1]]
    ax.plot(*xyz[first, [i, j]], "o", color="tab:green", label="start")
    ax.plot(*xyz[last, [i, j]], "s", color="tab:red", label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"world {names[i]} (mm)")
    ax.set_ylabel(f"world {names[j]} (mm)")
    ax.set_title("path of the compliance frame (else the tool)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=7)


def peg_axes(ax, rows: list[dict[str, str]], mask: np.ndarray, plane: tuple[int, int], spread) -> None:
    """Short strokes along the frame's -Z (for the peg: from its tip toward the flange) at
    about 25 points of the path, so that the plot shows how the tool turned, as the
    paper's Fig. 4 draws the peg."""
    from april_lang.runtime.frames import trans

    picked = np.flatnonzero(mask)
    if picked.size == 0:
        return
    length = 0.08 * float(max(spread[plane[0]], spread[plane[1]], 40.0))
    for n, k in enumerate(picked[:: max(1, picked.size // 25)]):
        r = rows[k]
        f = trans(*(float(r[c]) for c in ("x", "y", "z", "rx", "ry", "rz")))
        tip, back = f[:3, 3], f[:3, 3] - length * f[:3, 2]
        ax.plot(
            [tip[plane[0]], back[plane[0]]],
            [tip[plane[1]], back[plane[1]]],
            color="tab:orange",
            lw=1.0,
            label="tool axis (-Z)" if n == 0 else None,
        )
