"""``hydrofoil-eval``: fly a controller (the ACS, trim held, or a saved SB3 model) and report seakeeping.

Examples::

    hydrofoil-eval --controller acs --sea shaped_noise --spectrum neumann --sea-state upper-4 \
        --heading-deg 0 --speed-kn 40 --duration-s 600 --seed 1 --json out.json --plots figs/
    hydrofoil-eval --controller none --sea-state 3 4 upper-4 --heading-deg 0 90 180
    hydrofoil-eval --sea regular --wave-height-ft 5 --wave-length-ft 75 --turn-rate-dps 3 --duration-s 150

Lists given to ``--sea-state``, ``--heading-deg`` and ``--speed-kn`` run as a grid (progress bar),
one task per cell on ``--workers N`` processes (default all CPUs) or on Ray (``--backend ray``,
``--ray-address`` for an existing cluster; :mod:`baselines.sweep`). Each cell carries ``--seed``,
so the JSON is the same serially and in parallel. A cell that fails is reported on stderr and in
the JSON's ``failures`` (with its parameters) and the exit code is 1; the other cells still run.
The ACS runs at 20 Hz (``--control-dt-s 0.05``), the environment's default agent rate.

A saved model (``--controller PATH``) is flown as its metadata says (:mod:`baselines.policy_io`,
read and checked as plain JSON before anything is unpickled; a file that is not a model or a
``config.json`` that does not match it is a usage error, exit 2, before any flight): its control
mode (``--sb3-control``), residual scale and ACS tuning, and the physics step, controller period,
spectral components and sea sampling it was trained with are the defaults of ``--dt``,
``--control-dt-s``, ``--n-components`` and ``--sea-sampling``, and its foil-model options those of
``--hydro`` (each ``--hydro KEY=VALUE`` replaces one of them; on another ``--craft`` only the
options that choose the foil model are the model's). An option given that differs from
the model's warns with the difference (``PolicyEnvMismatchWarning``). Loading a model unpickles
parts of it (as SB3 and RLlib do), which can run arbitrary code: evaluate only models you trust.

``--craft FILE_OR_NAME`` flies ``ref70_canard`` or your own craft file (:mod:`hydrofoil_env.craft.craft_file`;
``hydrofoil-craft export`` / ``check``) instead of REF-70; a bad file is a usage error, exit 2, in one
line naming the key, its unit and range. ``--hydro KEY=VALUE ...`` replaces foil-model options of
the craft flown (``HydroParams`` fields; e.g. ``downwash_delay=false wave_inertia=false`` for the
quasi-steady foils of earlier releases), checked on that craft before any flight.

Speeds and headings are the Gymnasium env's ranges (:mod:`hydrofoil_env.cli.options`): the speeds
at which the craft trims foilborne and headings within +-180 deg; ``--warmup-s`` defaults to
min(10 s, a fifth of ``--duration-s``). The output paths (``--json``, ``--plots``)
are checked before the first flight (:mod:`hydrofoil_env.cli.paths`: parents created; an
unwritable path is a usage error, exit 2). Ctrl-C or SIGTERM stops the grid: the cells finished so
far are written to ``--json`` with ``"interrupted": true`` and the exit code is 130 (SIGINT) or
143 (SIGTERM).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import sys
from typing import Any

import numpy as np

from hydrofoil_env.cli.interrupt import exit_code, signal_name, sigterm_raises
from hydrofoil_env.cli.options import (
    HYDRO_HELP,
    HelpFormatter,
    add_craft_arg,
    check_env_range,
    craft_file_error,
    craft_record,
    parse_hydro_arg,
    range_text,
    resolve_craft_arg,
    warmup_help,
    warmup_s,
)
from hydrofoil_env.cli.paths import check_output_dir, check_output_file, usage_error
from hydrofoil_env.constants import DEG, FOOT, KNOT
from hydrofoil_env.control.acs import TUNINGS
from hydrofoil_env.craft.craft_file import CraftFileError
from hydrofoil_env.craft.params import CraftParams, hydro_record, ref70, with_hydro
from hydrofoil_env.sea.core_view import SEA_RAMP_S
from hydrofoil_env.sea.sea_states import sea_state_names
from hydrofoil_env.sea.spectra import SPECTRA
from hydrofoil_env.sim.core import PHYSICS_DT, SEA_SAMPLINGS

from .evaluate import METRIC_KEYS, EvalResult, evaluate
from .sweep import CellFailure, SweepInterrupted, add_sweep_args, format_failures, run_cells, validate_sweep_args

__all__ = ["build_parser", "evaluate_cell", "evaluate_cell_metrics", "main", "run_grid", "table"]


def build_parser() -> argparse.ArgumentParser:
    """Argument parser (units in the option names)."""
    p = argparse.ArgumentParser(
        prog="hydrofoil-eval",
        description="Fly a controller through a sea and report RMS/significant/peak accelerations, pitch, roll, "
        "heave, broaches, hull contacts, spectra peaks and MSI (paper Figs 2-7).",
        formatter_class=HelpFormatter,
        epilog="Security: a saved model is unpickled in part when it is loaded (as SB3 and RLlib do), which can run "
               "arbitrary code: evaluate only models from a source you trust. Its metadata (the .zip's "
               "hydrofoil_policy.json, config.json beside it) is read and checked as plain JSON first; a file that is "
               "not a model or a config.json that does not match it is refused before anything is unpickled or flown.",
    )
    p.add_argument("--controller", default="acs",
                   help="acs, none (trim controls held) or the path of a saved SB3 model (unpickled: trusted files "
                        "only, see below)")
    p.add_argument("--acs-tuning", default=None, choices=list(TUNINGS),
                   help="ACS gain set (default: a model's, else default)")
    p.add_argument("--sb3-control", default=None, choices=["direct", "residual"],
                   help="how a saved model's action is applied (default: from its metadata)")
    p.add_argument("--sea", default="shaped_noise", choices=["calm", "regular", "shaped_noise", "spectral"],
                   help="sea generator")
    p.add_argument("--spectrum", default="neumann", choices=list(SPECTRA) + ["pm", "bretschneider"],
                   help="wave spectrum of the random seas")
    p.add_argument("--sea-state", nargs="+", default=None, choices=sea_state_names(), metavar="SEA_STATE",
                   help=f"preset(s), one of {', '.join(sea_state_names())} (default: upper-4)")
    p.add_argument("--hs-m", type=float, default=None,
                   help=f"significant wave height [m], {range_text('hs_m')} (instead of --sea-state)")
    p.add_argument("--wind-speed-kn", type=float, default=None,
                   help=f"Neumann wind speed [kn], {range_text('wind_speed_kn')} (instead of --sea-state)")
    p.add_argument("--tp-s", type=float, default=None, help="modal period for ittc/jonswap [s]")
    p.add_argument("--wave-height-ft", type=float, default=5.0,
                   help=f"regular wave height [ft], {range_text('wave_height_ft')}")
    p.add_argument("--wave-length-ft", type=float, default=75.0,
                   help=f"regular wave length [ft], {range_text('wave_length_ft')}")
    p.add_argument("--heading-deg", type=float, nargs="+", default=[0.0],
                   help=f"wave heading(s) relative to the course, {range_text('heading_deg')}: 0 = head sea, "
                   "180 = following")
    p.add_argument("--speed-kn", type=float, nargs="+", default=[40.0],
                   help=f"speed(s) [kn], {range_text('speed_kn')} (where the craft trims foilborne)")
    p.add_argument("--duration-s", type=float, default=600.0, help="flight time [s]")
    p.add_argument("--warmup-s", type=float, default=None, help=warmup_help())
    p.add_argument("--sea-ramp-s", type=float, default=SEA_RAMP_S,
                   help=f"ramp the sea in from calm over this time [s], 0-600 (default {SEA_RAMP_S:g}; 0 = full sea "
                        "from t = 0)")
    p.add_argument("--dt", type=float, default=None,
                   help=f"physics step [s] (default: a model's, else {PHYSICS_DT:g})")
    p.add_argument("--control-dt-s", type=float, default=None,
                   help="controller period [s] (default: a model's, else 0.05 = 20 Hz)")
    p.add_argument("--turn-rate-dps", type=float, default=None, help="helm yaw-rate command [deg/s] (fixed helm)")
    p.add_argument("--turn-start-s", type=float, default=10.0, help="time the helm is put over [s]")
    p.add_argument("--seed", type=int, default=1, help="random seed (sea and sensor noise)")
    add_craft_arg(p)
    p.add_argument("--n-components", type=int, default=None,
                   help="components of the spectral sea (default: a model's, else 200)")
    p.add_argument("--sea-sampling", default=None, choices=list(SEA_SAMPLINGS),
                   help="sea sampled every RK4 stage, step, or once per controller call (default: a model's, "
                        "else step)")
    p.add_argument("--hydro", nargs="+", action="extend", default=None, metavar="KEY=VALUE", help=HYDRO_HELP)
    p.add_argument("--json", default=None, help="write {\"runs\": [...]} here (parent folders are created)")
    p.add_argument("--plots", default=None, help="write time-history and spectrum PNGs (Figs 2-7) into this folder")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_sweep_args(p)
    return p


EVAL_DEFAULTS: dict[str, Any] = {"acs_tuning": "default", "sb3_control": None, "residual_scale": 0.25,
                                 "dt": PHYSICS_DT, "control_dt_s": 0.05, "n_components": 200, "sea_sampling": "step",
                                 "hydro": None}
"""Defaults of the options a model's metadata can set (``sb3_control``: none, a model needs one; ``hydro``: the
craft's own foil-model options)."""


def resolve_model_settings(args: argparse.Namespace) -> Any:
    """Fill the options left at None from the model's metadata, else :data:`EVAL_DEFAULTS`; warn on a mismatch.

    Returns:
        The model's :class:`~baselines.policy_io.PolicyInfo` (None for ``acs`` / ``none``).

    Raises:
        ValueError: a path that is not a model, metadata that does not fit it (nothing unpickled),
            or no control mode known.
    """
    info = None
    known: dict[str, Any] = {}
    if args.controller not in ("acs", "none"):
        from .policy_io import model_hydro, read_policy_info

        info = read_policy_info(args.controller)
        known = info.evaluate_kwargs()
        known["control_dt_s"] = known.pop("control_dt", None)
    if known.get("hydro") is not None:  # the model's, on the craft flown; a given --hydro on top of them
        known["hydro"] = model_hydro(info, getattr(args, "craft", None))
        if getattr(args, "hydro", None) is not None:
            args.hydro = {**known["hydro"], **args.hydro}
    for key, default in EVAL_DEFAULTS.items():
        if getattr(args, key, None) is None:
            setattr(args, key, known.get(key) if known.get(key) is not None else default)
    if info is not None:
        if args.sb3_control is None:
            raise ValueError(f"--sb3-control is needed: nothing beside {args.controller!r} (no metadata in the .zip, "
                             "no config.json) says how the model was trained")
        from .policy_io import warn_mismatch

        warn_mismatch(info, _flown(args), where="evaluator")
    return info


def _flown(args: argparse.Namespace) -> dict[str, Any]:
    """The env settings a model is flown with (keys of :data:`baselines.policy_io.FLY_KEYS`)."""
    flown = {"control": args.sb3_control, "residual_scale": args.residual_scale, "physics_dt": args.dt,
             "agent_hz": 1.0 / args.control_dt_s, "n_components": args.n_components,
             "sea_sampling": args.sea_sampling, "acs_tuning": args.acs_tuning}
    flown["craft"] = args.craft if getattr(args, "craft", None) is not None else "ref70"  # what the grid flies
    craft = getattr(args, "craft_params", None) or resolve_craft_arg(getattr(args, "craft", None)) or ref70()
    flown["hydro"] = hydro_record(with_hydro(craft, args.hydro).hydro)
    return flown


def _validate(args: argparse.Namespace) -> None:
    def finite(name: str, v: float | None, lo: float, hi: float, unit: str) -> None:
        if v is not None and not (math.isfinite(v) and lo <= v <= hi):
            raise ValueError(f"--{name} must be in [{lo:g}, {hi:g}] {unit}, got {v}")

    finite("duration-s", args.duration_s, 1.0, 1e5, "s")
    finite("sea-ramp-s", getattr(args, "sea_ramp_s", SEA_RAMP_S), 0.0, 600.0, "s")
    args.warmup_s = warmup_s(args.warmup_s, args.duration_s)
    for key in ("dt", "control_dt_s", "n_components"):
        v = getattr(args, key)
        if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ValueError(f"--{key.replace('_', '-')} must be a finite number, got {v!r}")
    if args.controller not in ("acs", "none") and not (os.path.exists(args.controller)
                                                      or os.path.exists(args.controller + ".zip")):
        raise ValueError(f"--controller must be acs, none or the path of a saved SB3 model, got {args.controller!r}")
    if getattr(args, "craft", None) is not None:
        args.craft_params = resolve_craft_arg(args.craft)
    if not isinstance(getattr(args, "hydro", None), dict):
        args.hydro = parse_hydro_arg(getattr(args, "hydro", None))
        if args.hydro is not None:  # on the craft flown, not only on REF-70
            with_hydro(getattr(args, "craft_params", None) or ref70(), args.hydro, what="--hydro")
    resolve_model_settings(args)
    if not 1 <= args.n_components <= 5000:
        raise ValueError(f"--n-components must be an integer in [1, 5000], got {args.n_components}")
    finite("dt", args.dt, 1e-4, 0.05, "s")
    finite("control-dt-s", args.control_dt_s, args.dt, 1.0, "s")
    for v in args.speed_kn:
        check_env_range("--speed-kn", "speed_kn", v)
    for v in args.heading_deg:
        check_env_range("--heading-deg", "heading_deg", v)
    for flag, key, v in (("--hs-m", "hs_m", args.hs_m), ("--wind-speed-kn", "wind_speed_kn", args.wind_speed_kn),
                         ("--wave-height-ft", "wave_height_ft", args.wave_height_ft),
                         ("--wave-length-ft", "wave_length_ft", args.wave_length_ft)):
        if v is not None:
            check_env_range(flag, key, v)
    finite("turn-rate-dps", args.turn_rate_dps, -25.0, 25.0, "deg/s")
    if args.turn_rate_dps is not None:
        finite("turn-start-s", args.turn_start_s, 0.0, args.duration_s, "s")
    if args.seed < 0:
        raise ValueError(f"--seed must be >= 0, got {args.seed}")
    if args.sea_state is not None:
        names = sea_state_names()
        for s in args.sea_state:
            if s not in names:
                raise ValueError(f"--sea-state must be one of {', '.join(names)}, got {s!r}")
        if args.hs_m is not None or args.wind_speed_kn is not None:
            raise ValueError("--sea-state, --hs-m and --wind-speed-kn are exclusive")
    if args.hs_m is not None and args.wind_speed_kn is not None:
        raise ValueError("--hs-m and --wind-speed-kn are exclusive")


def _grid(args: argparse.Namespace) -> list[dict[str, Any]]:
    states = args.sea_state if args.sea_state is not None else [None]
    if args.sea in ("calm", "regular"):
        states = [None]
    warmup = warmup_s(args.warmup_s, args.duration_s)  # also for a namespace that skipped _validate
    o = {k: getattr(args, k, None) if getattr(args, k, None) is not None else d for k, d in EVAL_DEFAULTS.items()}
    out = []
    for ss, hd, sp in itertools.product(states, args.heading_deg, args.speed_kn):
        kw: dict[str, Any] = dict(
            controller=args.controller, sea=args.sea, spectrum=args.spectrum, sea_state=ss, hs=args.hs_m,
            wind_speed=None if args.wind_speed_kn is None else args.wind_speed_kn * KNOT, tp=args.tp_s,
            heading=hd * DEG, speed=sp * KNOT, duration=args.duration_s, dt=o["dt"], control_dt=o["control_dt_s"],
            seed=args.seed, acs_tuning=o["acs_tuning"], warmup=warmup, n_components=o["n_components"],
            turn_rate=None if args.turn_rate_dps is None else args.turn_rate_dps * DEG, turn_start=args.turn_start_s,
            sb3_control=o["sb3_control"] or "direct", sea_sampling=o["sea_sampling"],
            residual_scale=o["residual_scale"], sea_ramp_s=getattr(args, "sea_ramp_s", SEA_RAMP_S),
        )
        if getattr(args, "craft", None) is not None:  # only when asked: the default cells are unchanged
            kw["craft"] = getattr(args, "craft_params", None) or resolve_craft_arg(args.craft)
        if o["hydro"] is not None:
            kw["hydro"] = o["hydro"]
        if args.sea == "regular":
            kw.update(wave_height=args.wave_height_ft * FOOT, wave_length=args.wave_length_ft * FOOT)
        out.append(kw)
    return out


def evaluate_cell(kw: dict[str, Any]) -> EvalResult:
    """One grid cell: :func:`~baselines.evaluate.evaluate` with the cell's keywords (a sweep task)."""
    return evaluate(**kw)


def evaluate_cell_metrics(kw: dict[str, Any]) -> dict[str, Any]:
    """One grid cell's metrics only (no trajectory to ship back from a worker)."""
    return evaluate(**kw).metrics


def cell_label(kw: dict[str, Any]) -> str:
    """A grid cell's parameters in the CLI's units (for failure reports)."""
    parts = [f"sea_state={kw.get('sea_state')}", f"heading_deg={kw['heading'] / DEG:g}",
             f"speed_kn={kw['speed'] / KNOT:g}", f"seed={kw['seed']}", f"controller={kw['controller']}"]
    return "(" + ", ".join(parts) + ")"


def run_grid(grids: list[dict[str, Any]], *, progress: bool = True, workers: int | None = 1, backend: str = "local",
             ray_address: str | None = None, metrics_only: bool = False) -> list[EvalResult | dict | CellFailure]:
    """Evaluate every run of a grid (keyword dicts of :func:`baselines.evaluate.evaluate`), in the grid's order.

    Args:
        grids: One keyword dict per cell.
        progress: Progress bar across cells.
        workers: Parallel workers (1 = serial here; None = all CPUs); see :func:`baselines.sweep.run_cells`.
        backend: ``"local"`` or ``"ray"``.
        ray_address: Existing Ray cluster (``ray`` backend).
        metrics_only: Return each cell's metrics dict instead of the :class:`EvalResult`.

    Returns:
        Per cell an :class:`EvalResult` (or its metrics), or a :class:`~baselines.sweep.CellFailure`.
    """
    fn = evaluate_cell_metrics if metrics_only else evaluate_cell
    return run_cells(fn, grids, workers=workers, backend=backend, ray_address=ray_address, progress=progress,
                     desc="hydrofoil-eval")


_TABLE_COLS = (
    ("controller", "ctrl", "{}"), ("sea_state", "SS", "{}"), ("heading_deg", "hdg", "{:.0f}"),
    ("speed_kn", "kn", "{:.0f}"), ("rms_accel_steering_ftps2", "a_rms ft/s2", "{:.2f}"),
    ("sig_accel_steering_g", "a_1/3 g", "{:.3f}"), ("max_accel_steering_g", "a_max g", "{:.3f}"),
    ("accel_peak_hz", "a_pk Hz", "{:.2f}"), ("rms_pitch_deg", "pitch deg", "{:.2f}"),
    ("pitch_peak_hz", "th_pk Hz", "{:.2f}"), ("rms_roll_deg", "roll deg", "{:.2f}"),
    ("rms_heave_m", "heave m", "{:.2f}"), ("broaches", "broach", "{}"), ("hull_contacts", "hull", "{}"),
    ("msi_2h_pct", "MSI %", "{:.1f}"), ("terminated", "term", "{}"),
)


def table(runs: list[dict[str, Any]]) -> str:
    """Human-readable table of run metrics."""
    def fmt(v: Any, f: str) -> str:
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return "-"
        try:
            return f.format(v)
        except (ValueError, TypeError):
            return str(v)

    head = [c[1] for c in _TABLE_COLS]
    rows = [[fmt(r.get(k), f) for k, _, f in _TABLE_COLS] for r in runs]
    w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    lines = ["  ".join(h.rjust(w[i]) for i, h in enumerate(head))]
    lines += ["  ".join(c.rjust(w[i]) for i, c in enumerate(r)) for r in rows]
    return "\n".join(lines)


_PAPER_ROWS = (("rms_accel_steering_ftps2", "RMS acceleration, steering station [ft/s^2]", "{:.2f}"),
               ("accel_peak_hz", "acceleration spectrum peak [Hz]", "{:.2f}"),
               ("max_accel_steering_g", "peak acceleration [g]", "{:.2f}"),
               ("rms_pitch_deg", "RMS pitch [deg]", "{:.2f}"),
               ("pitch_peak_hz", "pitch spectrum peak [Hz]", "{:.2f}"))
_PAPER_KEYS = {"rms_accel_steering_ftps2": "rms_accel_steering_ftps2", "accel_peak_hz": "accel_centre_hz",
               "max_accel_steering_g": "peak_accel_g", "rms_pitch_deg": "rms_pitch_deg",
               "pitch_peak_hz": "pitch_centre_hz"}


def is_paper_case(run: dict[str, Any]) -> bool:
    """The paper's random-sea condition: ACS, Neumann upper sea state 4, 40 kn, head sea, a random sea."""
    return (run.get("controller") == "acs" and run.get("spectrum") == "neumann" and run.get("sea_state") == "upper-4"
            and run.get("sea") in ("shaped_noise", "spectral") and abs(float(run.get("speed_kn", 0)) - 40.0) < 0.05
            and abs(float(run.get("heading_deg", 99))) < 0.05 and not run.get("turn_rate_dps"))


def paper_comparison(run: dict[str, Any]) -> str:
    """This run beside the paper's numbers (:data:`baselines.paper.PAPER`), with the run's flight status."""
    from .paper import PAPER

    lines = ["paper case (Neumann upper sea state 4, 40 kn, head sea)     this run   paper"]
    for k, label, f in _PAPER_ROWS:
        v = run.get(k)
        mine = "-" if v is None or not math.isfinite(float(v)) else f.format(v)
        lines.append(f"  {label:<56s} {mine:>8s} {f.format(PAPER[_PAPER_KEYS[k]]):>7s}")
    if run.get("terminated"):
        lines.append(f"  flight lost: {run.get('termination_cause')} at {run.get('terminated_at_s'):.1f} s of "
                     f"{run.get('duration_s'):g} s; the statistics cover the foilborne time after the warm-up")
    lines.append(f"  hull contacts {run.get('hull_contacts')}, broaches {run.get('broaches')} (seed {run.get('seed')})")
    return "\n".join(lines)


def _jsonable(obj: Any) -> Any:
    """Strict-JSON copy: str keys, NumPy scalars and arrays as Python, NaN/inf as None (all the JSON writers)."""
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if obj is None or isinstance(obj, (str, int, float, bool)):
        return obj
    if isinstance(obj, CraftParams):  # a --craft file's parameters in a failed cell's record: its name
        return obj.name
    return repr(obj)


def write_json(path: str, runs: list[dict[str, Any]], *, failures: list[dict[str, Any]] | None = None,
               interrupted: dict[str, Any] | None = None) -> None:
    """Write ``{"runs": [...]}`` (and ``"failures": [...]`` when some cells failed).

    ``interrupted`` (a stopped grid): ``"interrupted": true`` and this dict under
    ``"interruption"`` (signal, cells done / total) are added; ``runs`` holds the finished cells.
    """
    missing = [k for k in METRIC_KEYS if any(k not in r for r in runs)]
    if missing:
        raise RuntimeError(f"runs miss the keys {missing}")
    doc: dict[str, Any] = {"runs": _jsonable(runs)}
    if failures:
        doc["failures"] = _jsonable(failures)
    if interrupted is not None:
        doc["interrupted"] = True
        doc["interruption"] = _jsonable(interrupted)
    with open(path, "w") as fh:
        json.dump(doc, fh, indent=2)


def check_outputs(args: argparse.Namespace) -> None:
    """``--json`` and ``--plots`` writable (parents / the folder created), before any flight.

    Raises:
        ValueError: naming the option (:class:`hydrofoil_env.cli.paths.OutputPathError`).
    """
    if args.json is not None:
        check_output_file("--json", args.json)
    if args.plots is not None:
        check_output_dir("--plots", args.plots)


def main(argv: list[str] | None = None) -> int:
    """Console entry point.

    Exit status: 0 every cell ran; 1 some cells failed (reported on stderr); 2 a bad option or output
    path; 130 / 143 stopped by Ctrl-C / SIGTERM (the finished cells written).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        _validate(args)
        validate_sweep_args(args)
        grids = _grid(args)
        check_outputs(args)
    except CraftFileError as exc:  # one line naming the file, the key, its unit and range
        craft_file_error(parser, exc)
    except ValueError as exc:
        usage_error(parser, exc)
    stopped: SweepInterrupted | None = None
    with sigterm_raises():
        try:
            results = run_grid(grids, progress=not args.no_progress, workers=args.workers, backend=args.backend,
                               ray_address=args.ray_address, metrics_only=not args.plots)
        except SweepInterrupted as exc:
            stopped, results = exc, [r for r in exc.results if r is not None]
        except KeyboardInterrupt as exc:  # stopped outside the cells (no result finished)
            stopped, results = SweepInterrupted([None] * len(grids), exc), []
    ok = [r for r in results if not isinstance(r, CellFailure)]
    bad = [r for r in results if isinstance(r, CellFailure)]
    runs = [r if isinstance(r, dict) else r.metrics for r in ok]
    if args.craft is not None:
        runs = [{**craft_record(args.craft, args.craft_params), **r} for r in runs]  # the run's acs_design wins
    if runs:
        print(table(runs))
        for r in runs:
            if is_paper_case(r) and args.craft in (None, "ref70"):
                print(paper_comparison(r))
    if bad:
        print(f"hydrofoil-eval: {format_failures(results, cell_label)}", file=sys.stderr)
    info = None
    if stopped is not None:
        info = {"signal": signal_name(stopped), "cells_done": stopped.n_done, "cells_total": len(grids)}
    if args.json:
        write_json(args.json, runs, failures=[f.as_dict(cell_label) for f in bad], interrupted=info)
    if stopped is not None:
        where = f"; the finished cells are in {args.json}" if args.json else ""
        print(f"hydrofoil-eval: interrupted ({info['signal']}) after {stopped.n_done} of {len(grids)} cells{where}",
              file=sys.stderr)
        return exit_code(stopped)
    if args.plots:
        from .plots import plot_run

        for i, r in enumerate(results):
            if not isinstance(r, CellFailure):
                plot_run(r, args.plots, tag="" if len(results) == 1 else f"_{i:02d}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
