"""``hydrofoil-sea``: generate the sea seen by a point moving at a speed and heading, and check it.

Example (the paper's Fig 5 case)::

    hydrofoil-sea --generator shaped_noise --spectrum neumann --sea-state upper-4 \
        --speed-kn 40 --heading-deg 0 --duration-s 1800 --dt 0.01 --seed 1 --json sea.json --plot fig5.png

The output files (``--json``, ``--csv``, ``--plot``) are checked before the sea is generated
(:mod:`hydrofoil_env.cli.paths`: parent folders created; an unwritable one is a usage error, exit
2). Headings are the env's (:data:`hydrofoil_env.cli.options.HEADING_DEG_RANGE`). The speed of the
observation point may be anything in [0, 70] kn: no craft flies here, so no trim limits it (0 kn is
a fixed wave probe).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time

import numpy as np

from ..analysis.sea_check import expected_w_phase_deg, random_sea_check
from ..constants import DEG, FOOT, KNOT
from ..sea.factory import make_sea, make_spectrum_from_selectors
from ..sea.sea_states import sea_state_names
from ..sea.spectra import SPECTRA
from ..sea.spectral import BINNINGS
from .interrupt import exit_code, sigterm_raises
from .options import HelpFormatter, check_env_range, range_text
from .paths import check_output_file, usage_error


def build_parser() -> argparse.ArgumentParser:
    """Argument parser (units in the option names)."""
    p = argparse.ArgumentParser(
        prog="hydrofoil-sea",
        description="Generate a sea (paper eqs 1-16) as seen by a point moving at a speed and heading, "
        "and check its variance, encounter spectrum and orbital-velocity phases against the target.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--generator", default="shaped_noise", choices=["regular", "shaped_noise", "spectral"],
                   help="sea generator")
    p.add_argument("--spectrum", default="neumann", choices=list(SPECTRA) + ["pm", "bretschneider"],
                   help="wave spectrum of the random seas")
    sel = p.add_mutually_exclusive_group()
    sel.add_argument("--sea-state", default=None, choices=sea_state_names(), metavar="SEA_STATE",
                     help=f"preset, one of {', '.join(sea_state_names())} (default: upper-4)")
    sel.add_argument("--hs-m", type=float, default=None, help="significant wave height [m]")
    sel.add_argument("--wind-speed-kn", type=float, default=None, help="Neumann wind speed [kn]")
    p.add_argument("--tp-s", type=float, default=None, help="modal period for ittc/jonswap [s]")
    p.add_argument("--wave-height-ft", type=float, default=5.0, help="regular wave height [ft]")
    p.add_argument("--wave-length-ft", type=float, default=75.0, help="regular wave length [ft]")
    p.add_argument("--speed-kn", type=float, default=40.0, help="speed of the observation point [kn], 0 to 70")
    p.add_argument("--heading-deg", type=float, default=0.0,
                   help=f"wave heading, {range_text('heading_deg')}: 0 = head sea, 180 = following")
    p.add_argument("--duration-s", type=float, default=1800.0, help="record length [s]")
    p.add_argument("--dt", type=float, default=0.01, help="sample step [s]")
    p.add_argument("--seed", type=int, default=1, help="random seed")
    p.add_argument("--depth-m", type=float, default=1.9, help="depth of the orbital velocity below the point [m]")
    p.add_argument("--n-components", type=int, default=200, help="components of the spectral sea")
    p.add_argument("--spectral-binning", default="encounter", choices=list(BINNINGS),
                   help="frequency bins of the spectral sea: dense in encounter frequency at --speed-kn and "
                   "--heading-deg (default), or the earlier earth-frame equal_energy / equal_width bins")
    p.add_argument("--json", default=None, help="write results as JSON here (parent folders are created)")
    p.add_argument("--csv", default=None, help="write t_s,elevation_m,u_mps,w_mps here")
    p.add_argument("--plot", default=None, help="write the target vs realised spectrum PNG here (Fig 5)")
    return p


def _validate(args: argparse.Namespace) -> None:
    if not (math.isfinite(args.duration_s) and args.duration_s > 0):
        raise ValueError(f"--duration-s must be > 0, got {args.duration_s}")
    if not (math.isfinite(args.dt) and args.dt > 0):
        raise ValueError(f"--dt must be > 0, got {args.dt}")
    if args.duration_s / args.dt < 256:
        raise ValueError("--duration-s / --dt must give at least 256 samples")
    if args.duration_s / args.dt > 5e7:
        raise ValueError("--duration-s / --dt must give at most 5e7 samples")
    if not (math.isfinite(args.speed_kn) and 0 <= args.speed_kn <= 70):
        raise ValueError(f"--speed-kn must be in [0, 70] kn, got {args.speed_kn}")
    check_env_range("--heading-deg", "heading_deg", args.heading_deg)
    if not (math.isfinite(args.depth_m) and 0 <= args.depth_m <= 50):
        raise ValueError(f"--depth-m must be in [0, 50] m, got {args.depth_m}")
    if args.seed < 0:
        raise ValueError(f"--seed must be >= 0, got {args.seed}")
    if args.wind_speed_kn is not None and not (math.isfinite(args.wind_speed_kn) and 0 <= args.wind_speed_kn <= 55):
        raise ValueError(f"--wind-speed-kn must be in [0, 55] kn (Neumann Hs <= 30 m), got {args.wind_speed_kn}")


def _first_craft(series: dict[str, np.ndarray], duration: float, dt: float) -> dict[str, np.ndarray]:
    """Row 0 of (n, T) series, cut to round(duration / dt) samples, with only t, elevation, u, w."""
    m = int(round(duration / dt))
    out = {}
    for key in ("t", "elevation", "u", "w"):
        v = np.asarray(series[key])
        out[key] = (v[0] if v.ndim == 2 else v)[:m]
    return out


def run(args: argparse.Namespace) -> dict:
    """Generate and check the sea; return the JSON-able result (with the series under ``_series``)."""
    _validate(args)
    speed = args.speed_kn * KNOT
    heading = args.heading_deg * DEG
    rng = np.random.default_rng(args.seed)
    started = time.perf_counter()
    result: dict = {
        "generator": args.generator,
        "speed_kn": args.speed_kn,
        "heading_deg": args.heading_deg,
        "duration_s": args.duration_s,
        "dt_s": args.dt,
        "seed": args.seed,
        "depth_m": args.depth_m,
    }
    if args.generator == "regular":
        sea = make_sea("regular", rng=rng, speed=speed, heading=heading,
                       wave_height=args.wave_height_ft * FOOT, wave_length=args.wave_length_ft * FOOT)
        series = _first_craft(sea.track(args.duration_s, args.dt, speed=speed, depth=args.depth_m),
                              args.duration_s, args.dt)
        zeta = series["elevation"]
        m0_target = (sea.wave_height / 2.0) ** 2 / 2.0
        f_e = abs(sea.encounter_frequency(speed)) / (2 * math.pi)
        spec = np.abs(np.fft.rfft(zeta - zeta.mean()))
        f_peak = np.fft.rfftfreq(zeta.size, args.dt)[int(np.argmax(spec))]
        result.update(
            spectrum=None, sea_state=None, hs_m=None, wind_speed_kn=None,
            wave_height_ft=args.wave_height_ft, wave_length_ft=args.wave_length_ft,
            m0_target_m2=m0_target, m0_realised_m2=float(np.var(zeta)),
            variance_error_pct=100.0 * (float(np.var(zeta)) / m0_target - 1.0),
            psd_max_error_db=None, band_hz=[f_e, f_e],
            encounter_frequency_hz=f_e, realised_peak_hz=float(f_peak),
        )
    else:
        wind = None if args.wind_speed_kn is None else args.wind_speed_kn * KNOT
        spectrum = make_spectrum_from_selectors(args.spectrum, sea_state=args.sea_state, hs=args.hs_m,
                                                wind_speed=wind, tp=args.tp_s)
        sea = make_sea(args.generator, rng=rng, speed=speed, heading=heading, spectrum=spectrum,
                       dt=args.dt, depth=args.depth_m, n_components=args.n_components,
                       spectral_binning=args.spectral_binning)
        if args.generator == "shaped_noise":
            series = sea.generate(args.duration_s)
        else:
            series = sea.track(args.duration_s, args.dt, speed=speed, depth=args.depth_m)
        series = _first_craft(series, args.duration_s, args.dt)
        check = random_sea_check(series, spectrum, speed=speed, heading=heading, dt=args.dt)
        welch = check.pop("welch", None)
        if args.generator == "spectral":
            result["spectral_binning"] = args.spectral_binning
            result["n_components"] = args.n_components
        result.update(
            spectrum=spectrum.kind,
            sea_state=args.sea_state if (args.hs_m is None and args.wind_speed_kn is None) else None,
            hs_m=spectrum.hs,
            tp_s=spectrum.tp,
            wind_speed_kn=(spectrum.wind_speed / KNOT) if spectrum.kind == "neumann" else None,
            expected_w_phase_deg=expected_w_phase_deg(spectrum, speed, heading),
            **check,
        )
        if result["sea_state"] is None and args.hs_m is None and args.wind_speed_kn is None:
            result["sea_state"] = "upper-4"
        result["_welch"] = welch
    result["wall_time_s"] = time.perf_counter() - started
    result["_series"] = series
    return result


def _table(result: dict) -> str:
    rows = [
        ("generator", result["generator"]),
        ("spectrum", result.get("spectrum")),
        ("Hs [m]", result.get("hs_m")),
        ("Neumann wind [kn]", result.get("wind_speed_kn")),
        ("speed [kn] / heading [deg]", f"{result['speed_kn']:g} / {result['heading_deg']:g}"),
        ("m0 target [m^2]", result["m0_target_m2"]),
        ("m0 realised [m^2]", result["m0_realised_m2"]),
        ("variance error [%]", result["variance_error_pct"]),
        ("PSD max |error| over band [dB]", result.get("psd_max_error_db")),
        ("PSD max |error|, 0.03 Hz bands [dB]", result.get("psd_max_error_db_fine")),
        ("90 % energy band [Hz]", "{:.3f} - {:.3f}".format(*result["band_hz"])),
    ]
    if result.get("w_vs_elevation_phase_deg"):
        ph = np.asarray(result["w_vs_elevation_phase_deg"])
        rows.append(("w vs elevation phase [deg]", f"{ph.min():+.1f} .. {ph.max():+.1f}"))
        ph = np.asarray(result["u_vs_w_phase_deg"])
        rows.append(("u vs w phase [deg]", f"{ph.min():+.1f} .. {ph.max():+.1f}"))
    if result.get("encounter_frequency_hz") is not None:
        rows.append(("encounter frequency [Hz]", result["encounter_frequency_hz"]))
    width = max(len(r[0]) for r in rows)
    out = []
    for name, val in rows:
        text = f"{val:.4g}" if isinstance(val, float) else str(val)
        out.append(f"{name:<{width}}  {text}")
    return "\n".join(out)


def _plot(result: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    welch = result.get("_welch")
    fig, ax = plt.subplots(figsize=(7, 4))
    if welch is None:
        series = result["_series"]
        from ..analysis.spectral import welch_psd

        f, p = welch_psd(series["elevation"], result["dt_s"])
        ax.semilogy(f, p, label="realised (Welch)")
    else:
        ax.plot(welch["f_hz"], welch["psd"], label="realised (Welch)")
        ax.plot(welch["f_hz"], welch["target"], "k--", label="target encounter spectrum")
    lo, hi = result["band_hz"]
    ax.axvspan(lo, hi, color="0.9", label="90 % energy band")
    ax.set_xlim(0, max(2.0, 1.5 * hi))
    ax.set_xlabel("encounter frequency [Hz]")
    ax.set_ylabel("wave elevation PSD [m$^2$/Hz]")
    ax.set_title(f"{result['generator']} sea, {result.get('spectrum')} Hs {result.get('hs_m') or 0:.2f} m, "
                 f"{result['speed_kn']:g} kn, heading {result['heading_deg']:g} deg")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items() if not k.startswith("_")}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def check_outputs(args: argparse.Namespace) -> None:
    """``--json``, ``--csv`` and ``--plot`` writable (parents created), before the sea is generated.

    Raises:
        ValueError: naming the option (:class:`~hydrofoil_env.cli.paths.OutputPathError`).
    """
    for flag, path in (("--json", args.json), ("--csv", args.csv), ("--plot", args.plot)):
        if path is not None:
            check_output_file(flag, path)


def main(argv: list[str] | None = None) -> int:
    """Console entry point (2: bad option or output path; 130 / 143: stopped by Ctrl-C / SIGTERM)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        _validate(args)
        check_outputs(args)
    except ValueError as exc:
        usage_error(parser, exc)
    with sigterm_raises():
        try:
            result = run(args)
        except ValueError as exc:
            parser.error(str(exc))
        except KeyboardInterrupt as exc:
            print("hydrofoil-sea: interrupted, nothing written", file=sys.stderr)
            return exit_code(exc)
    print(_table(result))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(_jsonable(result), fh, indent=2)
    if args.csv:
        s = result["_series"]
        with open(args.csv, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["t_s", "elevation_m", "u_mps", "w_mps"])
            for row in zip(s["t"], s["elevation"], s["u"], s["w"], strict=True):
                w.writerow([f"{v:.6g}" for v in row])
    if args.plot:
        _plot(result, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
