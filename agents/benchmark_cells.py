"""The ``hydrofoil-benchmark`` grid: its cells, how a saved model is flown, and the runner (one cell, all cells)."""

from __future__ import annotations

import glob
import hashlib
import json
import os
import time
import warnings
from collections.abc import Callable, Iterable
from typing import Any

from baselines.sweep import CellFailure, SweepInterrupted
from hydrofoil_env.cli.options import DEFAULT_WARMUP_S, check_env_range, craft_file_sha256, resolve_craft_arg
from hydrofoil_env.cli.options import warmup_s as resolve_warmup
from hydrofoil_env.craft.craft_file import SHIPPED
from hydrofoil_env.craft.params import hydro_record, ref70, with_hydro
from hydrofoil_env.sea.core_view import SEA_RAMP_S
from hydrofoil_env.sea.spectra import SPECTRA
from hydrofoil_env.sim.core import PHYSICS_DT, SEA_SAMPLINGS
from hydrofoil_env.validation import check_choice, check_int, check_range

from . import seeds
from .checks import heading_deg as check_heading
from .checks import sea_state as check_sea_state

CONTROLLERS = ("model", "acs", "none")
"""Controllers of a benchmark: the learned model, the paper's ACS, trim controls held."""

SEAS = ("spectral", "shaped_noise")
ROW_METRICS = ("rms_accel_steering_mps2", "rms_pitch_deg", "rms_roll_deg", "rms_height_error_m")
CELL_KEYS = ("controller", "sea_state", "heading_deg", "seed")
RUN_END_KEYS = ("broaches", "hull_contacts", "terminated", "terminated_at_s", "termination_cause", "foilborne_s")


EVAL_DEFAULTS: dict[str, Any] = {"dt": PHYSICS_DT, "control_dt": 0.05, "n_components": 200, "sea_sampling": "step",
                                  "sea_ramp_s": SEA_RAMP_S, "hydro": None}
"""The evaluator's simulation settings, used when no model (or a model without metadata) sets them.

``hydro`` None is the craft's own foil-model options; :func:`make_cells` writes every cell's options
out in full (:func:`~hydrofoil_env.craft.params.hydro_record`), so a cell and its cache key say the
physics flown, and every controller of a grid flies the model's."""


def model_settings(model_path: str, control: str | None = None) -> dict[str, Any]:
    """How a saved model is flown, from its metadata (:func:`baselines.policy_io.read_policy_info`; nothing unpickled).

    Returns:
        ``sb3_control``, ``residual_scale``, ``acs_tuning`` (the model's cells) and ``dt``,
        ``control_dt``, ``n_components``, ``sea_sampling``, ``hydro`` (every cell; missing ones are the
        evaluator's defaults), plus ``policy_info`` (the :class:`~baselines.policy_io.PolicyInfo`).

    Raises:
        ValueError: for a path that is not a model, metadata that does not fit it, or no ``control``
            known (neither the metadata nor ``control`` says).
    """
    from baselines.policy_io import read_policy_info

    info = read_policy_info(model_path)
    kw = info.evaluate_kwargs()
    control = control or kw.get("sb3_control")
    if control is None:
        raise ValueError(f"--control is needed: nothing beside {model_path!r} (no metadata in the .zip, no "
                         "config.json) says how the model was trained")
    check_choice("--control", control, ("residual", "direct"))
    out = {"sb3_control": control, "residual_scale": float(kw.get("residual_scale", 0.25)),
           "acs_tuning": kw.get("acs_tuning", "default")}
    out.update({k: kw.get(k, v) for k, v in EVAL_DEFAULTS.items()})
    out["policy_info"] = info
    return out


def make_cells(*, model: str | None, sea_states: Iterable[int | str], headings: Iterable[float], n_seeds: int,
               duration_s: float, sea: str = "spectral", speed_kn: float = 40.0,
               warmup_s: float | None = DEFAULT_WARMUP_S, controllers: Iterable[str] = CONTROLLERS,
               control: str | None = None, seed_base: int = 0, spectrum: str = "neumann",
               dt: float | None = None, n_components: int | None = None,
               sea_sampling: str | None = None, craft: str | None = None,
               sea_ramp_s: float | None = None) -> list[dict[str, Any]]:
    """The benchmark grid as a list of JSON-able cells (sea state x heading x controller x seed).

    ``warmup_s`` None: the CLI default, min(10 s, duration / 5) (:func:`hydrofoil_env.cli.options.warmup_s`).
    ``dt``, ``n_components``, ``sea_sampling`` None: the model's (:func:`model_settings`), else the
    evaluator's (:data:`EVAL_DEFAULTS`); a given one that differs from the model's warns
    (:class:`~baselines.policy_io.PolicyEnvMismatchWarning`).
    ``craft``: a ``--craft`` value (a shipped name or a ``.toml`` file), read and validated here;
    None flies REF-70 and leaves the cells as they were.

    Raises:
        ValueError: naming the option, before any flight (a bad craft file:
            :class:`~hydrofoil_env.craft.craft_file.CraftFileError`).
    """
    check_choice("--sea", sea, SEAS)
    check_choice("--spectrum", spectrum, SPECTRA)
    check_range("--duration-s", duration_s, 20.0, 1e5, unit="s")
    warmup_s = resolve_warmup(warmup_s, duration_s)
    check_range("--warmup-s", warmup_s, 0.0, duration_s / 2, unit="s")
    check_env_range("--speed-kn", "speed_kn", speed_kn)
    craft_cell = _craft_cell(craft)
    seed_list = seeds.benchmark_seeds(n_seeds, seed_base)
    if dt is not None:
        check_range("--dt", dt, 1e-4, 0.05, unit="s")
    if n_components is not None:
        check_int("--n-components", n_components, 1, 5000)
    if sea_sampling is not None:
        check_choice("--sea-sampling", sea_sampling, SEA_SAMPLINGS)
    if sea_ramp_s is not None:
        check_range("--sea-ramp-s", sea_ramp_s, 0.0, 600.0, unit="s")
    controllers = list(controllers)
    for c in controllers:
        check_choice("--controllers", c, CONTROLLERS)
    if not controllers or len(set(controllers)) != len(controllers):
        raise ValueError(f"--controllers must be distinct names from {', '.join(CONTROLLERS)}, got {controllers}")
    states = [check_sea_state("--sea-states", s) for s in sea_states]
    hdgs = [check_heading("--headings", h) for h in headings]
    if not states or not hdgs:
        raise ValueError("--sea-states and --headings need at least one value each")
    if len(set(hdgs)) != len(hdgs):
        raise ValueError(f"--headings repeat a heading (in (-180, 180] they are {[f'{h:g}' for h in hdgs]})")
    settings: dict[str, Any] = {}
    fly = dict(EVAL_DEFAULTS)
    if "model" in controllers:
        if model is None or not (os.path.isfile(model) or os.path.isdir(model)):
            raise ValueError(f"--model must be the path of a saved SB3 model (.zip) or an RLlib checkpoint folder, "
                             f"got {model!r}")
        settings = model_settings(model, control)
        info = settings.pop("policy_info")
        fly = {k: settings.pop(k) for k in EVAL_DEFAULTS}
    given = {"dt": dt, "n_components": n_components, "sea_sampling": sea_sampling,
             "sea_ramp_s": None if sea_ramp_s is None else float(sea_ramp_s)}
    fly.update({k: v for k, v in given.items() if v is not None})
    if "model" in controllers:  # another craft (None: REF-70) keeps its own foil properties
        from baselines.policy_io import model_hydro

        fly["hydro"] = model_hydro(info, craft)
    # written out in full on the craft flown (None: the craft's own options)
    fly["hydro"] = hydro_record(with_hydro(resolve_craft_arg(craft) or ref70(), fly["hydro"]).hydro)
    steps = fly["control_dt"] / fly["dt"]
    if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
        raise ValueError(f"--dt {fly['dt']:g} s must divide the controller period {fly['control_dt']:g} s")
    if "model" in controllers:
        from baselines.policy_io import warn_mismatch

        flown = {"control": settings["sb3_control"], "residual_scale": settings["residual_scale"],
                 "physics_dt": fly["dt"], "agent_hz": 1.0 / fly["control_dt"], "n_components": fly["n_components"],
                 "sea_sampling": fly["sea_sampling"], "acs_tuning": settings["acs_tuning"], "hydro": fly["hydro"]}
        flown["craft"] = craft_cell["craft"] if craft_cell else "ref70"
        warn_mismatch(info, flown, where="evaluator")
    cells = []
    for ss in states:
        for hd in hdgs:
            for c in controllers:
                for sd in seed_list:
                    cell = {"controller": c, "sea_state": ss, "heading_deg": hd, "seed": sd, "sea": sea,
                            "spectrum": spectrum, "speed_kn": float(speed_kn), "duration_s": float(duration_s),
                            "warmup_s": float(warmup_s), **fly, **craft_cell}
                    if c == "model":
                        cell.update(model=os.path.abspath(model), **settings)
                    cells.append(cell)
    return cells


def _craft_cell(craft: str | None) -> dict[str, Any]:
    """The cell keys of a ``--craft`` value (validated here); ``{}`` for None (REF-70, the cells as before).

    ``craft`` is the shipped name or the file's absolute path; a file adds ``craft_sha256``.
    """
    if craft is None:
        return {}
    resolve_craft_arg(craft)  # read and validated before any flight
    if craft in SHIPPED:
        return {"craft": craft}
    return {"craft": os.path.abspath(os.path.expanduser(craft)), "craft_sha256": craft_file_sha256(craft)}


def _cell_craft(cell: dict[str, Any]) -> Any:
    """The craft a cell flies (its file read again in the worker and checked against the cell's SHA-256)."""
    sha = cell.get("craft_sha256")
    if sha is not None and craft_file_sha256(cell["craft"]) != sha:
        raise ValueError(f"--craft {cell['craft']}: the file changed after the benchmark started (SHA-256 differs)")
    return resolve_craft_arg(cell["craft"])


def run_cell(cell: dict[str, Any]) -> dict[str, Any]:
    """Fly one cell through ``baselines.evaluate.evaluate``; the cell's keys plus the run's metrics."""
    from baselines.evaluate import evaluate
    from baselines.policy_io import PolicyEnvMismatchWarning
    from hydrofoil_env.constants import DEG, KNOT

    c = cell["controller"]
    kw: dict[str, Any] = {}
    if c == "model":
        import torch

        torch.set_num_threads(1)  # a 64x64 MLP per 0.05 s step: extra threads only cost (2x wall time measured)
        kw = {"sb3_control": cell["sb3_control"], "residual_scale": cell["residual_scale"],
              "acs_tuning": cell["acs_tuning"]}
    t0 = time.process_time()
    for k, default in (("spectrum", "neumann"), *EVAL_DEFAULTS.items()):  # cells of an older cache lack them
        kw[k] = cell.get(k, default)
    if cell.get("craft") is not None:
        kw["craft"] = _cell_craft(cell)
    with warnings.catch_warnings():  # make_cells warned once for the whole grid
        warnings.simplefilter("ignore", PolicyEnvMismatchWarning)
        res = evaluate(cell["model"] if c == "model" else c, sea=cell["sea"], sea_state=cell["sea_state"],
                       heading=cell["heading_deg"] * DEG, speed=cell["speed_kn"] * KNOT,
                       duration=cell["duration_s"], warmup=cell["warmup_s"], seed=int(cell["seed"]), **kw)
    m = res.metrics
    out = {k: cell[k] for k in CELL_KEYS}
    out.update({k: m[k] for k in (*ROW_METRICS, *RUN_END_KEYS)})
    out["cpu_s"] = round(time.process_time() - t0, 3)
    return out


def _cell_key(cell: dict[str, Any]) -> str:
    h = hashlib.sha256(json.dumps(cell, sort_keys=True).encode())
    if cell["controller"] == "model":
        model = cell["model"]
        files = sorted(glob.glob(os.path.join(model, "**", "module_state*"), recursive=True)) if os.path.isdir(
            model) else [model]
        for name in files:
            with open(name, "rb") as f:
                h.update(hashlib.sha256(f.read()).digest())
    return h.hexdigest()[:24]


def run_cells(cells: list[dict[str, Any]], *, map_fn: Callable = map,
              cache_dir: str | None = None) -> list[dict[str, Any]]:
    """Results of every cell, in the cells' order.

    ``map_fn``: ``map``, or an ordered map such as the one of :func:`baselines.sweep.sweep_map`
    (which also draws the progress bar).

    ``cache_dir``: reuse / store each cell's result there (keyed by the cell and the model file's hash).

    Raises:
        SweepInterrupted: when ``map_fn`` was interrupted (Ctrl-C / SIGTERM), with every cell's
            result in the grid's order (cached ones included, None where a cell did not finish);
            the finished cells are cached first.
    """
    from .atomic import write_json_atomic

    results: list[dict[str, Any] | None] = [None] * len(cells)
    todo = []
    for i, c in enumerate(cells):
        path = os.path.join(cache_dir, _cell_key(c) + ".json") if cache_dir else None
        if path and os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                results[i] = json.load(f)
        else:
            todo.append(i)
    try:
        done = map_fn(run_cell, [cells[i] for i in todo])
    except SweepInterrupted as exc:  # keep (and cache) what finished, in the grid's slots
        for i, r in zip(todo, exc.results, strict=True):
            results[i] = r
            if cache_dir and r is not None and not isinstance(r, CellFailure):
                write_json_atomic(os.path.join(cache_dir, _cell_key(cells[i]) + ".json"), r)
        raise SweepInterrupted(results, exc) from None
    for i, r in zip(todo, done, strict=True):
        results[i] = r
        if cache_dir and not isinstance(r, CellFailure):
            write_json_atomic(os.path.join(cache_dir, _cell_key(cells[i]) + ".json"), r)
    return results  # type: ignore[return-value]
