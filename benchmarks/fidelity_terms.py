"""Unsteady foil terms, every combination (issue 18 item 2): the paper case and small regular head waves.

Terms (``HydroParams``): the unsteady lift (``quasi_steady``, ``sears``: one Sears filter on every angle
change, ``theodorsen_sears``: Sears on the orbital gust, Theodorsen on the motion), the downwash transport
delay and the wave inertia force. For each combination:

* the paper case (upper SS4, Neumann, shaped-noise sea, 40 kn, head sea, dt 0.01 s, ``baselines.paper``)
  over ``--seeds`` with the ACS's ``--tunings``: RMS steering-station acceleration [ft/s^2] against the
  paper's 3.54, its spectrum peak [Hz] (paper: about 0.4 Hz), RMS pitch [deg] against 1.04 and its peak,
  terminations, broaches and hull contacts;
* regular head waves (ACS, 0.5 ft amplitude, 40 kn, ``--lengths-ft``): the fundamental of the steering
  acceleration, heave and pitch per unit wave amplitude at the encounter frequency (transfer functions).

    python benchmarks/fidelity_terms.py --json benchmarks/results/paper/fidelity_terms.json [--workers 2]
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

PAPER_ACCEL_FTPS2 = 3.54
PAPER_PITCH_DEG = 1.04
LIFT = ("quasi_steady", "sears", "theodorsen_sears")


def combos() -> list[dict]:
    """Every combination of the three terms (quasi-steady first)."""
    return [{"unsteady_lift": u, "downwash_delay": d, "wave_inertia": w}
            for u, d, w in itertools.product(LIFT, (False, True), (False, True))]


def label(c: dict) -> str:
    parts = [{"quasi_steady": "qs", "sears": "sears", "theodorsen_sears": "theo+sears"}[c["unsteady_lift"]]]
    parts += ["delay"] if c["downwash_delay"] else []
    parts += ["inertia"] if c["wave_inertia"] else []
    return "+".join(parts)


def _craft(c: dict):
    from hydrofoil_env.craft import ref70
    from hydrofoil_env.craft.params import HydroParams

    return dataclasses.replace(ref70(), hydro=HydroParams(**c))


def paper_run(job: tuple) -> dict:
    """One paper-case flight of combination ``c`` (a worker job)."""
    from baselines.evaluate import evaluate
    from hydrofoil_env.constants import KNOT

    c, tuning, seed, duration = job
    t0 = time.perf_counter()
    r = evaluate("acs", sea="shaped_noise", spectrum="neumann", sea_state="upper-4", heading=0.0, speed=40.0 * KNOT,
                 duration=duration, seed=seed, acs_tuning=tuning, dt=0.01, craft=_craft(c))
    m = r.metrics
    keys = ("rms_accel_steering_ftps2", "accel_peak_hz", "rms_pitch_deg", "pitch_peak_hz", "broaches",
            "hull_contacts", "termination_cause", "terminated_at_s", "foilborne_s")
    return {"terms": label(c), **c, "tuning": tuning, "seed": seed, **{k: m.get(k) for k in keys},
            "wall_s": time.perf_counter() - t0}


def regular_run(job: tuple) -> dict:
    """ACS in one small regular head wave: fundamentals per unit amplitude of a_z, heave and pitch."""
    from baselines.evaluate import evaluate
    from hydrofoil_env.constants import FOOT, KNOT
    from hydrofoil_env.sea.encounter import encounter_frequency

    c, length_ft, amp_ft = job
    lam = length_ft * FOOT
    omega = math.sqrt(9.80665 * 2 * math.pi / lam)
    f_e = abs(float(encounter_frequency(np.array([omega]), 40.0 * KNOT, 0.0)[0])) / (2 * math.pi)
    n_per = 12
    dur = 20.0 + (n_per + 2) / f_e
    r = evaluate("acs", sea="regular", wave_height=2 * amp_ft * FOOT, wave_length=lam, heading=0.0,
                 speed=40.0 * KNOT, duration=dur, warmup=20.0, dt=0.01, craft=_craft(c))
    trj = r.trajectory
    n = int(round(n_per / f_e / trj.dt))
    t = trj.t[-n:]
    e = np.exp(-2j * math.pi * f_e * t)
    amp = amp_ft * FOOT

    def fundamental(y):
        return 2 * np.mean((y - y.mean()) * e) / amp

    az = fundamental(trj.sensors[0, -n:, 6])
    heave = fundamental(-trj.x[0, -n:, 2])
    pitch = fundamental(np.degrees(trj.x[0, -n:, 4]))
    return {"terms": label(c), **c, "length_ft": length_ft, "f_e_hz": f_e,
            "accel_mps2_per_m": abs(az), "accel_phase_deg": math.degrees(np.angle(az)),
            "heave_m_per_m": abs(heave), "heave_phase_deg": math.degrees(np.angle(heave)),
            "pitch_deg_per_m": abs(pitch), "pitch_phase_deg": math.degrees(np.angle(pitch)),
            "termination_cause": r.metrics.get("termination_cause")}


def _map(fn, jobs, workers):
    if workers <= 1:
        return [fn(j) for j in jobs]
    with ProcessPoolExecutor(workers) as ex:
        return list(ex.map(fn, jobs))


def summarise(runs: list[dict]) -> list[dict]:
    """Per (terms, tuning): means over seeds, peaks per seed, terminations, broaches, contacts."""
    out = []
    order = [label(c) for c in combos()]
    keys = sorted({(r["terms"], r["tuning"]) for r in runs}, key=lambda k: (k[1], order.index(k[0])))
    for terms, tuning in keys:
        rs = [r for r in runs if r["terms"] == terms and r["tuning"] == tuning]
        a = np.array([r["rms_accel_steering_ftps2"] for r in rs])
        out.append({"terms": terms, "tuning": tuning, "seeds": [r["seed"] for r in rs],
                    "rms_accel_ftps2": float(a.mean()),
                    "accel_vs_paper_pct": float(100 * (a.mean() / PAPER_ACCEL_FTPS2 - 1)),
                    "accel_peak_hz": [r["accel_peak_hz"] for r in rs],
                    "peaks_in_0.3_0.5_hz": sum(0.3 <= r["accel_peak_hz"] <= 0.5 for r in rs),
                    "rms_pitch_deg": float(np.mean([r["rms_pitch_deg"] for r in rs])),
                    "pitch_peak_hz": [r["pitch_peak_hz"] for r in rs],
                    "terminated": sum(r["termination_cause"] is not None for r in rs),
                    "broaches": sum(r["broaches"] for r in rs), "hull_contacts": sum(r["hull_contacts"] for r in rs)})
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6])
    p.add_argument("--duration-s", type=float, default=600.0)
    p.add_argument("--tunings", nargs="+", default=["default", "paper"], choices=["default", "paper"])
    p.add_argument("--lengths-ft", type=float, nargs="+", default=[75.0, 150.0, 300.0, 600.0])
    p.add_argument("--amp-ft", type=float, default=0.5)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    cs = combos()
    runs = _map(paper_run, [(c, tun, s, a.duration_s) for tun in a.tunings for c in cs for s in a.seeds], a.workers)
    reg = _map(regular_run, [(c, lam, a.amp_ft) for c in cs for lam in a.lengths_ft], a.workers)
    summary = summarise(runs)
    print(f"Paper case (upper SS4, shaped noise, 40 kn, head, dt 0.01 s, {a.duration_s:g} s, seeds {a.seeds}); "
          f"paper: {PAPER_ACCEL_FTPS2} ft/s^2, peak ~0.4 Hz, pitch {PAPER_PITCH_DEG} deg")
    print("| tuning | terms | RMS a_z [ft/s^2] (vs paper) | a_z peaks in 0.3-0.5 Hz | a_z peak per seed [Hz] | "
          "RMS pitch [deg] | pitch peak per seed [Hz] | terminated | broaches | hull contacts |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for s in summary:
        print(f"| {s['tuning']} | {s['terms']} | {s['rms_accel_ftps2']:.2f} ({s['accel_vs_paper_pct']:+.0f} %) | "
              f"{s['peaks_in_0.3_0.5_hz']}/{len(s['seeds'])} | {', '.join(f'{x:.2f}' for x in s['accel_peak_hz'])} | "
              f"{s['rms_pitch_deg']:.2f} | {', '.join(f'{x:.2f}' for x in s['pitch_peak_hz'])} | "
              f"{s['terminated']}/{len(s['seeds'])} | {s['broaches']} | {s['hull_contacts']} |")
    print(f"\nRegular head waves, ACS, {a.amp_ft:g} ft amplitude, 40 kn: per unit wave amplitude "
          "(a_z [m/s^2/m], heave [m/m], pitch [deg/m]); change vs quasi-steady [dB]")
    base = {r["length_ft"]: r for r in reg if r["terms"] == "qs"}
    print("| terms | " + " | ".join(f"{lam:g} ft ({base[lam]['f_e_hz']:.2f} Hz) a_z / heave / pitch"
                                    for lam in a.lengths_ft) + " |")
    print("|---|" + "---|" * len(a.lengths_ft))
    for c in cs:
        cells = []
        for lam in a.lengths_ft:
            r = next(x for x in reg if x["terms"] == label(c) and x["length_ft"] == lam)
            b = base[lam]
            db = [20 * math.log10(r[k] / b[k]) for k in ("accel_mps2_per_m", "heave_m_per_m", "pitch_deg_per_m")]
            cells.append(f"{r['accel_mps2_per_m']:.2f} / {r['heave_m_per_m']:.3f} / {r['pitch_deg_per_m']:.3f} "
                         f"({db[0]:+.1f} / {db[1]:+.1f} / {db[2]:+.1f} dB)")
        print(f"| {label(c)} | " + " | ".join(cells) + " |")
    wall = time.perf_counter() - t0
    print(f"\n{len(runs)} paper runs and {len(reg)} regular runs in {wall:.0f} s wall ({a.workers} workers)")
    if a.json:
        from baselines.cli_eval import _jsonable

        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump(_jsonable({"command": sys.argv, "summary": summary, "paper_runs": runs, "regular": reg,
                                 "wall_s": wall}), fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
