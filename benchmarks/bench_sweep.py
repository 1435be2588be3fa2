"""Wall time of a 16-cell hydrofoil-eval sweep: serial vs a 2-process pool vs Ray (2 CPUs, local instance).

Run (Ray row needs the [ray] extra, e.g. the Ray venv)::

    PYTHONPATH=$PWD python benchmarks/bench_sweep.py --duration-s 120 --repeats 1

The grid is ``hydrofoil-eval``'s own (:func:`baselines.cli_eval._grid` on parsed CLI arguments):
4 sea states x 4 headings, ACS, shaped-noise sea, seed 1. Each mode runs the same cells through
:func:`baselines.cli_eval.run_grid` (metrics only, as the CLI without ``--plots``); the timed
region includes starting and stopping the pool or the Ray instance, not the interpreter start.
The numba cache is warmed first. The machine is shared: the modes are interleaved over ``--repeats`` passes, the load
average before and after each run is recorded, and the best wall time of each mode is reported.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

from baselines.cli_eval import _grid, _jsonable, build_parser, evaluate_cell_metrics
from baselines.sweep import CellFailure, run_cells

OUT_DIR = os.path.join(os.path.dirname(__file__), "results", "sweep")
SEA_STATES = ["2", "3", "4", "upper-4"]
HEADINGS = ["0", "45", "135", "180"]


def cells(duration_s: float, sea: str = "shaped_noise") -> list[dict]:
    args = build_parser().parse_args(["--sea", sea, "--sea-state", *SEA_STATES, "--heading-deg", *HEADINGS,
                                      "--duration-s", str(duration_s), "--seed", "1"])
    return _grid(args)


def cell_with_cpu(kw: dict) -> tuple[dict, float]:
    """hydrofoil-eval's cell (metrics only) and the CPU time it took in its worker [s]."""
    t0 = time.process_time()
    m = evaluate_cell_metrics(kw)
    return m, time.process_time() - t0


def max_rel_diff(a: list, b: list, key: str = "rms_accel_steering_mps2") -> float | None:
    """Largest relative difference of one metric between two result lists (None if a cell failed)."""
    worst = 0.0
    for x, y in zip(a, b, strict=True):
        if not isinstance(x, dict) or not isinstance(y, dict):
            return None
        if x[key] != y[key]:
            worst = max(worst, abs(x[key] - y[key]) / max(abs(x[key]), abs(y[key])))
    return worst


def timed(grid: list[dict], **kw) -> tuple[float, list, float]:
    t0 = time.perf_counter()
    out = run_cells(cell_with_cpu, grid, progress=False, **kw)
    wall = time.perf_counter() - t0
    res = [o if isinstance(o, CellFailure) else o[0] for o in out]
    return wall, res, sum(o[1] for o in out if not isinstance(o, CellFailure))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--duration-s", type=float, default=120.0, help="flight time per cell [s]")
    p.add_argument("--repeats", type=int, default=1, help="repeats per mode (best reported)")
    p.add_argument("--workers", type=int, default=2, help="pool processes / Ray CPUs")
    p.add_argument("--sea", default="shaped_noise", choices=["shaped_noise", "spectral"], help="sea generator")
    p.add_argument("--json", default=None, help="default results/sweep/bench_sweep.json (bench_sweep_spectral.json)")
    a = p.parse_args()
    if a.repeats < 1 or a.workers < 1 or not 5.0 <= a.duration_s <= 3600.0:
        p.error("--repeats and --workers must be >= 1 and --duration-s in [5, 3600]")
    if a.json is None:
        a.json = os.path.join(OUT_DIR, "bench_sweep.json" if a.sea == "shaped_noise" else f"bench_sweep_{a.sea}.json")
    grid = cells(a.duration_s, a.sea)
    assert len(grid) == 16
    cell_with_cpu(grid[0])  # warm the numba cache in this process
    try:
        import ray  # noqa: F401

        has_ray = True
    except ImportError:
        has_ray = False
    modes = [("serial", {"workers": 1}), (f"local pool, {a.workers} workers", {"workers": a.workers})]
    if has_ray:
        modes.append((f"ray (local instance, {a.workers} CPUs)", {"workers": a.workers, "backend": "ray"}))
    walls: dict[str, list[float]] = {name: [] for name, _ in modes}
    loads: dict[str, list] = {name: [] for name, _ in modes}
    cpus: dict[str, list[float]] = {name: [] for name, _ in modes}
    last: dict[str, list] = {}
    for _ in range(a.repeats):  # modes interleaved, so a change of the machine's load hits all of them
        for name, kw in modes:
            load_before = os.getloadavg()[0]
            wall, res, cpu = timed(grid, **kw)
            walls[name].append(wall)
            cpus[name].append(round(cpu, 2))
            loads[name].append([round(load_before, 2), round(os.getloadavg()[0], 2)])
            last[name] = res
    reference = last[modes[0][0]]
    rows = []
    for name, kw in modes:
        res, best = last[name], min(walls[name])
        bad = [r for r in res if isinstance(r, CellFailure)]
        rows.append({"mode": name, **kw, "wall_s": round(best, 2), "wall_all_s": [round(w, 2) for w in walls[name]],
                     "wall_per_cell_s": round(best / len(grid), 3), "cells_cpu_s": cpus[name],
                     "same_results_as_serial": res == reference,
                     "max_rel_diff_rms_accel_vs_serial": max_rel_diff(res, reference), "failed_cells": len(bad),
                     "load_avg_1min_before_after": loads[name]})
    for r in rows:
        r["speedup_vs_serial"] = round(rows[0]["wall_s"] / r["wall_s"], 2)
    doc = {"grid": {"cells": len(grid), "sea_states": SEA_STATES, "headings_deg": [float(h) for h in HEADINGS],
                    "duration_s": a.duration_s, "controller": "acs", "sea": a.sea, "seed": 1},
           "repeats": a.repeats, "cpus": os.cpu_count(), "python": platform.python_version(),
           "ray_available": has_ray, "rows": rows,
           "command": "PYTHONPATH=$PWD python benchmarks/bench_sweep.py " + " ".join(sys.argv[1:])}
    if has_ray:
        import gymnasium
        import ray

        doc["versions"] = {"ray": ray.__version__, "gymnasium": gymnasium.__version__}
    os.makedirs(os.path.dirname(a.json), exist_ok=True)
    with open(a.json, "w") as fh:
        json.dump(_jsonable(doc), fh, indent=2)
    print(f"16-cell hydrofoil-eval sweep, {a.sea} sea, {a.duration_s:g} s flights, {os.cpu_count()} CPUs "
          "(shared machine)")
    print(f"{'mode':<32} {'wall s':>8} {'speed-up':>9} {'cells CPU s':>14} {'same':>5} {'rel diff':>9}  "
          "load 1-min before/after")
    for r in rows:
        d = r["max_rel_diff_rms_accel_vs_serial"]
        print(f"{r['mode']:<32} {r['wall_s']:8.2f} {r['speedup_vs_serial']:9.2f} {min(r['cells_cpu_s']):14.2f} "
              f"{str(r['same_results_as_serial']):>5} {'-' if d is None else f'{d:.1e}':>9}  "
              f"{r['load_avg_1min_before_after']}")
    print(f"wrote {a.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
