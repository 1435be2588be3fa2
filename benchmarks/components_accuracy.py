"""How many spectral-sea components the closed-loop statistics need: ACS flights at several counts.

The ACS (default tuning, 20 Hz) flies the REF-70 at 40 kn through spectral Neumann seas of
``--components`` components each (the env's realisation: the default encounter bins; the stored
``benchmarks/results/speed/components_accuracy_step.json`` predates them: equal-energy bins), one craft per seed,
with the env's physics step and sea sampling. Per count: the mean over seeds of the RMS
steering-station vertical acceleration, RMS pitch and RMS bow-height error after a 5 s warm-up over
the seeds that kept flying (crashes counted apart, see ``_stats``), with the standard error of the
mean (the seed-to-seed spread), and the pooled Welch spectrum of the acceleration compared with
that of the largest count (max |dB| difference of the third-octave band powers over the band holding
0.5-99.5 % of the reference's acceleration variance). Differences smaller than the combined standard
error are sampling noise, not a bias of the count.

Usage::

    python benchmarks/components_accuracy.py [--json OUT.json] [--components 64 100 200 400]
        [--seeds 1 2 ... 24] [--duration 300] [--case upper-4_head] [--sea-sampling step]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.signal import welch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from physics_dt_accuracy import CASES, CONTROL_DT, fly  # noqa: E402

from hydrofoil_env.craft import build_model, ref70  # noqa: E402
from hydrofoil_env.sim.core import PHYSICS_DT, SEA_SAMPLINGS  # noqa: E402


def _stats(run: dict) -> dict:
    """Mean RMS over the seeds that kept flying and their standard error; the rest are counted as crashed.

    A crash (flight lost, the hull slamming on) is a rare event here (about one seed in 24 per
    300 s in upper sea state 4) that multiplies that seed's RMS acceleration by ~10: a seed whose
    RMS acceleration exceeds twice the median of the seeds is counted, not averaged.
    """
    rms_az = np.sqrt(np.mean(np.square(run["az"]), axis=1))
    ok = rms_az <= 2.0 * np.median(rms_az)
    out: dict = {"crashed_seeds": int(np.sum(~ok)), "rms_az_median": float(np.median(rms_az))}
    for key in ("az", "pitch", "height"):
        per_seed = np.sqrt(np.mean(np.square(run[key][ok]), axis=1))
        out[f"rms_{key}_mean"] = float(per_seed.mean())
        out[f"rms_{key}_sem"] = float(per_seed.std(ddof=1) / np.sqrt(per_seed.size))
    f, p = welch(run["az"][ok], fs=1.0 / CONTROL_DT, nperseg=512, axis=1)
    out["_spectrum"] = (f, p.mean(axis=0))
    out["hull_contact_events"] = int(np.sum(run["hull_events"]))
    return out


def _bands(f: np.ndarray, p: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Power of the spectrum p(f) in each band [edges[b], edges[b + 1])."""
    return np.array([p[(f >= a) & (f < b)].sum() for a, b in zip(edges[:-1], edges[1:], strict=True)])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--components", type=int, nargs="+", default=[64, 100, 200, 400])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 25)))
    ap.add_argument("--duration", type=float, default=300.0)
    ap.add_argument("--case", default="upper-4_head", choices=list(CASES))
    ap.add_argument("--dt", type=float, default=PHYSICS_DT)
    ap.add_argument("--sea-sampling", default="step", choices=SEA_SAMPLINGS)
    args = ap.parse_args(argv)
    if len(args.seeds) < 2:
        ap.error("--seeds needs at least two seeds (the standard error)")
    model = build_model(ref70())
    runs = {n: _stats(fly(model, CASES[args.case], args.seeds, args.duration, args.dt, args.sea_sampling,
                          n_components=n)) for n in sorted(args.components)}
    n_ref = max(runs)
    f, p_ref = runs[n_ref]["_spectrum"]
    c = np.cumsum(p_ref) / p_ref.sum()
    lo, hi = f[np.searchsorted(c, 0.005)], f[np.searchsorted(c, 0.995)]
    edges = lo * 2.0 ** (np.arange(0, 3 * np.log2(hi / lo) + 1) / 3.0)  # third-octave bands over the band
    edges[-1] = hi
    res = {"case": args.case, "seeds": args.seeds, "duration_s": args.duration, "dt_s": args.dt,
           "sea_sampling": args.sea_sampling, "reference_components": n_ref,
           "band_hz": [float(lo), float(hi)], "third_octave_bands": len(edges) - 1, "counts": {}}
    print(f"{'N':>5} {'rms az':>8} {'+-sem':>7} {'d az%':>7} {'z':>6} {'rms pitch deg':>13} {'rms h m':>8} "
          f"{'band max|dB|':>12} {'crashed':>7}")
    ref = runs[n_ref]
    for n, r in runs.items():
        _, p = r.pop("_spectrum")
        r["az_band_power_max_abs_db"] = float(np.max(np.abs(10 * np.log10(_bands(f, p, edges) /
                                                                          _bands(f, p_ref, edges)))))
        d = r["rms_az_mean"] - ref["rms_az_mean"]
        se = np.hypot(r["rms_az_sem"], ref["rms_az_sem"])
        r["rms_az_change_pct"] = 100.0 * d / ref["rms_az_mean"]
        r["rms_az_change_z"] = float(d / se) if n != n_ref else 0.0
        res["counts"][str(n)] = r
        print(f"{n:5d} {r['rms_az_mean']:8.4f} {r['rms_az_sem']:7.4f} {r['rms_az_change_pct']:7.2f} "
              f"{r['rms_az_change_z']:6.2f} {np.degrees(r['rms_pitch_mean']):13.4f} {r['rms_height_mean']:8.4f} "
              f"{r['az_band_power_max_abs_db']:12.2f} {r['crashed_seeds']:7d}", flush=True)
    if args.json is not None:
        args.json.write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
