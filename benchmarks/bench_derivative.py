"""Per-evaluation cost of the craft derivative and of the sea sampling inside it (one craft, one core).

Times, in a compiled loop (best of ``--repeat``):

* one derivative evaluation as the core runs it (``derivative_kernel`` with the held-sea buffer of
  ``sea_sampling="step"``) in calm water, in the default spectral sea with the sea already held
  (RK4 stages 2-4), and with the sea sampled afresh (stage 1: every strip, strut and hull point);
* the spectral-sea row sampler (``components_line_row``) for rows of 10 and 5 submerged points
  and a row of 10 points above the mean surface, and one point sampled directly
  (``components_point_fast_row``).

The state is the trimmed craft at 40 kn after an env reset (seed 3, upper sea state 4, 200
components). Pin the process to one core for stable figures, e.g.
``taskset -c 1 python benchmarks/bench_derivative.py``.

Usage::

    python benchmarks/bench_derivative.py [--json OUT.json] [--repeat 7] [--loops 20000]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydrofoil_env.craft.dynamics import (  # noqa: E402
    _FAST_ROW_MIN,
    derivative_kernel,
    hold_context,
    line_scratch,
    point_lines,
)
from hydrofoil_env.craft.layout import n_diag  # noqa: E402
from hydrofoil_env.envs.mdp import Batch, make_config  # noqa: E402
from hydrofoil_env.sea.core_view import MODE_COMPONENTS  # noqa: E402
from hydrofoil_env.sea.spectral import components_line_row, components_point_fast_row, line_constants  # noqa: E402


@njit
def _eval_loop(reps, model, sea, x, u, aux, zb, xdot, work, diag, hold, ctx, lines, fresh):
    n_pts = model.strip.shape[0] + 3 + model.hull.shape[0]
    ln = line_scratch(sea, 0, n_pts)
    use_lines = sea.mode == MODE_COMPONENTS and sea.amp.shape[1] >= _FAST_ROW_MIN and lines.rows[0, 0] > 0
    ctx[20] = ln[3][20]
    hold_context(x, 0.0, 0.025, ctx)
    s = 0.0
    for r in range(reps):
        if fresh:
            hold[:, 4] = 0.0
        derivative_kernel(model, sea, 0, 0.001 * r, x, u, aux, zb, xdot, work, diag, False, True, hold, ctx, lines,
                          ln, use_lines)
        s += xdot[8]
    return s


@njit
def _row_loop(reps, amp, om, kx, ky, ph, pre, k_max, scr, out, z0, rows):
    s = 0.0
    for r in range(reps):
        components_line_row(amp, om, kx, ky, ph, 0, 1.0 + r * 1e-3, 3.0, 0.1, z0, 0.0, 0.6, 0.0, pre, k_max, scr, out,
                            rows)
        s += out[rows[0], 0]
    return s


@njit
def _point_loop(reps, amp, om, kx, ky, ph):
    s = 0.0
    for r in range(reps):
        s += components_point_fast_row(amp, om, kx, ky, ph, 0, 1.0 + r * 1e-3, 3.0, 0.1, 2.0)[0]
    return s


def _best_us(f, args, loops: int, repeat: int) -> float:
    f(10, *args)  # compile and warm up
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f(loops, *args)
        best = min(best, time.perf_counter() - t0)
    return best / loops * 1e6


def _eval_args(sea: str, fresh: bool):
    b = Batch(make_config(sea=sea), 1)
    b.reset_rows(np.array([0]), [np.random.default_rng(3)])
    m = b.model
    ns = m.strip.shape[0]
    n_pts = ns + 3 + m.hull.shape[0]
    return (m, b.sea.view, b.x[0].copy(), b.u[0].copy(), b.aux[0].copy(), float(b.sea.zb[0]), np.zeros(b.x.shape[1]),
            np.zeros(2 * ns + 7), np.zeros(n_diag(ns)), np.zeros((n_pts, 5)), np.zeros(21),
            point_lines(m), fresh)


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", help="write the results as JSON")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--loops", type=int, default=20000)
    a = ap.parse_args(argv)
    res: dict[str, float] = {}
    for name, sea, fresh in (("eval_calm_us", "calm", False), ("eval_spectral_held_us", "spectral", False),
                             ("eval_spectral_fresh_sea_us", "spectral", True)):
        res[name] = _best_us(_eval_loop, _eval_args(sea, fresh), a.loops, a.repeat)
    b = Batch(make_config(), 1)
    b.reset_rows(np.array([0]), [np.random.default_rng(3)])
    view = b.sea.view
    comp = (view.amp, view.omega, view.kx, view.ky, view.phase)
    pre = np.empty((4, view.amp.shape[1]))
    k_max = line_constants(view.amp, view.omega, view.kx, view.ky, 0, pre)
    scr = np.empty((6, view.amp.shape[1]))
    out = np.zeros((28, 5))
    for name, z0, m in (("row10_submerged_us", 6.2, 10), ("row5_submerged_us", 6.2, 5),
                        ("row10_above_surface_us", -1.0, 10)):
        res[name] = _best_us(_row_loop, (*comp, pre, k_max, scr, out, z0, np.arange(m, dtype=np.int64)), a.loops,
                             a.repeat)
    res["point_direct_us"] = _best_us(_point_loop, comp, a.loops, a.repeat)
    print(f"{'case':40s} {'us':>8s}")
    for k, v in res.items():
        print(f"{k:40s} {v:8.3f}")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    return res


if __name__ == "__main__":
    main()
