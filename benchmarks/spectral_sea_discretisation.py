"""Spectral-sea discretisations at 0.03 Hz resolution: the encounter bins against the earlier equal-energy bins.

    python benchmarks/spectral_sea_discretisation.py --json benchmarks/results/sea/spectral_discretisation.json

Upper sea state 4 (Neumann), a point moving at 40 kn at each heading, 30-min records at dt 0.05 s,
the sea realisations ``hydrofoil-eval`` draws for seeds 1-6 (``SeedSequence(seed).spawn(2)[0]``),
with ``hydrofoil-eval``'s 200 components and the env's 100. Per heading, scheme and count, the
worst and the median over the seeds of:

* ``welch 0.03 Hz``: max |dB| of the band-averaged Welch PSD (segments of 1/8 record) against the
  target encounter spectrum in consecutive 0.03 Hz bands over the band holding 90 % of the
  encounter energy (:func:`hydrofoil_env.analysis.sea_check.linear_band_db_errors`, the number
  ``hydrofoil-sea`` now reports);
* ``lines 0.03 Hz``: the same bands on the exact line energies a_i^2 / 2 at their encounter
  frequencies (:func:`hydrofoil_env.analysis.sea_check.line_band_db_errors`; no Welch smoothing
  or scatter: the stricter, deterministic measure), over the bands that hold a component, and the
  most bands with none in one seed;
* ``log bins``: the earlier check (12 log bins over the same band);
* ``m4``: error of the realised acceleration moment sum omega_e^4 a_i^2 / 2 over the encounter band
  holding 99.9 % of m0 against the target's m4 over that band (beyond it m4 is undefined for a
  Neumann head sea: S_e falls only as omega_e^-3.5);
* ``variance``: error of the record's variance and of the line variance sum a_i^2 / 2 against m0
  (the record's scatters by a few % at 90-135 deg, where the encounter periods are long).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydrofoil_env.analysis.sea_check import line_band_db_errors, linear_band_db_errors  # noqa: E402
from hydrofoil_env.analysis.spectral import band_db_errors, welch_psd  # noqa: E402
from hydrofoil_env.constants import DEG, KNOT  # noqa: E402
from hydrofoil_env.sea.encounter import band_holding, encounter_frequency, encounter_psd_hz  # noqa: E402
from hydrofoil_env.sea.factory import make_spectrum_from_selectors  # noqa: E402
from hydrofoil_env.sea.spectral import SpectralSea, encounter_bins  # noqa: E402

SPEED = 40.0 * KNOT  # [m/s]
DT = 0.05  # [s]
DEPTH = 1.9  # [m]
SCHEMES = ("equal_energy", "encounter")


def one(spectrum, heading: float, scheme: str, n_comp: int, seed: int, duration: float) -> dict:
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(2)[0])
    sea = SpectralSea(spectrum, heading=heading, speed=SPEED, rng=rng, n_components=n_comp, binning=scheme)
    ref = encounter_bins(spectrum, speed=SPEED, heading=heading, n_components=n_comp)
    tr = sea.track(duration, DT, speed=SPEED, depth=DEPTH)
    f, p = welch_psd(tr["elevation"], DT)
    target = encounter_psd_hz(spectrum, f, SPEED, heading)
    band = band_holding(f, target, 0.9)
    band = (max(band[0], float(f[1])), band[1])
    _, fine = linear_band_db_errors(f, p, target, band)
    _, logb = band_db_errors(f, p, target, band, 12)
    band90 = tuple(x / (2.0 * math.pi) for x in ref.band90_e)
    lines = line_band_db_errors(sea.omega[0], sea.amp[0], spectrum, speed=SPEED, heading=heading, band_hz=band90)
    w_e = np.abs(encounter_frequency(sea.omega[0], SPEED, heading))
    inside = (w_e >= ref.band_e[0]) & (w_e <= ref.band_e[1])
    m4 = float(np.sum(w_e[inside] ** 4 * 0.5 * sea.amp[0, inside] ** 2))
    return {
        "welch_fine_db": float(np.max(np.abs(fine))),
        "welch_fine_worst_band_hz": float(band[0] + 0.03 * (np.argmax(np.abs(fine)) + 0.5)),
        "lines_fine_db": float(np.max(np.abs(lines[lines > -100.0]))),
        "empty_bands": int(np.sum(lines < -100.0)),  # no component at all: excluded from lines_fine_db
        "log_bins_db": float(np.max(np.abs(logb))),
        "m4_error_pct": 100.0 * (m4 / ref.m4_band - 1.0),
        "variance_error_pct": 100.0 * (float(np.var(tr["elevation"])) / spectrum.m0_closed_form - 1.0),
        "line_variance_error_pct": 100.0 * (float(sea.m0_realised[0]) / spectrum.m0_closed_form - 1.0),
        "components_in_90pct_band": int(np.sum((w_e >= ref.band90_e[0]) & (w_e <= ref.band90_e[1]))),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", default=None, help="write the results here")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6])
    ap.add_argument("--headings", type=float, nargs="+", default=[0.0, 45.0, 90.0, 135.0, 180.0])
    ap.add_argument("--components", type=int, nargs="+", default=[200, 100])
    ap.add_argument("--duration-s", type=float, default=1800.0)
    args = ap.parse_args()
    spectrum = make_spectrum_from_selectors("neumann", sea_state="upper-4")
    started = time.perf_counter()
    rows = []
    print("| components | heading [deg] | scheme | welch 0.03 Hz max/median [dB] | lines 0.03 Hz max [dB] "
          "(+ empty bands) | log bins max [dB] | m4 error max abs [%] | variance error max abs, record / lines [%] |")
    print("|---|---|---|---|---|---|---|---|")
    for n_comp in args.components:
        for hd in args.headings:
            for scheme in SCHEMES:
                runs = [one(spectrum, hd * DEG, scheme, n_comp, s, args.duration_s) for s in args.seeds]
                col = {k: [r[k] for r in runs] for k in runs[0]}
                row = {"components": n_comp, "heading_deg": hd, "scheme": scheme, "seeds": args.seeds, "per_seed": col}
                rows.append(row)
                m4 = max(abs(x) for x in col["m4_error_pct"])
                var = max(abs(x) for x in col["variance_error_pct"])
                var_l = max(abs(x) for x in col["line_variance_error_pct"])
                print(f"| {n_comp} | {hd:g} | {scheme} | {max(col['welch_fine_db']):.2f} / "
                      f"{float(np.median(col['welch_fine_db'])):.2f} | {max(col['lines_fine_db']):.2f} "
                      f"(+ {max(col['empty_bands'])}) | {max(col['log_bins_db']):.2f} | {m4:.1f} | "
                      f"{var:.1f} / {var_l:.1f} |",
                      flush=True)
    wall = time.perf_counter() - started
    print(f"\nupper sea state 4 Neumann, 40 kn, {args.duration_s:g} s records at dt {DT} s, seeds {args.seeds}; "
          f"{wall:.0f} s wall")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        with open(args.json, "w") as fh:
            json.dump({"speed_kn": 40.0, "sea_state": "upper-4", "spectrum": "neumann", "duration_s": args.duration_s,
                       "dt_s": DT, "rows": rows, "wall_s": wall}, fh, indent=2)


if __name__ == "__main__":
    main()
