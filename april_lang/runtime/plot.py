"""`--plot PNG`: the trace drawn as pose and force against time (matplotlib, headless)."""

from __future__ import annotations

import csv

from april_lang.runtime.errors import RuntimeFault


def _column(rows: list[dict[str, str]], name: str) -> list[float]:
    return [float(r[name]) if r[name] != "" else float("nan") for r in rows]


def plot_trace(trace_path: str, png_path: str) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise RuntimeFault("--plot needs matplotlib (pip install 'april-lang[plot]')") from None
    with open(trace_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    t = _column(rows, "t")
    fig, (ax_pos, ax_force, ax_dist) = plt.subplots(3, 1, sharex=True, figsize=(9, 8))
    for name in ("x", "y", "z"):
        ax_pos.plot(t, _column(rows, name), label=f"{name} (mm)")
    ax_pos.legend(loc="upper right")
    ax_pos.set_title("compliance frame (else tool) in the world")
    for name in ("fx", "fy", "fz"):
        ax_force.plot(t, _column(rows, name), label=f"{name} (N)")
    ax_force.legend(loc="upper right")
    for name in ("d_RF", "d_LF"):
        ax_dist.plot(t, _column(rows, name), label=f"{name} (mm)")
    ax_dist.legend(loc="upper right")
    ax_dist.set_xlabel("t (s)")
    # shade each motion
    start, current = 0, rows[0]["motion"]
    for i, r in enumerate(rows + [{"motion": ""}]):
        if r["motion"] != current:
            ax_pos.axvspan(t[start], t[i - 1], alpha=0.06 if current != "CompMove" else 0.15, color="gray")
            ax_pos.text(t[start], ax_pos.get_ylim()[1], current, fontsize=7, va="top")
            start, current = i, r["motion"]
    fig.tight_layout()
    fig.savefig(png_path, dpi=90)
    plt.close(fig)
