"""Control through corners and approaches (issue 23): the figures of the default law on the real
cell beside the issue's goals, at 1, 4 and 28 ms.

For each period and seed, Table 1(a) as programs/table1a.april runs it (the peg 15 mm above the
flat start, fzd = 5 N, along the aluminium contour to y = 310 mm) at each Speed asked:
  * touch: the time from the CompMove's start to the first contact (fz ≥ Fd/2), and the landing
    peak (the largest fz within 1 s of it);
  * least: the least fz after the first contact, and the time spent below 0.5 N;
  * peak: the largest fz after the first contact;
  * flats / slopes: RMS of fz − Fd 5 mm clear of the corners, from 1 s after the landing.
Goals (issue 23): touch ≤ 2 s; Speed 10: least ≥ 0.5 N, peak ≤ 2·Fd, flats ≤ 0.1 N, slopes ≤ 0.3 N;
Speed 40: completes, least ≥ 0.5 N, peak ≤ 4·Fd.

With --table1b, Table 1(b) as programs/table1b.april runs it (the empty gripper 25 mm above the
flat start, RF and LF keeping d along the contour to y = 300 mm, the default C) at d = 10 and
20 mm: the RMS and the largest |d − Dd| of RF and LF's readings from when both first come
within 0.5 mm of Dd, corners included, and the largest |f| the sensor reads (goals: RMS ≤ 0.3
mm, largest ≤ 2 mm, |f| ≤ 1 N); beside them the same of the beams' true distances, each beam's
axis from the trace's pose to the contour's profile (the cell's geometry, no sensor in it): the
readings carry the sensor's own errors at the corners (an edge's glitch, a tilted face read
farther), which the loop follows and cannot see; --table1b-floor adds what a perfect follower
reads (the gripper set every mm where both beams are exactly d from the contour).
--no-table1a leaves Table 1(a) out.
With --fig4a, Fig. 4a's motion with k33 and k44 Und (K = 0.01 on x, y, ry,
rz; fzd = 10 N, the sensor tared in the working orientation) from 15 mm above the flat start
to y = 310 mm: the share of the sliding rows whose peg is within 1° of the face's normal,
leaving out 5 mm before to 15 mm after each corner (goal: ≥ 90 %), the largest tilt, and the
least and largest fz after the touch; with --blind also on the cell as a backend without a
scene (the orientation follow then takes the face from the force, and there is no landing or
corner preview). --only leaves out the Table 1(a) runs.

    PYTHONPATH=. python bench/corners.py [--periods 1,4,28] [--seeds 1,2,3] [--speeds 10,40]
        [--stable-gain] [--table1b] [--table1b-floor] [--fig4a [--blind]] [--no-table1a | --only]
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
from pathlib import Path

import numpy as np

_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

from april_lang.runtime import frames  # noqa: E402
from april_lang.runtime.robot import Robot  # noqa: E402
from april_lang.runtime.values import UND, Distances, Force, Gain, Reached, Sensor, Status  # noqa: E402
from sim.cell import contour_height  # noqa: E402
from sim.simcell import SimCell  # noqa: E402

DOWN = (0.0, 180.0, 0.0)
PROFILE = (0.0, 60.0, 120.0, 200.0, 260.0, 320.0)  # the contour's breakpoints along its +Y, mm
FD = 5.0
# the contour's top at its breakpoints (mm), and past its ends, for the true distances
PROFILE_HEIGHTS = (
    np.array([-100.0, *PROFILE, 420.0]),
    np.array([contour_height(y / 1000.0) * 1000.0 for y in (-100.0, *PROFILE, 420.0)]),
)


def on_contour(robot: Robot, y: float, height: float) -> np.ndarray:
    c = robot.obj("contour")
    p = c[:3, 3] + c[:3, :3] @ np.array([0.0, y, height])
    return frames.trans(*p, *DOWN)


def table1a(period: int, seed: int, speed: float, stable_gain: bool = False) -> tuple[str, dict[str, float]]:
    """(status, figures) of one Table 1(a) run; stable_gain: K(Z,Z) := StableGain(Z) as a program
    would set it (the rest of K the default's diagonal zeros)."""
    cell = SimCell(seed=seed)
    with tempfile.TemporaryDirectory() as folder:
        trace = Path(folder) / "t.csv"
        try:
            robot = Robot(cell, period_ms=period, seed=seed, trace_path=str(trace))
            tip = robot.peg_tip()
            robot.tool(tip)
            robot.force_ref(tip)
            robot.speed(speed)
            robot.move(on_contour(robot, 10.0, 15.0))
            robot.tolerate(True)
            if stable_gain:
                robot.gain(Gain.diagonal([0.0, 0.0, robot.stable_gain(2), 0.0, 0.0, 0.0]))
            status = robot.compmove(
                Sensor.ForceSensor, tip, on_contour(robot, 310.0, 0.0), Force((0, 0, FD, 0, 0, 0)), Reached(1)
            )
            y0 = robot.obj("contour")[1, 3]
            robot.close()
        finally:
            cell.close()
        with trace.open(newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["motion"] == "CompMove"]
    t, y, fz = (np.array([float(r[k]) for r in rows]) for k in ("t", "y", "fz"))
    got = figures(t - t[0], y - y0, fz)
    notes = [r["note"] for r in rows if r["note"].startswith("corner preview:")]
    got["slowed"] = float(sum("change of face ahead" in n for n in notes))  # the trace's holds
    got["let_go"] = float(sum("again" in n for n in notes))
    return Status(status).name, got


def figures(t: np.ndarray, y: np.ndarray, fz: np.ndarray) -> dict[str, float]:
    if not (fz > FD / 2).any():
        return {"touch": float("inf")}
    touch = int(np.argmax(fz > FD / 2))
    after = slice(touch, None)
    dt = np.diff(t, append=t[-1])
    settled = t >= t[touch] + 1.0

    def rms(spans):
        inside = np.zeros(len(t), dtype=bool)
        for a, b in spans:
            inside |= (y > a + 5.0) & (y < b - 5.0)
        inside &= settled
        return float(np.sqrt(np.mean((fz[inside] - FD) ** 2))) if inside.any() else float("nan")

    p = PROFILE
    return {
        "touch": float(t[touch]),
        "landing": float(fz[after][t[after] < t[touch] + 1.0].max()),
        "least": float(fz[after].min()),
        "below": float(dt[after][fz[after] < 0.5].sum()),
        "peak": float(fz[after].max()),
        "flats": rms([(p[0], p[1]), (p[2], p[3]), (p[4], 315.0)]),
        "slopes": rms([(p[1], p[2]), (p[3], p[4])]),
        "time": float(t[-1]),
    }


def table1b_gripper(
    cell: SimCell, period: int, seed: int, trace: str | None = None
) -> tuple[Robot, np.ndarray]:
    """Table 1(b)'s start: the empty gripper 25 mm above the flat start, its ProxDef and tool
    at ToolRef, Speed 10; (the robot, ToolRef)."""
    robot = Robot(cell, period_ms=period, seed=seed, trace_path=trace)
    robot.equip("none")
    ref = robot.tool_ref()
    robot.tool(ref)
    robot.move(on_contour(robot, 10.0, 25.0))
    robot.prox_def(ref)
    robot.speed(10.0)
    return robot, ref


def table1b(period: int, seed: int, d: float) -> tuple[str, dict[str, float]]:
    """(status, figures) of one Table 1(b) run at distance d (mm)."""
    cell = SimCell(seed=seed)
    with tempfile.TemporaryDirectory() as folder:
        trace = Path(folder) / "t.csv"
        try:
            robot, ref = table1b_gripper(cell, period, seed, str(trace))
            robot.tolerate(True)
            setpoint = Distances((d, d, UND, UND, UND, UND))
            status = robot.compmove(Sensor.ProxSensor, ref, on_contour(robot, 300.0, d), setpoint, Reached(1))
            contour = robot.obj("contour")
            beams = [frames.inverse(ref) @ frames.from_si(cell.ir_frames()[name]) for name in ("RF", "LF")]
            robot.close()
        finally:
            cell.close()
        rows = read_compmove(trace)
    f = np.array([[float(r[k]) for k in ("fx", "fy", "fz")] for r in rows])
    rows = [r for r in rows if r["d_RF"] and r["d_LF"]]  # (no echo: an empty cell)
    e = np.array([[float(r[k]) - d for k in ("d_RF", "d_LF")] for r in rows])
    near = np.all(np.abs(e) < 0.5, axis=1)
    if not near.any():
        return Status(status).name, {}
    first = int(np.argmax(near))
    kept = e[first:]
    true = true_distances(rows[first:], contour, beams) - d
    return Status(status).name, {
        "rms": float(np.sqrt(np.mean(kept**2))),
        "largest": float(np.abs(kept).max()),
        "true_rms": float(np.sqrt(np.mean(true**2))),
        "true_largest": float(np.abs(true).max()),
        "force": float(np.linalg.norm(f, axis=1).max()),
        "time": float(rows[-1]["t"]) - float(rows[0]["t"]),
    }


def table1b_floor(d: float, step: float = 1.0) -> dict[str, float]:
    """The readings of a perfect follower: the empty gripper placed (the arm's joints set, nothing
    stepped) every `step` mm along the contour where both beams' axes are exactly d from the
    contour's top, and RF and LF read there (seed 1). What no loop on these readings can beat:
    a reading's error is (reading − true) + (true − d)."""
    cell = SimCell(seed=1)
    try:
        robot = Robot(cell, period_ms=28, seed=1)
        robot.equip("none")
        ref = robot.tool_ref()
        robot.tool(ref)
        contour = robot.obj("contour")
        beams = [frames.inverse(ref) @ frames.from_si(cell.ir_frames()[name]) for name in ("RF", "LF")]

        def pose(y: float, height: float, tilt: float) -> np.ndarray:
            return on_contour(robot, y, height) @ frames.rotx(tilt)

        def off(y: float, v: np.ndarray) -> np.ndarray:
            x, y_, z, rx, ry, rz = frames.decompose(pose(y, v[0], v[1]))
            row = {"x": x, "y": y_, "z": z, "rx": rx, "ry": ry, "rz": rz}
            return true_distances([{k: str(c) for k, c in row.items()}], contour, beams)[0] - d

        errors, guess = [], np.array([d, 0.0])
        for y in np.arange(15.0, 298.0, step):
            guess = newton(lambda v, y=y: off(y, v), guess)
            q = robot.control.solve_ik(pose(y, *guess) @ frames.inverse(ref), robot.control.q_set)
            cell.reset_joints(q)
            errors.append(robot.control.prox_reader.distances(cell.read_ir())[:2] - d)
        robot.close()
    finally:
        cell.close()
    e = np.array(errors)
    return {"rms": float(np.sqrt(np.mean(e**2))), "largest": float(np.abs(e).max())}


def newton(f, x: np.ndarray, tolerance: float = 1e-6) -> np.ndarray:
    """A root of f: R² → R² near x, by Newton's steps on a forward-difference Jacobian."""
    for _ in range(30):
        fx = f(x)
        if np.abs(fx).max() < tolerance:
            break
        jacobian = np.column_stack([(f(x + h) - fx) / 1e-4 for h in np.eye(2) * 1e-4])
        x = x - np.linalg.solve(jacobian, fx)
    return x


def true_distances(rows: list[dict[str, str]], contour: np.ndarray, beams: list[np.ndarray]) -> np.ndarray:
    """(rows, beams) mm: along each beam's axis (`beams`: the sensors' frames in the compliance
    frame, mm) from the row's pose to the contour's top (sim.cell.contour_height), stepped every
    0.01 mm and refined between the last step above and the first below."""
    inv = frames.inverse(contour)
    steps = np.arange(0.0, 40.0, 0.01)
    out = np.empty((len(rows), len(beams)))
    for i, r in enumerate(rows):
        pose = frames.trans(*(float(r[k]) for k in ("x", "y", "z", "rx", "ry", "rz")))
        for j, beam in enumerate(beams):
            sensor = inv @ pose @ beam  # in the contour's frame: y along the profile, z up
            points = sensor[:3, 3][None, :] + steps[:, None] * sensor[:3, 2][None, :]
            height = np.interp(points[:, 1], PROFILE_HEIGHTS[0], PROFILE_HEIGHTS[1])
            below = np.nonzero(points[:, 2] <= height)[0]
            if len(below) == 0:
                out[i, j] = np.nan
                continue
            k = int(below[0])
            if k == 0:
                out[i, j] = 0.0
                continue
            above, under = points[k - 1, 2] - height[k - 1], points[k, 2] - height[k]
            out[i, j] = steps[k - 1] + 0.01 * above / (above - under)
    return out


class BlindCell(SimCell):
    """The cell as a backend without a scene: no workcell for the landing, the corner preview or
    the orientation follow, which then takes the face's normal from the force."""

    def scene(self) -> None:
        return None


def fig4a_sliding(period: int, seed: int, blind: bool = False) -> tuple[str, dict[str, float]]:
    """(status, figures) of Fig. 4a's motion with k33 and k44 Und, sliding along the contour;
    blind: on a backend without a scene (BlindCell)."""
    cell = (BlindCell if blind else SimCell)(seed=seed)
    with tempfile.TemporaryDirectory() as folder:
        trace = Path(folder) / "t.csv"
        try:
            robot = Robot(cell, period_ms=period, seed=seed, trace_path=str(trace))
            status = fig4a_motion(robot)
            y0 = robot.obj("contour")[1, 3]
            robot.close()
        finally:
            cell.close()
        rows = read_compmove(trace)
    return Status(status).name, fig4a_figures(rows, y0)


def fig4a_motion(robot: Robot) -> Status:
    """Fig. 4a's motion with k33 and k44 Und (K = 0.01 on x, y, ry, rz; fzd = 10 N, the sensor
    tared in the working orientation) from 15 mm above the flat start to y = 310 mm; Tolerate."""
    tip = robot.peg_tip()
    robot.tool(tip)
    robot.move(on_contour(robot, 10.0, 15.0))
    robot.delay(0.5)
    robot.tare()
    robot.force_ref(tip)
    robot.speed(10.0)
    robot.tolerate(True)
    robot.gain(Gain.diagonal([0.01, 0.01, UND, UND, 0.01, 0.01]))
    target = on_contour(robot, 310.0, 0.0)
    return robot.compmove(Sensor.ForceSensor, tip, target, Force((0, 0, 10.0, 0, 0, 0)), Reached(1))


def fig4a_figures(rows: list[dict[str, str]], y0: float) -> dict[str, float]:
    """Fig. 4a's figures from its CompMove rows (the contour's origin at world y0, mm): the share
    of the sliding rows within 1 deg of the face's normal (5 mm before to 15 mm after each corner
    left out), the largest tilt there, the least and largest fz after the touch, the time."""
    y = np.array([float(r["y"]) for r in rows]) - y0
    t, fz = (np.array([float(r[k]) for r in rows]) for k in ("t", "fz"))
    tilt = tilt_from_normal(rows, slope_at(y))
    after = np.arange(len(rows)) >= int(np.argmax(fz > 5.0))
    clear = np.ones(len(rows), dtype=bool)
    for corner in PROFILE[1:5]:
        clear &= ~((y > corner - 5.0) & (y < corner + 15.0))
    sliding = after & clear & (y < 310.0 - 0.5)
    return {
        "within": float(np.mean(tilt[sliding] < 1.0)),
        "largest": float(tilt[sliding].max()),
        "least": float(fz[after].min()),
        "peak": float(fz[after].max()),
        "time": float(t[-1] - t[0]),
    }


def read_compmove(trace: Path) -> list[dict[str, str]]:
    with trace.open(newline="") as f:
        return [r for r in csv.DictReader(f) if r["motion"] == "CompMove"]


def slope_at(y: np.ndarray) -> np.ndarray:
    """The face's angle (deg, rising along +Y positive) at profile coordinate y (mm)."""
    p = PROFILE
    return np.where((y > p[1]) & (y < p[2]), 20.0, np.where((y > p[3]) & (y < p[4]), -20.0, 0.0))


def tilt_from_normal(rows: list[dict[str, str]], normal_deg: np.ndarray) -> np.ndarray:
    """deg between the tool's +Z (R = Rz(rz)·Ry(ry)·Rx(rx), docs/contract.md) and the inward
    normal of a face turned normal_deg about x."""
    a, b, c = (np.radians([float(r[k]) for r in rows]) for k in ("rx", "ry", "rz"))
    z_axis = np.stack(
        [
            np.cos(c) * np.sin(b) * np.cos(a) + np.sin(c) * np.sin(a),
            np.sin(c) * np.sin(b) * np.cos(a) - np.cos(c) * np.sin(a),
            np.cos(b) * np.cos(a),
        ],
        axis=-1,
    )
    n = np.radians(normal_deg)
    inward = np.stack([np.zeros_like(n), np.sin(n), -np.cos(n)], axis=-1)
    return np.degrees(np.arccos(np.clip(np.sum(z_axis * inward, axis=1), -1.0, 1.0)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--periods", default="1,4,28")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--speeds", default="10,40")
    ap.add_argument("--stable-gain", action="store_true", help="also K(Z,Z) := StableGain(Z) at Speed 10")
    ap.add_argument("--table1b", action="store_true", help="also Table 1(b) at d = 10 and 20 mm")
    ap.add_argument("--fig4a", action="store_true", help="also Fig. 4a sliding with k33 and k44 Und")
    ap.add_argument("--no-table1a", "--only", action="store_true", help="leave Table 1(a) out")
    ap.add_argument("--table1b-floor", action="store_true", help="also a perfect follower's readings")
    ap.add_argument("--blind", action="store_true", help="--fig4a also on a backend without a scene")
    args = ap.parse_args()
    periods = [int(p) for p in args.periods.split(",")]
    seeds = [int(s) for s in args.seeds.split(",")]
    speeds = [float(v) for v in args.speeds.split(",")]
    cases = [(False, v) for v in speeds] + ([(True, 10.0)] if args.stable_gain else [])
    cases = [] if args.no_table1a else cases
    if cases:
        print(
            "Table 1(a), the default law, fzd 5 N (goals: touch <= 2 s; Speed 10: least >= 0.5 N, "
            "peak <= 10 N,"
        )
        print("flats <= 0.1 N, slopes <= 0.3 N; Speed 40: EndReached, least >= 0.5 N, peak <= 20 N)")
        head = (
            f"{'law':>6} {'speed':>5} {'period':>6} {'seed':>4} {'status':>11} {'touch s':>7} {'landing':>7}"
        )
        print(head + f" {'least':>6} {'<0.5N s':>7} {'peak':>6} {'flats':>6} {'slopes':>6} {'time s':>6}")
    for stable, speed in cases:
        for period in periods:
            for seed in seeds:
                status, got = table1a(period, seed, speed, stable)
                g = {k: got.get(k, float("nan")) for k in ("touch", "landing", "least", "below", "peak")}
                print(
                    f"{'Stable' if stable else 'auto':>6} {speed:5g} {period:4d}ms {seed:4d} {status:>11} "
                    f"{g['touch']:7.2f} {g['landing']:7.2f} {g['least']:6.2f} {g['below']:7.3f} "
                    f"{g['peak']:6.2f} "
                    f"{got.get('flats', float('nan')):6.3f} {got.get('slopes', float('nan')):6.3f} "
                    f"{got.get('time', float('nan')):6.1f}",
                    flush=True,
                )

    if args.table1b:
        print(
            "Table 1(b), the default C (goals: RMS <= 0.3 mm with the corners, largest <= 2 mm, |f| <= 1 N)"
        )
        print("(readings: what RF and LF read; true: the beams' axes to the contour's geometry)")
        print(
            f"{'d mm':>5} {'period':>6} {'seed':>4} {'status':>11} {'RMS mm':>7} {'largest':>7} "
            f"{'true RMS':>8} {'largest':>7} {'|f| N':>6} {'time s':>6}"
        )
        for d in (10.0, 20.0):
            for period in periods:
                for seed in seeds:
                    status, got = table1b(period, seed, d)
                    keys = ("rms", "largest", "true_rms", "true_largest", "force", "time")
                    g = {k: got.get(k, float("nan")) for k in keys}
                    print(
                        f"{d:5g} {period:4d}ms {seed:4d} {status:>11} {g['rms']:7.3f} {g['largest']:7.2f} "
                        f"{g['true_rms']:8.3f} {g['true_largest']:7.2f} {g['force']:6.2f} {g['time']:6.1f}",
                        flush=True,
                    )
    if args.table1b_floor:
        print("Table 1(b)'s floor: the readings where both beams are exactly d from the contour, every mm")
        for d in (10.0, 20.0):
            got = table1b_floor(d)
            print(f"{d:5g} RMS {got['rms']:.3f} mm, largest {got['largest']:.2f} mm", flush=True)
    if args.fig4a:
        print(
            "Fig. 4a sliding, k33 and k44 Und (goal: >= 90 % of the sliding rows within 1 deg of the normal)"
        )
        print(
            f"{'cell':>6} {'period':>6} {'seed':>4} {'status':>11} {'within 1 deg':>12} {'largest deg':>11}"
            f" {'least fz':>8} {'peak fz':>7} {'time s':>6}"
        )
        for blind in (False, True) if args.blind else (False,):
            for period in periods:
                for seed in seeds:
                    status, got = fig4a_sliding(period, seed, blind)
                    share, cell = 100 * got["within"], "blind" if blind else "scene"
                    print(
                        f"{cell:>6} {period:4d}ms {seed:4d} {status:>11} {share:11.1f}% "
                        f"{got['largest']:11.2f} {got['least']:8.2f} {got['peak']:7.2f} {got['time']:6.1f}",
                        flush=True,
                    )


if __name__ == "__main__":
    main()
