"""Measured variance and PSD errors of each random sea generator per heading (the README's sea table).

    python benchmarks/sea_table.py --json out/sea_table.json

Runs ``hydrofoil-sea`` (upper sea state 4, Neumann, 40 kn, 1800 s at dt 0.01 s, seed 1) for each
generator and heading and prints a markdown table.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from hydrofoil_env.cli.sea import _jsonable, build_parser, run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", default=None)
    ap.add_argument("--duration-s", type=float, default=1800.0)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--headings", type=float, nargs="+", default=[0.0, 45.0, 90.0, 135.0, 180.0])
    args = ap.parse_args()
    rows = []
    print("| generator | heading [deg] | m0 target [m^2] | m0 realised [m^2] | variance error [%] | "
          "PSD max abs error over 90 % band, 12 log bins [dB] | same, 0.03 Hz bands [dB] | band [Hz] | "
          "w vs elevation phase [deg] | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for gen in ("shaped_noise", "spectral"):
        for hd in args.headings:
            argv = ["--generator", gen, "--heading-deg", str(hd), "--duration-s", str(args.duration_s),
                    "--dt", str(args.dt), "--seed", str(args.seed)]
            t0 = time.perf_counter()
            try:
                res = run(build_parser().parse_args(argv))
            except ValueError as exc:
                print(f"| {gen} | {hd:g} | refused: {exc} | | | | | | | |")
                rows.append({"generator": gen, "heading_deg": hd, "error": str(exc)})
                continue
            wall = time.perf_counter() - t0
            ph = np.asarray(res["w_vs_elevation_phase_deg"])
            print(f"| {gen} | {hd:g} | {res['m0_target_m2']:.4f} | {res['m0_realised_m2']:.4f} | "
                  f"{res['variance_error_pct']:+.2f} | {res['psd_max_error_db']:.2f} | "
                  f"{res['psd_max_error_db_fine']:.2f} | "
                  f"{res['band_hz'][0]:.3f}-{res['band_hz'][1]:.3f} | {ph.min():+.0f}..{ph.max():+.0f} | {wall:.1f} |")
            rows.append(_jsonable(res))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"rows": rows}, fh, indent=2)


if __name__ == "__main__":
    main()
