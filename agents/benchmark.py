"""``hydrofoil-benchmark``: a trained model against the ACS and ``none`` on the same fixed evaluation seeds.

Example::

    hydrofoil-benchmark --model agents/policies/ppo_residual_ss345/best_model.zip \
        --sea-states 2 3 4 5 6 --headings 0 90 180 --seeds 5 --duration-s 300 \
        --json bench.json --markdown bench.md --plot bench.png

Every (controller, sea state, heading, seed) is one *cell*; :func:`run_cell` flies it through
:func:`baselines.evaluate.evaluate` (the code path of ``hydrofoil-eval``) and returns its metrics,
so a pool or a cluster can map it over :func:`make_cells`' list. The seeds are
``agents.seeds.benchmark_seeds`` (2_000_000_000 + ``--seed-base`` + k): the same for every
controller, disjoint from every training and in-training evaluation seed; a new ``--seed-base``
gives fresh seeds.

Scoring is crash-aware. A run ends where the env would end the episode (the crash rule of
:mod:`hydrofoil_env.sim.termination`) and records ``terminated_at_s``, ``termination_cause`` and
``foilborne_s``; its statistics cover its foilborne time only. Per (controller, sea state,
heading) a row gives first the crash rate with its Wilson 95 % interval
(:func:`hydrofoil_env.analysis.operability.wilson_interval`), then the RMS vertical acceleration at
the steering station over the *surviving* runs: mean with a Student-t 95 % interval (none from
fewer than 2 survivors). ``improvement_over_acs_pct`` (positive = smoother ride) is given only
where the controller and the ACS both survive every seed; elsewhere it is null and the table says
"n/a (crashes)". Broaches and hull contacts are summed over every run's foilborne time.

How the model is flown comes from its metadata (:mod:`baselines.policy_io`, read before anything
is unpickled: a file that is not a model or a ``config.json`` that does not match it is a usage
error before any flight): control mode, residual scale and ACS tuning for the model's cells, and
the physics step, controller period, spectral components and sea sampling for **every**
controller's cells, so the ACS and ``none`` fly the same simulation as the model. ``--dt``,
``--n-components`` and ``--sea-sampling`` override them (the model then flies in an env it was not
trained in, and a ``PolicyEnvMismatchWarning`` lists the difference). Loading a model unpickles
parts of it, which can run code: benchmark only models you trust.

Headings may be given in (-180, 180] or [0, 360) deg; they are flown and reported in (-180, 180]
(270 is -90).

The output paths (``--json``, ``--markdown``, ``--plot``, ``--cache-dir``) are checked before the
first flight (:mod:`hydrofoil_env.cli.paths`: parent folders created; an unwritable one is a usage
error, exit 2). Ctrl-C or SIGTERM stops the grid: the runs finished so far go to ``--json`` (with
``"interrupted": true``; the table and the plot are not written) and to ``--cache-dir`` (so a
rerun continues), and the exit code is 130 / 143. ``--speed-kn`` and ``--headings`` are the
env's ranges (:mod:`hydrofoil_env.cli.options`, headings as above); ``--warmup-s`` defaults to min(10 s, a fifth of
``--duration-s``).

``--craft FILE_OR_NAME`` flies every controller on ``ref70_canard`` or your own craft file instead
of REF-70 (as in ``hydrofoil-eval``: read and validated before any flight, a bad file is exit 2 in
one line). Each cell carries the file's absolute path and SHA-256 (so ``--cache-dir`` never reuses a
run of an edited file, and a file changed during the run fails its cells); the JSON's ``meta``
records ``craft``, ``craft_name`` and ``craft_sha256``. A model trained on another craft warns
(``PolicyEnvMismatchWarning``).
"""

from __future__ import annotations

import argparse
import sys
import time

from baselines.sweep import CellFailure, SweepInterrupted, add_sweep_args, format_failures, sweep_map
from hydrofoil_env.cli.interrupt import exit_code, signal_name, sigterm_raises
from hydrofoil_env.cli.options import (
    HelpFormatter,
    add_craft_arg,
    craft_file_error,
    craft_record,
    range_text,
    resolve_craft_arg,
    warmup_help,
)
from hydrofoil_env.cli.paths import check_output_dir, check_output_file, usage_error
from hydrofoil_env.craft.craft_file import CraftFileError
from hydrofoil_env.sea.core_view import SEA_RAMP_S
from hydrofoil_env.sea.sea_states import sea_state_names
from hydrofoil_env.sea.spectra import SPECTRA
from hydrofoil_env.sim.core import PHYSICS_DT, SEA_SAMPLINGS

from . import seeds
from .benchmark_cells import (  # noqa: F401 - re-exported: the old import path
    CELL_KEYS,
    CONTROLLERS,
    EVAL_DEFAULTS,
    ROW_METRICS,
    RUN_END_KEYS,
    SEAS,
    _cell_craft,
    _cell_key,
    _craft_cell,
    make_cells,
    model_settings,
    run_cell,
    run_cells,
)
from .benchmark_report import markdown_table, plot_rows
from .benchmark_scoring import NA_CRASHES, aggregate, mean_ci  # noqa: F401 - re-exported: the old import path

__all__ = ["CONTROLLERS", "aggregate", "main", "make_cells", "markdown_table", "plot_rows", "run_cell", "run_cells"]


def build_parser() -> argparse.ArgumentParser:
    """The command-line parser."""
    p = argparse.ArgumentParser(prog="hydrofoil-benchmark", formatter_class=HelpFormatter,
                                description="A trained model vs the ACS and trim held (none) per sea state and "
                                            "heading, on fixed seeds: crash rate (Wilson 95 % interval), then RMS "
                                            "steering-station vertical acceleration over the runs that survived.",
                                epilog="Security: loading a model unpickles parts of it (as SB3 and RLlib do), which "
                                       "can run arbitrary code: benchmark only models from a source you trust. Its "
                                       "metadata (the .zip's hydrofoil_policy.json, config.json beside it) is read "
                                       "and checked as plain JSON first; a file that is not a model or a config.json "
                                       "that does not match it is refused before anything is unpickled or flown.")
    p.add_argument("--model", default=None,
                   help="saved SB3 model (.zip), e.g. RUN_DIR/best_model.zip, or an RLlib checkpoint folder "
                        "(unpickled: trusted files only, see below)")
    p.add_argument("--control", default=None, choices=["residual", "direct"],
                   help="how the model acts (default: from its metadata)")
    p.add_argument("--controllers", nargs="+", default=list(CONTROLLERS), choices=CONTROLLERS,
                   help="controllers to fly (distinct)")
    p.add_argument("--sea-states", nargs="+", default=["2", "3", "4", "5", "6"], choices=sea_state_names(),
                   metavar="SS", help=f"sea-state presets, each one of {', '.join(sea_state_names())}")
    p.add_argument("--headings", nargs="+", type=float, default=[0.0, 90.0, 180.0],
                   help="wave headings [deg] in (-180, 180] or [0, 360): 0 = head sea, 180 = following, "
                        "270 = -90 (reported in (-180, 180])")
    p.add_argument("--seeds", type=int, default=5, help="evaluation seeds per cell (2e9 + SEED_BASE + k, k < N)")
    p.add_argument("--seed-base", type=int, default=0,
                   help="offset of the benchmark seeds, 0 to 2^32 - 2e9 - N: a new base flies fresh seeds")
    p.add_argument("--duration-s", type=float, default=300.0, help="flight time per run [s]")
    p.add_argument("--warmup-s", type=float, default=None,
                   help=warmup_help().replace("must be below --duration-s", "at most half --duration-s"))
    p.add_argument("--sea", default="spectral", choices=SEAS, help="sea generator")
    p.add_argument("--spectrum", default="neumann", choices=list(SPECTRA), help="wave spectrum of the random seas")
    p.add_argument("--n-components", type=int, default=None,
                   help="components of the spectral sea, 1-5000 (default: the model's, else 200)")
    p.add_argument("--dt", type=float, default=None,
                   help=f"physics step [s] (default: the model's, else {PHYSICS_DT:g})")
    p.add_argument("--sea-sampling", default=None, choices=list(SEA_SAMPLINGS),
                   help="sea sampled every RK4 stage, step, or once per controller call (default: the model's, "
                        "else step)")
    p.add_argument("--sea-ramp-s", type=float, default=None,
                   help=f"ramp the sea in from calm over this time [s], 0-600 (default {SEA_RAMP_S:g})")
    p.add_argument("--speed-kn", type=float, default=40.0, help=f"speed [kn], {range_text('speed_kn')}")
    add_craft_arg(p)
    p.add_argument("--json", default=None,
                   help="write the rows (and every run) to this JSON file (parent folders are created)")
    p.add_argument("--markdown", default=None, help="write the table to this markdown file")
    p.add_argument("--plot", default=None, help="write the bar chart to this PNG")
    p.add_argument("--cache-dir", default=None, help="reuse / store each run's result in this folder")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_sweep_args(p)
    return p


def check_outputs(args: argparse.Namespace) -> None:
    """``--json``, ``--markdown``, ``--plot`` (parents created) and ``--cache-dir`` (created) writable.

    Raises:
        ValueError: naming the option (:class:`hydrofoil_env.cli.paths.OutputPathError`).
    """
    for flag, path in (("--json", args.json), ("--markdown", args.markdown), ("--plot", args.plot)):
        if path is not None:
            check_output_file(flag, path)
    if args.cache_dir is not None:
        check_output_dir("--cache-dir", args.cache_dir)


def main(argv: list[str] | None = None) -> int:
    """Console entry point (1: some runs failed; 130 / 143: stopped by Ctrl-C / SIGTERM, finished runs written)."""
    from .atomic import write_bytes_atomic, write_json_atomic

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        cells = make_cells(model=args.model, sea_states=args.sea_states, headings=args.headings, n_seeds=args.seeds,
                           duration_s=args.duration_s, sea=args.sea, speed_kn=args.speed_kn, warmup_s=args.warmup_s,
                           controllers=args.controllers, control=args.control, seed_base=args.seed_base,
                           spectrum=args.spectrum, dt=args.dt, n_components=args.n_components,
                           sea_sampling=args.sea_sampling, craft=args.craft, sea_ramp_s=args.sea_ramp_s)
        map_fn = sweep_map(args, progress=not args.no_progress, desc="hydrofoil-benchmark")
        check_outputs(args)
    except CraftFileError as exc:  # one line naming the file, the key, its unit and range
        craft_file_error(parser, exc)
    except ValueError as exc:
        usage_error(parser, exc)
    warmup = cells[0]["warmup_s"]
    t0 = time.time()
    stopped: SweepInterrupted | None = None
    with sigterm_raises():
        try:
            results = run_cells(cells, map_fn=map_fn, cache_dir=args.cache_dir)
        except SweepInterrupted as exc:
            stopped, results = exc, [r for r in exc.results if r is not None]
        except KeyboardInterrupt as exc:
            stopped, results = SweepInterrupted([None] * len(cells), exc), []
    wall = time.time() - t0
    report = format_failures(results)
    if report:
        print(report, file=sys.stderr)
    failed = [r for r in results if isinstance(r, CellFailure)]
    results = [r for r in results if not isinstance(r, CellFailure)]
    rows = aggregate(results)
    table = markdown_table(rows)
    print(table)
    print(f"\n{len(results)} of {len(cells)} runs of {args.duration_s:g} s in {wall:.0f} s wall", file=sys.stderr)
    meta = {"command": ["hydrofoil-benchmark"] + (sys.argv[1:] if argv is None else list(argv)),
            "model": args.model, "sea": args.sea, "speed_kn": args.speed_kn, "duration_s": args.duration_s,
            "warmup_s": warmup, "seed_base": args.seed_base, "seeds": seeds.benchmark_seeds(args.seeds, args.seed_base),
            "wall_s": round(wall, 1), "spectrum": args.spectrum,
            "flight": {k: cells[0][k] for k in EVAL_DEFAULTS},
            "scoring": "crash rate with a Wilson 95 % interval over all seeds; metrics over surviving runs only "
                       "(mean, Student-t 95 % interval, sample std ddof=1); improvement over the ACS only where "
                       "both survive every seed"}
    if args.craft is not None:
        meta.update(craft_record(args.craft, resolve_craft_arg(args.craft)),
                    craft_sha256=cells[0].get("craft_sha256"))
    if "model" in args.controllers:
        m_cell = next(c for c in cells if c["controller"] == "model")
        meta["model_settings"] = {k: m_cell[k] for k in ("sb3_control", "residual_scale", "acs_tuning")}
    if stopped is not None:
        meta["interruption"] = {"signal": signal_name(stopped), "runs_done": stopped.n_done,
                                "runs_total": len(cells)}
        if args.json:
            write_json_atomic(args.json, {"meta": meta, "interrupted": True, "rows": rows, "runs": results})
        where = f"; the finished runs are in {args.json}" if args.json else ""
        print(f"hydrofoil-benchmark: interrupted ({signal_name(stopped)}) after {stopped.n_done} of {len(cells)} "
              f"runs{where}", file=sys.stderr)
        return exit_code(stopped)
    if args.json:
        write_json_atomic(args.json, {"meta": meta, "rows": rows, "runs": results})
    if args.markdown:
        write_bytes_atomic(args.markdown, (table + "\n").encode())
    if args.plot:
        plot_rows(rows, args.plot)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
