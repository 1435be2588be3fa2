"""Benchmark the batched craft core: physics steps per second for calm, shaped-noise and spectral seas.

One "physics step" is one RK4 step (4 derivative evaluations + the once-per-step flag update) of
one craft, with the sea sampled at every foil strip, strut and (when it could touch) hull station
at every stage (``--sea-sampling stage``, the core default) or once per step and held over the
stages (``step``, the env's and ``simulate``'s default). ``advance`` loops inside numba, so one
Python call does many steps. Each row is timed ``--repeat`` times and the best is kept (the
machine may be shared).

Rows: each sea x n = 1 (one craft per call) and n = 4096 (batched, split over the cores in
threads). ``physics_steps_per_s`` counts craft-steps per wall second (n x steps / time); the CPU
time of this process is reported too, because the machine may be shared.

Usage::

    python benchmarks/bench_core.py [--json OUT.json] [--quick] [--dt 0.01] [--seconds 2] [--sea-sampling stage,step]
        [--unsteady-lift quasi_steady|lag|sears|theodorsen_sears] [--[no-]downwash-delay] [--[no-]wave-inertia]

Targets on the 2-core reference machine: >= 150,000 steps/s for one craft, >= 600,000 batched.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydrofoil_env.craft import build_model, ref70  # noqa: E402
from hydrofoil_env.craft.unsteady import UNSTEADY_LIFT_MODELS  # noqa: E402
from hydrofoil_env.sea.core_view import calm_view  # noqa: E402
from hydrofoil_env.sim import PHYSICS_DT, CoreState, advance, sea_bound, trim  # noqa: E402


def _sea(kind: str, n: int, dt: float, t_end: float, speed: float):
    """(SeaView, note) for ``kind``; the parallel sea generators are used when importable."""
    if kind == "calm":
        return calm_view(n), "calm_view"
    rng = np.random.default_rng(12345)
    from hydrofoil_env.sea.sea_states import resolve_spectrum

    spec = resolve_spectrum("neumann", sea_state="upper-4")
    if kind == "shaped_noise":
        from hydrofoil_env.sea.shaped_noise import ShapedNoiseSea

        sea = ShapedNoiseSea(spec, speed=speed, heading=0.0, rng=rng, dt=dt, depth=1.9, n=n)
        return sea.core_view_until(t_end), "ShapedNoiseSea upper-4 Neumann, head sea"
    from hydrofoil_env.sea.spectral import SpectralSea

    sea = SpectralSea(spec, heading=0.0, rng=rng, n=n, n_components=200)
    return sea.core_view(), "SpectralSea upper-4 Neumann, head sea, 200 components"


def _time_rows(model, tr, kind, n, dt, seconds, quick, repeat, sampling="stage"):
    speed = tr.speed
    # calibrate with a short run, then time ~``seconds`` of wall clock
    probe = 2000 if n == 1 else 2
    view, note = _sea(kind, n, dt, (probe + 10) * dt, speed)
    st = CoreState(np.repeat(tr.state.x, n, axis=0), np.repeat(tr.state.aux, n, axis=0))
    zb = sea_bound(view)
    kw = {"sea_sampling": sampling} if sampling != "stage" else {}
    advance(model, st, tr.command, view, 0.0, dt, 2, zeta_bound=zb, **kw)  # compile / warm up
    w0 = time.perf_counter()
    advance(model, st, tr.command, view, 0.0, dt, probe, zeta_bound=zb, **kw)
    per = max((time.perf_counter() - w0) / probe, 1e-7)
    steps = int(max(2, min(200_000, seconds / per)))
    if quick:
        steps = max(2, steps // 10)
    view, note = _sea(kind, n, dt, (steps + 10) * dt, speed)
    zb = sea_bound(view)
    advance(model, st, tr.command, view, 0.0, dt, 2, zeta_bound=zb, **kw)
    best_wall = best_cpu = float("inf")
    for _ in range(repeat):  # best of ``repeat``: the machine may be shared
        c0 = time.process_time()
        w0 = time.perf_counter()
        out = advance(model, st, tr.command, view, 0.0, dt, steps, zeta_bound=zb, **kw)
        best_wall = min(best_wall, time.perf_counter() - w0)
        best_cpu = min(best_cpu, time.process_time() - c0)
        assert np.isfinite(out.state.x).all()
    wall, cpu = best_wall, best_cpu
    return {"sea": kind, "n": n, "sea_sampling": sampling, "physics_steps_per_s": n * steps / wall,
            "cpu_steps_per_s": n * steps / cpu, "steps": steps, "wall_s": wall, "cpu_s": cpu, "dt": dt, "note": note}


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; print a table; optionally write JSON."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", type=Path, default=None, help="write the rows to this JSON file")
    ap.add_argument("--dt", type=float, default=PHYSICS_DT, help=f"physics step [s] (default {PHYSICS_DT:g})")
    ap.add_argument("--seconds", type=float, default=2.0, help="target wall time per row [s]")
    ap.add_argument("--quick", action="store_true", help="10x shorter runs")
    ap.add_argument("--repeat", type=int, default=3, help="timed repetitions per row (the best is kept)")
    ap.add_argument("--seas", default="calm,shaped_noise,spectral", help="comma-separated seas")
    ap.add_argument("--sizes", default="1,4096", help="comma-separated batch sizes")
    ap.add_argument("--sea-sampling", default="stage", help="comma-separated core sea_sampling modes "
                    "(stage, step; wave seas only: calm water has nothing to hold)")
    ap.add_argument("--unsteady-lift", default="quasi_steady", choices=list(UNSTEADY_LIFT_MODELS),
                    help="HydroParams.unsteady_lift of the craft (lag: lift_lag_chords = 2)")
    defaults = ref70().hydro
    ap.add_argument("--downwash-delay", action=argparse.BooleanOptionalAction, default=defaults.downwash_delay,
                    help="HydroParams.downwash_delay (default: the craft's, on)")
    ap.add_argument("--wave-inertia", action=argparse.BooleanOptionalAction, default=defaults.wave_inertia,
                    help="HydroParams.wave_inertia (default: the craft's, on)")
    args = ap.parse_args(argv)
    p = ref70()
    hydro = replace(p.hydro, unsteady_lift=args.unsteady_lift, downwash_delay=args.downwash_delay,
                    wave_inertia=args.wave_inertia,
                    lift_lag_chords=2.0 if args.unsteady_lift == "lag" else p.hydro.lift_lag_chords)
    model = build_model(replace(p, hydro=hydro))
    tr = trim(model)
    rows = []
    print(f"{'sea':<14}{'sampling':>9}{'n':>6}{'steps/s (wall)':>18}{'steps/s (cpu)':>16}{'steps':>9}{'wall s':>9}")
    for kind in args.seas.split(","):
        for sampling in args.sea_sampling.split(",") if kind != "calm" else ["stage"]:
            for n in (int(s) for s in args.sizes.split(",")):
                try:
                    row = _time_rows(model, tr, kind, n, args.dt, args.seconds, args.quick, args.repeat, sampling)
                except ImportError as exc:  # a sea generator not merged yet
                    row = {"sea": kind, "n": n, "physics_steps_per_s": float("nan"), "note": f"unavailable: {exc}"}
                rows.append(row)
                cpu = row.get("cpu_steps_per_s", float("nan"))
                print(f"{kind:<14}{sampling:>9}{n:>6}{row['physics_steps_per_s']:>18,.0f}{cpu:>16,.0f}"
                      f"{row.get('steps', 0):>9}{row.get('wall_s', float('nan')):>9.2f}", flush=True)
    meta = {"python": sys.version.split()[0], "machine": platform.machine(), "cpus": os.cpu_count(),
            "unsteady_lift": args.unsteady_lift, "downwash_delay": args.downwash_delay,
            "wave_inertia": args.wave_inertia,
            "load_avg_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None}
    print(f"cpus {meta['cpus']}, load average {meta['load_avg_1min']}")
    if args.json is not None:
        args.json.write_text(json.dumps({"rows": rows, "meta": meta}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
