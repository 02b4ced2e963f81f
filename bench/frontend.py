"""Front-end benchmark: parse time (comment pre-pass + LALR + error recovery) against input
size, for valid and pathological inputs, in the same run: the time per megabyte should not grow
with the size (a linear front end).

    .venv/bin/python bench/frontend.py [--sizes 0.25,0.5,1,2] [--repeat 3]

Inputs, each made to the size asked (MB of source text):
  program   a valid module: a procedure of assignments and IFs, repeated
  nul       NUL bytes only
  strings   one line of adjacent string literals: x := "a""a""a"...
  quotes    lines each opening a string it never closes
  random    random characters (bytes 0..255 as text), seeded
Prints seconds and seconds per MB for each size, the diagnostics count, and the largest ratio
of the per-MB times between the largest and the smallest size (the bar: below 2).
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from april_lang.errors import CompileErrors  # noqa: E402
from april_lang.parser import parse_module  # noqa: E402

BAR = 2.0
MB = 1_000_000


def program(size: int) -> str:
    body = "  x := x + 1; IF x > 10 THEN x := 0 ELSE y := y * 2 END;\n"
    lines = max(1, (size - 60) // len(body))
    return "MODULE B;\nVAR x, y: INTEGER;\nBEGIN\n" + body * lines + "  x := 0\nEND B.\n"


def inputs(size: int) -> dict[str, str]:
    rng = random.Random(1)
    return {
        "program": program(size),
        "nul": "\0" * size,
        "strings": "MODULE A; BEGIN x := " + '"a"' * (size // 3) + " END A.",
        "quotes": "'x\n" * (size // 3),
        "random": "".join(map(chr, rng.choices(range(256), k=size))),
    }


def parse_time(text: str, repeat: int) -> tuple[float, int]:
    best, count = float("inf"), 0
    for _ in range(repeat):
        start = time.perf_counter()
        try:
            parse_module(text)
            count = 0
        except CompileErrors as e:
            count = len(e.diagnostics)
        best = min(best, time.perf_counter() - start)
    return best, count


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="0.25,0.5,1,2", help="MB, comma-separated")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    sizes = [int(float(s) * MB) for s in args.sizes.split(",")]
    parse_module("MODULE W; END W.")  # the parser's tables, outside the timing
    per_mb: dict[str, list[float]] = {}
    print(f"{'input':8} {'MB':>6} {'seconds':>8} {'s/MB':>7} {'diagnostics':>11}")
    for size in sizes:
        for name, text in inputs(size).items():
            seconds, count = parse_time(text, args.repeat)
            rate = seconds / (len(text) / MB)
            per_mb.setdefault(name, []).append(rate)
            print(f"{name:8} {len(text) / MB:6.2f} {seconds:8.3f} {rate:7.3f} {count:11d}", flush=True)
    worst = max(rates[-1] / rates[0] for rates in per_mb.values())
    span = f"{sizes[0] / MB:g} to {sizes[-1] / MB:g} MB"
    print(f"largest growth of s/MB from {span}: {worst:.2f}x (bar < {BAR:g}x)")
    return 0 if worst < BAR else 1


if __name__ == "__main__":
    sys.exit(main())
