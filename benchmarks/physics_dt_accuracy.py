"""Closed-loop accuracy and stability of the RK4 physics step: ACS flights at several ``dt``.

The ACS (default tuning, 20 Hz, ``control_dt = 0.05 s``) flies the REF-70 through spectral Neumann
seas (200 components, 40 kn) with the env's sea sampling (``"step"``), one batch of seeds per case,
at each physics step in ``--dts``; the reference is dt = 0.005 s with ``sea_sampling="stage"``
(exact sea at every RK4 stage). Compared on the 20 Hz agent grid, after a 5 s warm-up:

* statistics: RMS steering-station vertical acceleration, RMS pitch deviation from trim, RMS bow
  height error, RMS roll, hull-contact onsets, strip-ventilation onsets, minimum keel clearance;
  each as its relative change from the reference (``*_change_pct``);
* time series: RMS of the difference from the reference as a % of the reference RMS
  (``*_diff_pct``; meaningful where the ``ref+1e-6`` row stays near 0);
* chaos floor: the reference again with the initial heave velocity perturbed by 1e-6 m/s
  (``ref+1e-6``): where hull contacts dominate, this alone moves the time series and the statistics;
* stability: every run finite, the craft still foilborne.

Usage::

    python benchmarks/physics_dt_accuracy.py [--json OUT.json] [--duration 120] [--seeds 1 2 3]
        [--dts 0.01 0.0125 0.025 0.05]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydrofoil_env.constants import DEG, kn_to_mps  # noqa: E402
from hydrofoil_env.control import acs_command, acs_params, acs_reset  # noqa: E402
from hydrofoil_env.craft import build_model, ref70  # noqa: E402
from hydrofoil_env.craft.layout import D_SENS, SENSOR_NAMES  # noqa: E402
from hydrofoil_env.sea.core_view import calm_view  # noqa: E402
from hydrofoil_env.sea.sea_states import resolve_spectrum  # noqa: E402
from hydrofoil_env.sea.spectral import SpectralSea  # noqa: E402
from hydrofoil_env.sim import CoreState, evaluate, simulate, trim  # noqa: E402

AZ = SENSOR_NAMES.index("az_steering")
BOW = SENSOR_NAMES.index("bow_height")
CONTROL_DT = 0.05
REF_DT = 0.005
WARMUP = 5.0
CASES = {
    "upper-4_head": dict(sea_state="upper-4", heading_deg=0.0),
    "upper-5_head": dict(sea_state="upper-5", heading_deg=0.0),
    "upper-4_bow30": dict(sea_state="upper-4", heading_deg=30.0),
}


def fly(model, case: dict, seeds: list[int], duration: float, dt: float, sampling: str, dw: float = 0.0,
        n_components: int = 200) -> dict:
    """One batched ACS flight (one craft per seed); series on the 20 Hz grid after the warm-up.

    ``dw`` [m/s] perturbs the initial heave velocity (the chaos floor of the comparison);
    ``n_components``: components of each spectral sea.
    """
    tr = trim(model, speed=kn_to_mps(40.0))
    x0 = tr.state.x.copy()
    x0[0, 8] += dw
    start = dataclasses.replace(tr, state=CoreState(x0, tr.state.aux))
    _, d = evaluate(model, tr.state, tr.command, calm_view(1))
    h_set = float(d[0, D_SENS + BOW])
    spec = resolve_spectrum("neumann", sea_state=case["sea_state"])
    n = len(seeds)
    parts = [SpectralSea(spec, heading=case["heading_deg"] * DEG, rng=np.random.default_rng(s), n=1,
                         n_components=n_components).core_view() for s in seeds]
    view = type(parts[0])(*(np.concatenate([getattr(p, f) for p in parts]) if isinstance(parts[0][k], np.ndarray)
                            else parts[0][k] for k, f in enumerate(parts[0]._fields)))
    p = acs_params(model)
    state = {"s": acs_reset(p, np.repeat(tr.command[None], n, axis=0))}
    setpoint = np.repeat(np.array([[h_set, 0.0, tr.speed]]), n, axis=0)

    def acs(t, measured, st):
        u, state["s"] = acs_command(p, state["s"], measured, setpoint, CONTROL_DT)
        return u

    c0 = time.process_time()
    trj = simulate(model, view, acs, duration=duration, dt=dt, initial=start, control_dt=CONTROL_DT,
                   sea_sampling=sampling)
    cpu = time.process_time() - c0
    every = int(round(CONTROL_DT / dt))
    k0 = int(round(WARMUP / CONTROL_DT))
    sl = slice(k0 * every, None, every)
    return {
        "az": trj.sensors[:, sl, AZ], "pitch": trj.x[:, sl, 4] - tr.pitch, "height": trj.sensors[:, sl, BOW] - h_set,
        "roll": trj.x[:, sl, 3], "hull_events": trj.hull_contact_events.astype(int),
        "vent_events": trj.strip_vent_events.sum(axis=1).astype(int),
        "min_keel_clearance": trj.keel_clearance[:, k0 * every:].min(axis=1),
        "finite": bool(np.isfinite(trj.x).all()), "min_speed": float(trj.x[:, :, 6].min()), "cpu_s": cpu,
    }


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(a))))


def compare(run: dict, ref: dict) -> dict:
    """Statistics of a run and their changes from the reference (all seeds pooled)."""
    out: dict = {"finite": run["finite"], "min_speed_mps": run["min_speed"], "cpu_s": run["cpu_s"]}
    for key, scale, unit in (("az", 1.0, "mps2"), ("pitch", 1 / DEG, "deg"), ("height", 1.0, "m"),
                             ("roll", 1 / DEG, "deg")):
        r, q = _rms(run[key]), _rms(ref[key])
        out[f"rms_{key}_{unit}"] = r * scale
        out[f"rms_{key}_change_pct"] = 100.0 * (r - q) / q
        out[f"{key}_diff_pct"] = 100.0 * _rms(run[key] - ref[key]) / q
    out["hull_contact_events"] = run["hull_events"].tolist()
    out["strip_vent_events"] = run["vent_events"].tolist()
    out["min_keel_clearance_m"] = run["min_keel_clearance"].tolist()
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--dts", type=float, nargs="+", default=[0.01, 0.0125, 0.025, 0.05])
    ap.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    ap.add_argument("--samplings", nargs="+", default=["step"], choices=["step", "call"],
                    help="held sea samplings to run at each dt (call: one sample per 20 Hz control step)")
    args = ap.parse_args(argv)
    model = build_model(ref70())
    res: dict = {"duration_s": args.duration, "seeds": args.seeds, "reference_dt_s": REF_DT,
                 "reference_sea_sampling": "stage", "sea_samplings": args.samplings, "control_dt_s": CONTROL_DT,
                 "warmup_s": WARMUP, "cases": {}}
    hdr = f"{'case':<15} {'dt':>10} {'rms az':>8} {'d az%':>7} {'d pitch%':>8} {'d h%':>7} {'d roll%':>7} " \
          f"{'az diff%':>8} {'hull':>10} {'cpu s':>6}"
    print(hdr)
    for name in args.cases:
        ref = fly(model, CASES[name], args.seeds, args.duration, REF_DT, "stage")
        rows = {"reference": compare(ref, ref),
                "ref+1e-6": compare(fly(model, CASES[name], args.seeds, args.duration, REF_DT, "stage", 1e-6), ref)}
        for sampling in args.samplings:
            for dt in args.dts:
                label = f"{dt:g}" if sampling == "step" else f"{dt:g} {sampling}"
                rows[label] = compare(fly(model, CASES[name], args.seeds, args.duration, dt, sampling), ref)
        res["cases"][name] = rows
        for label, r in rows.items():
            print(f"{name:<15} {label:>10} {r['rms_az_mps2']:8.4f} {r['rms_az_change_pct']:7.3f} "
                  f"{r['rms_pitch_change_pct']:8.3f} {r['rms_height_change_pct']:7.3f} "
                  f"{r['rms_roll_change_pct']:7.3f} {r['az_diff_pct']:8.3f} {str(r['hull_contact_events']):>10} "
                  f"{r['cpu_s']:6.2f}", flush=True)
    if args.json is not None:
        args.json.write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
