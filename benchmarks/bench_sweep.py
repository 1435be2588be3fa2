"""Wall time of a 16-cell hydrofoil-eval sweep: serial vs a 2-process pool vs Ray (2 CPUs, local instance).

Run (Ray row needs the [ray] extra, e.g. the Ray venv)::

    PYTHONPATH=$PWD python benchmarks/bench_sweep.py --duration-s 120 --repeats 1

The grid is ``hydrofoil-eval``'s own (:func:`baselines.cli_eval._grid` on parsed CLI arguments):
4 sea states x 4 headings, ACS, shaped-noise sea, seed 1. Each mode runs the same cells through
:func:`baselines.cli_eval.run_grid` (metrics only, as the CLI without ``--plots``); the timed
region includes starting and stopping the pool or the Ray instance, not the interpreter start.
The numba cache is warmed first. The machine is shared: the load average before and after each
mode is recorded, and the best of ``--repeats`` is reported.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

from baselines.cli_eval import _grid, _jsonable, build_parser, run_grid
from baselines.sweep import CellFailure

OUT = os.path.join(os.path.dirname(__file__), "results", "sweep", "bench_sweep.json")
SEA_STATES = ["2", "3", "4", "upper-4"]
HEADINGS = ["0", "45", "135", "180"]


def cells(duration_s: float) -> list[dict]:
    args = build_parser().parse_args(["--sea-state", *SEA_STATES, "--heading-deg", *HEADINGS,
                                      "--duration-s", str(duration_s), "--seed", "1"])
    return _grid(args)


def max_rel_diff(a: list, b: list) -> float | None:
    """Largest relative difference of any numeric metric between two result lists (None if a cell failed)."""
    worst = 0.0
    for x, y in zip(a, b, strict=True):
        if not isinstance(x, dict) or not isinstance(y, dict):
            return None
        for k, v in x.items():
            if isinstance(v, float) and isinstance(y[k], float) and v != y[k]:
                worst = max(worst, abs(v - y[k]) / max(abs(v), abs(y[k])))
    return worst


def timed(grid: list[dict], **kw) -> tuple[float, list]:
    t0 = time.perf_counter()
    res = run_grid(grid, progress=False, metrics_only=True, **kw)
    return time.perf_counter() - t0, res


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--duration-s", type=float, default=120.0, help="flight time per cell [s]")
    p.add_argument("--repeats", type=int, default=1, help="repeats per mode (best reported)")
    p.add_argument("--workers", type=int, default=2, help="pool processes / Ray CPUs")
    p.add_argument("--json", default=OUT)
    a = p.parse_args()
    if a.repeats < 1 or a.workers < 1 or not 5.0 <= a.duration_s <= 3600.0:
        p.error("--repeats and --workers must be >= 1 and --duration-s in [5, 3600]")
    grid = cells(a.duration_s)
    assert len(grid) == 16
    run_grid(grid[:1], progress=False, metrics_only=True)  # warm the numba cache in this process
    try:
        import ray  # noqa: F401

        has_ray = True
    except ImportError:
        has_ray = False
    modes = [("serial", {"workers": 1}), (f"local pool, {a.workers} workers", {"workers": a.workers})]
    if has_ray:
        modes.append((f"ray (local instance, {a.workers} CPUs)", {"workers": a.workers, "backend": "ray"}))
    rows, reference = [], None
    for name, kw in modes:
        best, load = None, []
        for _ in range(a.repeats):
            load_before = os.getloadavg()[0]
            wall, res = timed(grid, **kw)
            load.append([round(load_before, 2), round(os.getloadavg()[0], 2)])
            best = wall if best is None else min(best, wall)
        bad = [r for r in res if isinstance(r, CellFailure)]
        if reference is None:
            reference = res
        rows.append({"mode": name, **kw, "wall_s": round(best, 2), "wall_per_cell_s": round(best / len(grid), 3),
                     "same_results_as_serial": res == reference, "max_rel_diff_vs_serial": max_rel_diff(res, reference),
                     "failed_cells": len(bad),
                     "load_avg_1min_before_after": load})
    for r in rows:
        r["speedup_vs_serial"] = round(rows[0]["wall_s"] / r["wall_s"], 2)
    doc = {"grid": {"cells": len(grid), "sea_states": SEA_STATES, "headings_deg": [float(h) for h in HEADINGS],
                    "duration_s": a.duration_s, "controller": "acs", "sea": "shaped_noise", "seed": 1},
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
    print(f"16-cell hydrofoil-eval sweep, {a.duration_s:g} s flights, {os.cpu_count()} CPUs (shared machine)")
    print(f"{'mode':<32} {'wall s':>8} {'s/cell':>7} {'speed-up':>9} {'same':>5} {'max rel diff':>12}  "
          "load 1-min before/after")
    for r in rows:
        print(f"{r['mode']:<32} {r['wall_s']:8.2f} {r['wall_per_cell_s']:7.3f} {r['speedup_vs_serial']:9.2f} "
              f"{str(r['same_results_as_serial']):>5} {r['max_rel_diff_vs_serial']:12.1e}  "
              f"{r['load_avg_1min_before_after']}")
    print(f"wrote {a.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
