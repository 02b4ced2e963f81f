"""Front-end benchmark, two parts in one run.

1. Throughput on a large valid program (the whole front end: parse, check, compile to bytecode,
   and the collection that frees its garbage after), against CPython's compile() of a Python
   file of the same size doing the same things (CPU seconds, the best of --repeat):

       lines/s of each, and the ratio of seconds for the same megabytes (APRIL / CPython)

2. Linearity: parse time against input size, for valid and pathological inputs: the time per
   megabyte should not grow with the size.

    .venv/bin/python bench/frontend.py [--large 1] [--sizes 0.25,0.5,1,2] [--repeat 3] [--part both]

The large program (part 1) is a module of procedures, each with a comment, locals (integers, an
array of reals), FOR, WHILE, REPEAT, IF/ELSIF/ELSE, CASE, a record's fields, a call of the one
before it, output through InOut; its twin is the same procedures in Python.

Inputs of part 2, each made to the size asked (MB of source text):
  program   a valid module: a procedure of assignments and IFs, repeated
  nul       NUL bytes only
  strings   one line of adjacent string literals: x := "a""a""a"...
  quotes    lines each opening a string it never closes
  random    random characters (bytes 0..255 as text), seeded
Part 2 prints seconds and seconds per MB for each size, the diagnostics count, and the largest
ratio of the per-MB times between the largest and the smallest size (the bar: below 2).
"""

from __future__ import annotations

import argparse
import gc
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from april_lang.checker import Checker  # noqa: E402
from april_lang.compiler import compile_program  # noqa: E402
from april_lang.errors import CompileErrors  # noqa: E402
from april_lang.gc_pause import collector_paused  # noqa: E402
from april_lang.parser import parse_module  # noqa: E402

BAR = 2.0
MB = 1_000_000

# ---------------------------------------------------------------- part 1: a large program


def april_procedure(k: int) -> str:
    previous = f"P{k - 1}(a DIV 2, r)" if k else "0"
    return f"""(* P{k}: digits of a in base 7, a table of reals, a record updated *)
PROCEDURE P{k}(a: INTEGER; VAR r: Rec): INTEGER;
  VAR i, s: INTEGER; v: ARRAY [0..9] OF REAL;
BEGIN
  s := 0;
  FOR i := 0 TO 9 DO v[i] := FLOAT(i) * 0.5 END;
  WHILE a > 0 DO s := s + a MOD 7; a := a DIV 2 END;
  REPEAT s := s - 1 UNTIL s < 20;
  IF s > 10 THEN r.x := v[3] ELSIF s > 5 THEN r.y := v[2] + r.x ELSE INC(r.n) END;
  CASE s MOD 3 OF 0: s := s + 1 | 1: s := s * 2 ELSE s := 0 END;
  WriteString("P{k}"); WriteInt(s, 4); WriteLn;
  RETURN s + {previous}
END P{k};

"""


def python_procedure(k: int) -> str:
    previous = f"p{k - 1}(a // 2, r)" if k else "0"
    return f"""# p{k}: digits of a in base 7, a table of reals, a record updated
def p{k}(a, r):
    s = 0
    v = [0.0] * 10
    for i in range(0, 10):
        v[i] = float(i) * 0.5
    while a > 0:
        s = s + a % 7
        a = a // 2
    while True:
        s = s - 1
        if s < 20:
            break
    if s > 10:
        r.x = v[3]
    elif s > 5:
        r.y = v[2] + r.x
    else:
        r.n += 1
    m = s % 3
    if m == 0:
        s = s + 1
    elif m == 1:
        s = s * 2
    else:
        s = 0
    print("P{k}", f"{{s:4}}")
    return s + {previous}


"""


def april_program(size: int) -> str:
    head = "MODULE Big;\nFROM InOut IMPORT WriteString, WriteInt, WriteLn;\n"
    head += "TYPE Rec = RECORD x, y: REAL; n: INTEGER END;\nVAR r: Rec;\n\n"
    count = max(1, size // len(april_procedure(500)))
    body = "".join(april_procedure(k) for k in range(count))
    return f"{head}{body}BEGIN\n  r.n := 0;\n  WriteInt(P{count - 1}(100, r), 0); WriteLn\nEND Big.\n"


def python_program(size: int) -> str:
    head = "class Rec:\n    x = y = 0.0\n    n = 0\n\n\nr = Rec()\n\n\n"
    count = max(1, size // len(python_procedure(500)))
    body = "".join(python_procedure(k) for k in range(count))
    return f"{head}{body}print(p{count - 1}(100, r))\n"


def front_end(text: str) -> dict[str, float]:
    """CPU seconds of each phase of the front end on one program, as driver.compile_source runs
    them (the collector paused throughout, gc_pause.py), and of the collection that frees the
    tree and symbols after (a run pays it at its first collection)."""
    times = phases(text)
    start = time.process_time()
    gc.collect()
    times["collection after"] = time.process_time() - start
    return times


@collector_paused
def phases(text: str) -> dict[str, float]:
    start = time.process_time()
    tree = parse_module(text, "big.april")
    parsed = time.process_time()
    info = Checker().check_module(tree)
    checked = time.process_time()
    compile_program(tree, info, "big.april", text)
    done = time.process_time()
    return {"parse": parsed - start, "check": checked - parsed, "compile": done - checked}


def best_of(repeat: int, measure) -> dict[str, float]:
    runs = [measure() for _ in range(repeat)]
    return min(runs, key=lambda r: sum(r.values()))


def large_program(megabytes: float, repeat: int) -> None:
    size = int(megabytes * MB)
    april, python = april_program(size), python_program(size)
    phases = best_of(repeat, lambda: front_end(april))
    cpython = best_of(repeat, lambda: timed_compile(python))["compile"]
    total = sum(phases.values())
    a_lines, p_lines = april.count("\n"), python.count("\n")
    a_mb, p_mb = len(april) / MB, len(python) / MB
    print(f"large program: APRIL {a_mb:.2f} MB, {a_lines} lines; Python twin {p_mb:.2f} MB, {p_lines} lines")
    print("  " + ", ".join(f"{name} {seconds:.2f} s" for name, seconds in phases.items()))
    for name, seconds, lines, mb in (
        ("APRIL front end", total, a_lines, a_mb),
        ("CPython compile", cpython, p_lines, p_mb),
    ):
        print(f"  {name}  {seconds:6.2f} s  {lines / seconds:8.0f} lines/s  {seconds / mb:5.2f} s/MB")
    print(f"  ratio (s/MB, APRIL / CPython): {(total / a_mb) / (cpython / p_mb):.1f}x", flush=True)


def timed_compile(text: str) -> dict[str, float]:
    start = time.process_time()
    compile(text, "big.py", "exec")
    return {"compile": time.process_time() - start}


# ---------------------------------------------------------------- part 2: linearity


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
        start = time.process_time()
        try:
            parse_module(text)
            count = 0
        except CompileErrors as e:
            count = len(e.diagnostics)
        best = min(best, time.process_time() - start)
    return best, count


def linearity(sizes: list[int], repeat: int) -> bool:
    per_mb: dict[str, list[float]] = {}
    print(f"{'input':8} {'MB':>6} {'seconds':>8} {'s/MB':>7} {'diagnostics':>11}")
    for size in sizes:
        for name, text in inputs(size).items():
            seconds, count = parse_time(text, repeat)
            rate = seconds / (len(text) / MB)
            per_mb.setdefault(name, []).append(rate)
            print(f"{name:8} {len(text) / MB:6.2f} {seconds:8.3f} {rate:7.3f} {count:11d}", flush=True)
    worst = max(rates[-1] / rates[0] for rates in per_mb.values())
    span = f"{sizes[0] / MB:g} to {sizes[-1] / MB:g} MB"
    print(f"largest growth of s/MB from {span}: {worst:.2f}x (bar < {BAR:g}x)")
    return worst < BAR


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--large", type=float, default=1.0, help="MB of the large program (part 1)")
    ap.add_argument("--sizes", default="0.25,0.5,1,2", help="MB, comma-separated (part 2)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--part", choices=("both", "large", "linearity"), default="both")
    args = ap.parse_args()
    parse_module("MODULE W; END W.")  # the parser's tables, outside the timing
    if args.part in ("both", "large"):
        large_program(args.large, args.repeat)
    if args.part == "large":
        return 0
    sizes = [int(float(s) * MB) for s in args.sizes.split(",")]
    return 0 if linearity(sizes, args.repeat) else 1


if __name__ == "__main__":
    sys.exit(main())
