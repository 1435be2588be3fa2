"""Linear superposition against the random-sea simulation: the paper case and a broaching case.

Runs :func:`baselines.superpose.superpose` (the ``hydrofoil-superpose`` code path) for

* ``paper``: ACS, upper sea state 4 (Neumann), head sea, 40 kn, seed 1 (Figs 8-10), and
* ``broaching``: a higher sea (default upper sea state 5, the default ACS), where the foils
  broach, so the flags and the size of the error there show (the paper's Fig 9). In this model
  a broach deep enough to be seen ends in a lost flight within the 600-s run (no foilborne
  broaching case was found in upper SS4-5 with the default ACS, Hs 2.6-3.1 m or a higher ride
  height), so that case is flagged throughout,
* unless ``--skip-linear``, ``linear`` (shaped-noise sea) and ``linear_spectral`` (earth-frame
  spectral sea): a milder sea (``--linear-sea-state``, default sea state 3) where the closed loop
  stays linear. The spectral sea has the regular waves' exact kinematics, so there the
  cross-spectral and the discrete H must agree.

Each case takes about a minute (600-s random run + the batched regular-wave runs).

It prints the comparison table of each case and the headline numbers: max |error| below 1 Hz
per response (points not flagged), the cross-spectral vs discrete agreement where the coherence
exceeds 0.9, and the broached points. It writes everything as JSON (``--json``) and, with
``--plots DIR``, the Figs 8-10-style PNGs per case.

Usage::

    python benchmarks/superposition_case.py [--json OUT.json] [--plots DIR] [--duration-s 600]
        [--markdown OUT.md] [--seed 1 2 ...] [--broach-sea-state upper-5] [--broach-gain NAME=VALUE]
        [--linear-sea-state 3] [--skip-linear]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.superpose import plot_superposition, superpose, table  # noqa: E402
from hydrofoil_env.constants import KNOT  # noqa: E402


def _headline(name: str, doc: dict) -> list[str]:
    rs = doc["random_sea"]
    g = doc["meta"].get("acs_gains")
    lines = [f"## {name}: {doc['meta']['sea_state']} ({doc['meta']['sea']}), {doc['meta']['controller']}"
             f"{' ' + str(g) if g else ''}, "
             f"{doc['meta']['speed_kn']:.0f} kn, heading {doc['meta']['heading_deg']:.0f} deg, seed "
             f"{doc['meta']['seed']} (random run: broach onsets {rs['broach_events_per_foil']}, hull contacts "
             f"{rs['hull_contacts']}, flight lost {rs['terminated']}, RMS accel {rs['rms_accel_steering_ftps2']:.2f} "
             f"ft/s^2, RMS pitch {rs['rms_pitch_deg']:.2f} deg)", "",
             "| response | max abs error < 1 Hz, unflagged [dB] | same, small-signal (paper) method [dB] "
             "| incl. flagged [dB] | broached points: max abs error [dB] | H1 vs discrete, coherence > 0.9 [dB] "
             "| same, regular waves of the eq 16 model [dB] | unflagged points < 1 Hz |",
             "|---|---|---|---|---|---|---|---|"]
    lin = doc["meta"].get("linearisation") or {}
    small = lin.get("small_signal_max_abs_error_db_below_1hz", {})
    e16 = doc.get("eq16_kinematics") or {}

    def f(v):
        return "-" if v is None else f"{v:.2f}"

    for r, s in doc["responses"].items():
        n_ok = sum(1 for p in s["points"]
                   if p["f_hz"] < 1.0 and not (p["broached"] or p["hull_contact"] or p["low_wave_energy"]))
        lines.append(f"| {r} | {f(s['max_abs_error_db_below_1hz'])} | {f(small.get(r))} | "
                     f"{f(s['max_abs_error_db_below_1hz_all'])} | "
                     f"{f(s['max_abs_error_db_broached'])} | {f(s['max_abs_h1_vs_discrete_db_coherent'])} | "
                     f"{f(e16.get(r, {}).get('max_abs_h1_vs_discrete_db_coherent'))} | "
                     f"{n_ok} / {s['n_points_below_1hz']} |")
    if lin.get("method") == "statistical":
        lines += ["", f"Statistical linearisation: sigma_h predicted {lin['sigma_h_predicted_m']:.3f} m from the "
                  f"regular-wave runs (random run {lin['sigma_h_random_run_m']:.3f} m); trough ramp -> "
                  f"k_trough_lin {lin['k_trough_lin_per_s2']:.3f} 1/s^2."]
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", default=None, help="write all cases here")
    p.add_argument("--plots", default=None, help="folder for the PNGs (one sub-folder per case)")
    p.add_argument("--markdown", default=None, help="write the headline tables here (README material)")
    p.add_argument("--duration-s", type=float, default=600.0, help="random-sea record length [s]")
    p.add_argument("--seed", type=int, nargs="+", default=[1], help="seed(s) of the paper case (the others: the first)")
    p.add_argument("--broach-sea-state", default="upper-5", help="sea state of the broaching case")
    p.add_argument("--broach-gain", action="append", default=None, metavar="NAME=VALUE",
                   help="ACS gain of the broaching case (repeatable; default none: the default ACS)")
    p.add_argument("--linear-sea-state", default="3", help="sea state of the linear case")
    p.add_argument("--skip-linear", action="store_true", help="run only the paper and broaching cases")
    p.add_argument("--wave-psd", default="target", choices=["target", "measured"])
    a = p.parse_args(argv)
    gains = {k: float(v) for k, _, v in (g.partition("=") for g in (a.broach_gain or []))} or None
    seed0 = a.seed[0]
    cases = {("paper" if k == 0 else f"paper_seed{sd}"): dict(sea_state="upper-4", seed=sd)
             for k, sd in enumerate(a.seed)}
    cases["broaching"] = dict(sea_state=a.broach_sea_state, acs_gains=gains, seed=seed0)
    if not a.skip_linear:
        cases["linear"] = dict(sea_state=a.linear_sea_state, seed=seed0)
        cases["linear_spectral"] = dict(sea_state=a.linear_sea_state, sea="spectral", seed=seed0)
    out, md = {}, []
    for name, kw in cases.items():
        t0 = time.perf_counter()
        res = superpose("acs", heading=0.0, speed=40.0 * KNOT, duration=a.duration_s,
                        wave_psd=a.wave_psd, **kw)
        doc = res["json"]
        print(f"# case {name} ({time.perf_counter() - t0:.0f} s)")
        print(table(doc))
        print()
        if a.plots:
            plot_superposition(res, str(Path(a.plots) / name))
        out[name] = doc
        md += _headline(name, doc) + [""]
    print("\n".join(md))
    if a.markdown:
        with open(a.markdown, "w") as fh:
            fh.write("# Linear superposition vs random-sea simulation (benchmarks/superposition_case.py)\n\n"
                     + "\n".join(md) + "\n")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
