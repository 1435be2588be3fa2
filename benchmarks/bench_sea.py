"""Benchmark the component-sea kernels the craft core calls (mode-0 SeaView).

Measures, inside numba-compiled loops (no Python call overhead), the cost of evaluating a spectral
sea at P = 25 points per craft and 4 RK4 stages per physics step ("craft step"), for N = 50, 100,
200 components and n = 1 or 4096 craft:

* ``contract``: :func:`hydrofoil_env.sea.kinematics.components_point` called point by point (the
  fixed kernel contract, what ``sea_at`` runs).
* ``point_fast``: :func:`hydrofoil_env.sea.spectral.components_point_fast_row`, the vectorised
  drop-in for the contract kernel, called point by point on row i of the (n, N) arrays (what an
  inlined ``sea_sample`` in the craft derivative would call).
* ``vectorised``: :func:`hydrofoil_env.sea.spectral.components_craft_into`, all points of a craft
  per call (same contract, same numbers to ~1e-15).
* ``vectorised_parallel``: the same over craft with numba ``prange`` (n = 4096 only).
* ``vectorised_lines``: the same 25 points, with the two foils' strips (7 and 14 equally spaced
  points) evaluated by :func:`hydrofoil_env.sea.spectral.components_line_into` (phasor recurrence
  along the row) and the other 4 points by ``components_craft_into``.

Usage::

    python benchmarks/bench_sea.py [--json OUT.json] [--quick]

``evals_per_s`` counts point x component evaluations per second (all craft); ``craft_step_us`` is
the wall time of one craft step (25 points x 4 stages) per craft; ``sea_steps_per_s`` is its
inverse, an upper bound on physics steps/s per craft from the sea evaluation alone (the target
is >= 150,000 for one craft).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit, prange

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydrofoil_env.sea.kinematics import components_point  # noqa: E402
from hydrofoil_env.sea.sea_states import resolve_spectrum  # noqa: E402
from hydrofoil_env.sea.spectral import (  # noqa: E402
    SpectralSea,
    components_craft_into,
    components_line_into,
    components_point_fast_row,
)

POINTS = 25
STAGES = 4
DT = 0.01  # physics step [s]
SPEED = 20.5778  # 40 kn [m/s]


@njit(cache=True)
def _stage_time(step, stage, dt):
    if stage == 0:
        return step * dt
    if stage == 3:
        return (step + 1) * dt
    return (step + 0.5) * dt


@njit(cache=True)
def _run_contract(amp, omega, kx, ky, phase, pts, n_steps, dt):
    n, n_pts = pts.shape[0], pts.shape[1]
    acc = 0.0
    for step in range(n_steps):
        for stage in range(4):
            t = _stage_time(step, stage, dt)
            for i in range(n):
                for p in range(n_pts):
                    z, vn, ve, vd = components_point(
                        amp[i], omega[i], kx[i], ky[i], phase[i], t, pts[i, p, 0], pts[i, p, 1], pts[i, p, 2]
                    )
                    acc += z + vn + ve + vd
    return acc


@njit(cache=True)
def _run_point_fast(amp, omega, kx, ky, phase, pts, n_steps, dt):
    n, n_pts = pts.shape[0], pts.shape[1]
    acc = 0.0
    for step in range(n_steps):
        for stage in range(4):
            t = _stage_time(step, stage, dt)
            for i in range(n):
                for p in range(n_pts):
                    z, vn, ve, vd = components_point_fast_row(
                        amp, omega, kx, ky, phase, i, t, pts[i, p, 0], pts[i, p, 1], pts[i, p, 2]
                    )
                    acc += z + vn + ve + vd
    return acc


@njit(cache=True)
def _run_vectorised(amp, omega, kx, ky, phase, pts, n_steps, dt):
    n, n_pts = pts.shape[0], pts.shape[1]
    zeta = np.empty((n, n_pts))
    vel = np.empty((n, n_pts, 3))
    acc = 0.0
    for step in range(n_steps):
        for stage in range(4):
            t = _stage_time(step, stage, dt)
            for i in range(n):
                components_craft_into(amp[i], omega[i], kx[i], ky[i], phase[i], t, pts[i], zeta[i], vel[i])
                acc += zeta[i, 0] + vel[i, 0, 2]
    return acc


@njit(cache=True, parallel=True)
def _run_vectorised_parallel(amp, omega, kx, ky, phase, pts, n_steps, dt):
    n, n_pts = pts.shape[0], pts.shape[1]
    zeta = np.empty((n, n_pts))
    vel = np.empty((n, n_pts, 3))
    for step in range(n_steps):
        for stage in range(4):
            t = _stage_time(step, stage, dt)
            for i in prange(n):
                components_craft_into(amp[i], omega[i], kx[i], ky[i], phase[i], t, pts[i], zeta[i], vel[i])
    return zeta[0, 0]


@njit(cache=True)
def _run_lines(amp, omega, kx, ky, phase, pts, n_steps, dt):
    """Points 0 and 22-24 one by one; rows 1-7 and 8-21 (straight, equally spaced) by recurrence."""
    n = pts.shape[0]
    single = np.empty((4, 3))
    z4 = np.empty(4)
    v4 = np.empty((4, 3))
    zf = np.empty(7)
    vf = np.empty((7, 3))
    za = np.empty(14)
    va = np.empty((14, 3))
    acc = 0.0
    for step in range(n_steps):
        for stage in range(4):
            t = _stage_time(step, stage, dt)
            for i in range(n):
                single[0] = pts[i, 0]
                single[1:] = pts[i, 22:25]
                components_craft_into(amp[i], omega[i], kx[i], ky[i], phase[i], t, single, z4, v4)
                components_line_into(amp[i], omega[i], kx[i], ky[i], phase[i], t, pts[i, 1],
                                     pts[i, 2] - pts[i, 1], zf, vf)
                components_line_into(amp[i], omega[i], kx[i], ky[i], phase[i], t, pts[i, 8],
                                     pts[i, 9] - pts[i, 8], za, va)
                acc += z4[0] + zf[0] + za[0]
    return acc


RUNNERS = {
    "contract": _run_contract,
    "point_fast": _run_point_fast,
    "vectorised": _run_vectorised,
    "vectorised_parallel": _run_vectorised_parallel,
    "vectorised_lines": _run_lines,
}


def craft_points(n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, 25, 3) NED points of a 30 m craft 500 m down-course: sensor, foil strips, struts, hull."""
    body = np.zeros((POINTS, 3))
    body[0] = (12.0, 0.0, -1.5)  # bow height sensor (above the surface)
    body[1:8, 0], body[1:8, 1], body[1:8, 2] = 8.0, np.linspace(-3.0, 3.0, 7), 2.2  # forward foil
    body[8:22, 0], body[8:22, 1], body[8:22, 2] = -9.0, np.linspace(-5.0, 5.0, 14), 2.2  # aft foil
    body[22:25, 0], body[22:25, 1], body[22:25, 2] = (8.0, -9.0, -9.0), (0.0, -4.0, 4.0), 1.0  # struts
    pts = np.broadcast_to(body, (n, POINTS, 3)).copy()
    pts[:, :, 0] += 500.0 + rng.uniform(-50.0, 50.0, (n, 1))
    pts[:, :, 1] += rng.uniform(-50.0, 50.0, (n, 1))
    return pts


def measure(runner, arrays, pts, target_s: float) -> tuple[float, int]:
    """Seconds per physics step (all craft): the best of several timed windows of about ``target_s``.

    The minimum over windows is reported, which is the least disturbed by other load on the machine.
    """
    runner(*arrays, pts, 1, DT)  # compile / warm up
    t0 = time.perf_counter()
    runner(*arrays, pts, 1, DT)
    one = max(time.perf_counter() - t0, 1e-7)
    n_steps = max(1, int(target_s / one))
    repeats = 9 if one * n_steps < 0.2 else 3
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        runner(*arrays, pts, n_steps, DT)
        best = min(best, (time.perf_counter() - t0) / n_steps)
    return best, n_steps


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write the rows to this JSON file")
    parser.add_argument("--quick", action="store_true", help="shorter timings (CI smoke run)")
    args = parser.parse_args(argv)
    target = 0.02 if args.quick else 0.1

    spec = resolve_spectrum("neumann", sea_state="upper-4")
    rows = []
    for n_craft in (1, 4096):
        for n_comp in (50, 100, 200):
            rng = np.random.default_rng(n_comp)
            sea = SpectralSea(spec, heading=0.0, rng=rng, n=n_craft, n_components=n_comp)
            arrays = tuple(np.array(a) for a in (sea.amp, sea.omega, sea.kx, sea.ky, sea.phase))
            pts = craft_points(n_craft, rng)
            for name, runner in RUNNERS.items():
                if name == "vectorised_parallel" and n_craft == 1:
                    continue
                step_s, n_steps = measure(runner, arrays, pts, target)
                evals = n_craft * POINTS * STAGES * n_comp
                craft_step_us = 1e6 * step_s / n_craft
                rows.append(
                    {
                        "kernel": name,
                        "n_components": n_comp,
                        "n_craft": n_craft,
                        "points": POINTS,
                        "stages": STAGES,
                        "timed_steps": n_steps,
                        "evals_per_s": evals / step_s,
                        "point_evals_per_s": evals / n_comp / step_s,
                        "craft_step_us": craft_step_us,
                        "sea_steps_per_s": 1e6 / craft_step_us,
                    }
                )
    header = f"{'kernel':<20} {'N':>4} {'n':>5} {'evals/s':>10} {'points/s':>10} {'craft step':>11} {'sea steps/s':>12}"
    print(header)
    print("-" * len(header))
    for r in rows:
        print(
            f"{r['kernel']:<20} {r['n_components']:>4} {r['n_craft']:>5} {r['evals_per_s'] / 1e6:>8.1f} M"
            f" {r['point_evals_per_s'] / 1e6:>8.3f} M {r['craft_step_us']:>8.2f} us {r['sea_steps_per_s']:>12,.0f}"
        )
    load = os.getloadavg() if hasattr(os, "getloadavg") else (math.nan,) * 3
    meta = {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor(),
        "cpu_count": os.cpu_count(),
        "load_average": list(load),
        "numba_threads": int(__import__("numba").get_num_threads()),
    }
    print(f"cpu_count={meta['cpu_count']} numba_threads={meta['numba_threads']} load_average={load}")
    if args.json is not None:
        args.json.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
