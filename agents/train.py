"""``hydrofoil-train``: train a Seakeeping controller with stable-baselines3 on the native batched env.

Example (the shipped policy's command is in ``agents/policies/*/README.md``)::

    hydrofoil-train --algo ppo --control residual --sea-state 4 --randomize-sea-states 3 4 5 \
        --timesteps 1000000 --n-envs 16 --seed 0 --out runs/ppo_residual

The run directory gets ``config.json`` (exact config, hyperparameters, seeds, versions, git
commit, and under ``"policy"`` the settings a model must be flown with: control mode, residual
scale, physics step, agent rate, spectral components, sea sampling, observation layout version;
:mod:`baselines.policy_io`, which also stores them in every saved ``.zip``), ``run_state.json``
(steps done, wall time per segment), ``checkpoint.zip`` (written
atomically every ``--checkpoint-freq`` steps and at the end), ``best_model.zip`` (best mean return
on the held-out evaluation seeds), ``final_model.zip``, ``evaluations.json``, ``monitor/`` (episode
returns), ``tb/`` (TensorBoard: ``tensorboard --logdir RUN_DIR/tb``) and ``training_curve.png``.
``--resume RUN_DIR`` continues a stopped run from its checkpoint with the step count carried on
(optionally to a larger ``--timesteps`` total). Seeds: :mod:`agents.seeds`.

``--out`` (and the ``--resume`` folder) is checked first, before the hyperparameters are built
(:func:`hydrofoil_env.cli.paths.check_output_dir`: not a file, writable or creatable; the folder
itself is made once every option is valid). Ctrl-C or SIGTERM stops training with a checkpoint and
``run_state.json`` (``"interrupted": true`` in its segment); the exit code is 130 (Ctrl-C) or 143
(SIGTERM).

``--craft FILE_OR_NAME`` trains on ``ref70_canard`` or your own craft file instead of REF-70 (read
and validated first, as in ``hydrofoil-eval``; a bad file is exit 2 in one line). The env kwarg
``craft`` is the shipped name or the file's absolute path, and ``config.json`` records under
``"craft"`` the value given, the craft's name and, for a file, its path, SHA-256 and full text; the
policy metadata (``config.json``'s ``"policy"`` and every saved ``.zip``) records the path with its
name and SHA-256 (``"craft_file"``). ``--resume`` refuses a run whose craft file changed since.
"""

from __future__ import annotations

import argparse
import datetime
import os
import signal
import subprocess
import sys
import threading
import time
from typing import Any

from hydrofoil_env.cli.interrupt import Terminated, exit_code, interrupt_in
from hydrofoil_env.cli.options import add_craft_arg, craft_file_error, craft_file_sha256, resolve_craft_arg
from hydrofoil_env.cli.paths import check_output_dir, usage_error
from hydrofoil_env.craft.craft_file import SHIPPED, CraftFileError
from hydrofoil_env.sea.sea_states import sea_state_names
from hydrofoil_env.validation import check_choice

from . import hparams, seeds
from .checks import int_in
from .checks import sea_state as check_sea_state

__all__ = ["FRAMEWORKS", "build_parser", "main", "make_train_config", "train"]

FRAMEWORKS = ("sb3", "rllib")
"""Training back ends (``--framework``): stable-baselines3, or RLlib PPO (:func:`agents.rllib.train_rllib`,
the [ray] extra)."""

CONTROLS = ("residual", "direct")
DEFAULTS: dict[str, Any] = {
    "framework": "sb3", "algo": "ppo", "control": "residual", "sea_state": "4", "timesteps": 1_000_000,
    "n_envs": 8, "seed": 0, "eval_freq": 50_000, "n_eval_episodes": 8, "checkpoint_freq": 50_000,
    "hyperparams": None, "set": [], "randomize_sea_states": None, "threads": 1, "craft": None,
}
"""Option defaults (options are parsed as None so that ``--resume`` can tell which ones were given)."""

RESUME_CHANGEABLE = ("timesteps",)
MAX_TIMESTEPS = 10**9


def build_parser() -> argparse.ArgumentParser:
    """The command-line parser."""
    p = argparse.ArgumentParser(
        prog="hydrofoil-train",
        description="Train a ride-comfort controller for the hydrofoil Seakeeping env (stable-baselines3).",
        epilog="Defaults: " + ", ".join(f"--{k.replace('_', '-')} {v}" for k, v in DEFAULTS.items()
                                        if v not in (None, [])),
    )
    p.add_argument("--framework", choices=FRAMEWORKS, default=None, help="training back end")
    p.add_argument("--algo", default=None, choices=hparams.ALGOS, help="algorithm")
    p.add_argument("--control", default=None, choices=CONTROLS,
                   help="residual (action added to the ACS command) or direct")
    p.add_argument("--sea-state", default=None, choices=sea_state_names(), metavar="SEA_STATE",
                   help=f"sea-state preset (fixed every episode), one of {', '.join(sea_state_names())}")
    p.add_argument("--randomize-sea-states", nargs="+", type=int, default=None, metavar="SS",
                   help="draw each episode's sea state uniformly from these consecutive presets (e.g. 3 4 5)")
    p.add_argument("--timesteps", type=int, default=None, help="total env steps (with --resume: the new total)")
    p.add_argument("--n-envs", type=int, default=None, help="parallel sub-envs of the batched env (1-1000)")
    p.add_argument("--seed", type=int, default=None, help=f"run seed 0-{seeds.MAX_RUN_SEED} (see agents.seeds)")
    p.add_argument("--out", default=None, help="new run directory (must not exist or be empty; parents are created)")
    p.add_argument("--resume", default=None, metavar="RUN_DIR", help="continue this run from its checkpoint")
    p.add_argument("--hyperparams", default=None, help="YAML file (default agents/hyperparams/<algo>.yml)")
    p.add_argument("--set", action="append", default=None, metavar="KEY=VALUE",
                   help="override a hyperparameter (YAML value; dotted keys, e.g. env_kwargs.residual_scale=0.5)")
    p.add_argument("--eval-freq", type=int, default=None, help="held-out evaluation period [env steps], 0 = off")
    p.add_argument("--n-eval-episodes", type=int, default=None, help="held-out evaluation episodes (1-1000)")
    p.add_argument("--checkpoint-freq", type=int, default=None, help="checkpoint period [env steps]")
    p.add_argument("--threads", type=int, default=None, help="torch CPU threads (1-64)")
    add_craft_arg(p)
    p.add_argument("--no-progress-bar", action="store_true", help="no SB3 progress bar")
    return p


def _randomized(v: list[int] | None) -> tuple[int, int] | None:
    if v is None:
        return None
    if not v or any(not 0 <= s <= 8 for s in v):
        raise ValueError(f"--randomize-sea-states must be sea states in [0, 8], got {v}")
    lo, hi = min(v), max(v)
    if sorted(set(v)) != list(range(lo, hi + 1)):
        raise ValueError(f"--randomize-sea-states must be consecutive sea states (e.g. 3 4 5), got {v}")
    return (lo, hi)


def make_train_config(args: argparse.Namespace) -> dict[str, Any]:
    """Validate the options of a new run and resolve them into the run's config (``config.json``)."""
    o = {k: (getattr(args, k) if getattr(args, k) is not None else d) for k, d in DEFAULTS.items()}
    check_choice("--framework", o["framework"], FRAMEWORKS)
    check_choice("--algo", o["algo"], hparams.ALGOS)
    if o["framework"] == "rllib" and o["algo"] != "ppo":
        raise ValueError(f"--algo must be ppo with --framework rllib, got {o['algo']!r}")
    check_choice("--control", o["control"], CONTROLS)
    sea_state = check_sea_state("--sea-state", o["sea_state"])
    rand = _randomized(o["randomize_sea_states"])
    craft = craft_config(o["craft"])
    timesteps = int_in("--timesteps", o["timesteps"], 1, MAX_TIMESTEPS)
    n_envs = int_in("--n-envs", o["n_envs"], 1, seeds.MAX_STREAMS)
    seed = int_in("--seed", o["seed"], 0, seeds.MAX_RUN_SEED)
    eval_freq = int_in("--eval-freq", o["eval_freq"], 0, MAX_TIMESTEPS)
    n_eval = int_in("--n-eval-episodes", o["n_eval_episodes"], 1, seeds.MAX_STREAMS)
    ckpt = int_in("--checkpoint-freq", o["checkpoint_freq"], 1, MAX_TIMESTEPS)
    threads = int_in("--threads", o["threads"], 1, 64)
    if args.out is None:
        raise ValueError("--out RUN_DIR is required (or --resume RUN_DIR)")
    check_output_dir("--out", args.out, create=False)
    if os.path.exists(args.out) and (not os.path.isdir(args.out) or os.listdir(args.out)):
        raise ValueError(f"--out {args.out!r} already exists and is not empty (use --resume to continue a run)")
    hp = hparams.load_hyperparams(o["algo"], o["hyperparams"])
    hp = hparams.apply_overrides(o["algo"], hp, list(o["set"]))
    env_kwargs = dict(hp.get("env_kwargs") or {})
    clash = sorted(set(env_kwargs) & {"control", "sea_state", "hs_m", "wind_speed_kn", "max_episode_steps"})
    if clash:
        raise ValueError(f"env_kwargs must not set {clash}: use --control / --sea-state / --randomize-sea-states "
                         "and the max_episode_steps hyperparameter")
    if craft is not None:
        if "craft" in env_kwargs:
            raise ValueError(f"--craft and env_kwargs.craft ({env_kwargs['craft']!r}) are both given: use one")
        env_kwargs["craft"] = craft["path"] or craft["name_or_file"]
    max_steps = int_in("max_episode_steps", hp.get("max_episode_steps", 1000), 1, 10**7)
    env_kwargs.update(control=o["control"], sea_state=list(rand) if rand else sea_state)
    _check_env_kwargs(env_kwargs, max_steps)
    _check_algo_kwargs(o["algo"], hp, env_kwargs, max_steps)
    first_train, first_eval = seeds.train_seed(seed), seeds.eval_seed(seed)
    policy = policy_metadata(o["framework"], o["algo"], env_kwargs)
    out = {
        "command": getattr(args, "command", None) or ["hydrofoil-train"] + sys.argv[1:],
        "framework": o["framework"], "algo": o["algo"], "control": o["control"],
        "sea_state": sea_state, "randomize_sea_states": list(rand) if rand else None,
        "timesteps": timesteps, "n_envs": n_envs, "seed": seed,
        "seeds": {"train_sub_env_0": first_train, "train": [first_train, first_train + n_envs - 1],
                  "eval_episode_0": first_eval, "eval": [first_eval, first_eval + n_eval - 1],
                  "scheme": "agents.seeds: train S*1000+i, held-out eval 1e9+S*1000+j, benchmark 2e9+k"},
        "eval_freq": eval_freq, "n_eval_episodes": n_eval, "checkpoint_freq": ckpt, "threads": threads,
        "hyperparams_file": o["hyperparams"] or os.path.join("agents", "hyperparams", f"{o['algo']}.yml"),
        "overrides": list(o["set"]), "hyperparams": hp, "env_kwargs": env_kwargs,
        "max_episode_steps": max_steps, "policy": policy, "versions": versions(), "git": git_info(),
        "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    if craft is not None:  # only when asked: a default run's config is as before
        out["craft"] = craft
    return out


def craft_config(value: str | None) -> dict[str, Any] | None:
    """What ``config.json`` records of ``--craft`` (None for None), read and validated first.

    Returns:
        ``{"name_or_file": value, "craft_name", "path", "sha256", "text"}``: for a shipped name the
        last three are None; for a file, its absolute path, the SHA-256 of its bytes and its text.

    Raises:
        CraftFileError: a bad craft file (one line); ValueError: not a name nor a ``.toml`` path.
    """
    params = resolve_craft_arg(value)
    if params is None:
        return None
    out: dict[str, Any] = {"name_or_file": value, "craft_name": params.name, "path": None, "sha256": None,
                           "text": None}
    if value not in SHIPPED:
        path = os.path.abspath(os.path.expanduser(value))
        with open(path, "rb") as f:
            data = f.read()
        out.update(path=path, sha256=craft_file_sha256(path), text=data.decode("utf-8"))
    return out


def policy_metadata(framework: str, algo: str, env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """How a model of this run must be flown (:func:`baselines.policy_io.make_metadata`)."""
    from baselines.policy_io import make_metadata

    return make_metadata(algo=algo, env_kwargs=env_kwargs, framework=framework)


def _check_env_kwargs(env_kwargs: dict[str, Any], max_steps: int) -> None:
    from hydrofoil_env.envs.mdp import make_config

    kw = dict(env_kwargs)
    if isinstance(kw.get("sea_state"), list):
        kw["sea_state"] = tuple(kw["sea_state"])
    try:
        make_config(max_episode_steps=max_steps, **kw)
    except TypeError as exc:
        raise ValueError(f"env_kwargs: {exc}") from None


def _check_algo_kwargs(algo: str, hp: dict[str, Any], env_kwargs: dict[str, Any], max_steps: int) -> None:
    """Build the model once on a 1-env adapter, so a bad hyperparameter value fails before the run starts."""
    kwargs = hparams.build_algo_kwargs(algo, hp, n_actions=4)
    venv = make_vec_env({"env_kwargs": env_kwargs, "max_episode_steps": max_steps}, 1)
    if hp.get("policy") == hparams.MIRROR_POLICY:  # its mirror maps hold only for a centreline-symmetric craft
        from hydrofoil_env.envs.mirror import check_mirror_symmetric

        check_mirror_symmetric(venv.batch.model)
    try:
        hparams.algo_class(algo)(env=venv, device="cpu", verbose=0, **kwargs)
    except (TypeError, ValueError, AssertionError, KeyError) as exc:
        raise ValueError(f"{algo} hyperparameters rejected by stable-baselines3: {exc}") from None


def versions() -> dict[str, str]:
    """Python and package versions of this run."""
    import platform
    from importlib import metadata

    out = {"python": platform.python_version()}
    for pkg in ("hydrofoil-env", "stable-baselines3", "torch", "gymnasium", "numpy", "numba", "scipy", "pyyaml"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def git_info() -> dict[str, Any]:
    """Commit and dirty flag of the source tree this code runs from (None outside a git checkout)."""
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        commit = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=10, check=True).stdout.strip()
        status = subprocess.run(["git", "-C", here, "status", "--porcelain"], capture_output=True, text=True,
                                timeout=10, check=True).stdout
        return {"commit": commit, "dirty": bool(status.strip())}
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None}


def make_vec_env(config: dict[str, Any], n_envs: int, *, full_info: bool = False):
    """The native batched SB3 env of a run config."""
    from hydrofoil_env.envs.sb3_vec_env import HydrofoilSB3VecEnv

    kw = dict(config["env_kwargs"])
    if isinstance(kw.get("sea_state"), list):
        kw["sea_state"] = tuple(kw["sea_state"])
    return HydrofoilSB3VecEnv(n_envs, max_episode_steps=config["max_episode_steps"], full_info=full_info, **kw)


def train(config: dict[str, Any], run_dir: str, *, resume: bool = False, progress_bar: bool = True) -> dict[str, Any]:
    """Train (or continue) the run of ``config`` in ``run_dir``; returns its ``run_state``."""
    check_choice("framework", config["framework"], FRAMEWORKS)
    if config["framework"] == "rllib":
        return _train_rllib(config, run_dir, resume=resume)
    return _train_sb3(config, run_dir, resume=resume, progress_bar=progress_bar)


def _train_rllib(config: dict[str, Any], run_dir: str, *, resume: bool) -> dict[str, Any]:
    """RLlib PPO on the run's env settings: ``ceil(timesteps / 4000)`` iterations, ``--n-envs`` env runners."""
    if resume:
        raise ValueError("--resume is not supported with --framework rllib (start a new run)")
    from .rllib import train_rllib

    batch = 4000
    env_config = dict(config["env_kwargs"], max_episode_steps=config["max_episode_steps"])
    t0 = time.time()
    res = train_rllib(out=run_dir, algo="ppo", iterations=-(-config["timesteps"] // batch), env_config=env_config,
                      num_env_runners=config["n_envs"], train_batch_size=batch, seed=config["seed"])
    wall = round(time.time() - t0, 1)
    return {"num_timesteps": len(res["iterations"]) * batch, "checkpoint": res["checkpoint"],
            "segments": [{"wall_s": wall}], "wall_s_total": wall}


def _train_sb3(config: dict[str, Any], run_dir: str, *, resume: bool, progress_bar: bool) -> dict[str, Any]:
    import json

    import torch
    from stable_baselines3.common.vec_env import VecMonitor

    from .atomic import save_model_atomic, write_json_atomic
    from .callbacks import (
        CHECKPOINT,
        REPLAY_BUFFER,
        AtomicCheckpoint,
        HeldOutEval,
        StopRequest,
        load_history,
        write_checkpoint,
    )
    from .curve import plot_training_curve

    torch.set_num_threads(config["threads"])
    algo, seed = config["algo"], config["seed"]
    # a run configured before the metadata existed gets it from its env kwargs (today's env defaults fill the rest)
    meta = config.get("policy") or policy_metadata("sb3", algo, config["env_kwargs"])
    cls = hparams.algo_class(algo)
    os.makedirs(os.path.join(run_dir, "monitor"), exist_ok=True)
    state_path = os.path.join(run_dir, "run_state.json")
    state = {"num_timesteps": 0, "segments": []}
    if resume:
        with open(state_path, encoding="utf-8") as f:
            state = json.load(f)
    segment = len(state["segments"])
    venv = VecMonitor(make_vec_env(config, config["n_envs"]),
                      filename=os.path.join(run_dir, "monitor", f"segment{segment:02d}"))
    off_policy = algo in ("sac", "td3")
    kwargs = hparams.build_algo_kwargs(algo, config["hyperparams"], n_actions=4)
    tb = os.path.join(run_dir, "tb")
    if resume:
        model = cls.load(os.path.join(run_dir, CHECKPOINT), env=venv, device="cpu", tensorboard_log=tb)
        rb = os.path.join(run_dir, REPLAY_BUFFER)
        if off_policy and os.path.exists(rb):
            model.load_replay_buffer(rb)
    else:
        model = cls(env=venv, seed=seed, device="cpu", verbose=0, tensorboard_log=tb, **kwargs)
    # SB3 seeds the env with the run seed; re-seed it from the documented scheme (agents.seeds)
    venv.seed(config["seeds"]["train_sub_env_0"])
    callbacks = [AtomicCheckpoint(run_dir, config["checkpoint_freq"], replay_buffer=off_policy, metadata=meta)]
    evaluator = None
    if config["eval_freq"] > 0:
        eval_env = make_vec_env(config, config["n_eval_episodes"], full_info=True)
        evaluator = HeldOutEval(eval_env, config["seeds"]["eval_episode_0"], config["eval_freq"], run_dir,
                                history=load_history(run_dir), metadata=meta)
        callbacks.append(evaluator)
        if not resume and config["control"] == "residual":
            _write_acs_reference(eval_env, config, run_dir)
    remaining = config["timesteps"] - model.num_timesteps
    t0, start_steps = time.time(), int(model.num_timesteps)
    started = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    interrupted = False
    stop = StopRequest()
    callbacks.append(stop)
    previous = _stop_on_sigterm(stop)
    try:
        if remaining > 0:
            model.learn(total_timesteps=remaining, callback=callbacks, progress_bar=progress_bar,
                        reset_num_timesteps=not resume, tb_log_name=algo.upper())
    except KeyboardInterrupt:
        interrupted = True
    except Exception as exc:
        if interrupt_in(exc) is None:  # Ctrl-C inside a numba call surfaces as a SystemError
            raise
        interrupted = True
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    interrupted = interrupted or stop.requested
    write_checkpoint(model, run_dir, replay_buffer=off_policy, metadata=meta)
    if not interrupted:
        save_model_atomic(model, os.path.join(run_dir, "final_model.zip"), meta)
        last = evaluator.history[-1]["timesteps"] if evaluator is not None and evaluator.history else None
        if evaluator is not None and last != model.num_timesteps:
            evaluator.evaluate_now()
    state["num_timesteps"] = int(model.num_timesteps)
    state["segments"].append({"started_utc": started, "start_timesteps": start_steps,
                              "end_timesteps": int(model.num_timesteps), "wall_s": round(time.time() - t0, 1),
                              "interrupted": interrupted})
    state["wall_s_total"] = round(sum(s["wall_s"] for s in state["segments"]), 1)
    if evaluator is not None:
        state["best_mean_reward"] = evaluator.best
    write_json_atomic(state_path, state)
    venv.close()  # VecMonitor's episode CSV: left open it is closed, with a ResourceWarning, whenever GC runs
    if evaluator is not None:
        eval_env.close()
    try:
        plot_training_curve(run_dir)
    except Exception as exc:  # noqa: BLE001 - a plotting failure must not lose the run
        print(f"hydrofoil-train: training curve not written ({exc})", file=sys.stderr)
    if interrupted:
        stopped = Terminated if stop.requested else KeyboardInterrupt  # SIGTERM (the flag) or Ctrl-C
        raise stopped(f"stopped at {model.num_timesteps} steps; continue with --resume {run_dir}")
    return state


def _stop_on_sigterm(stop) -> Any:
    """SIGTERM stops training like Ctrl-C (checkpoint written, ``--resume`` continues); returns the old handler.

    The handler only flags ``stop`` (a :class:`~agents.callbacks.StopRequest`), which ends ``learn``
    at the next env step.
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, stop.request)


def _write_acs_reference(eval_env, config: dict[str, Any], run_dir: str) -> None:
    """Residual runs: the held-out episodes flown with a zero residual (= the ACS alone), for the curve."""
    import numpy as np

    from .atomic import write_json_atomic
    from .callbacks import run_eval_episodes

    class _Zero:
        def predict(self, obs, deterministic=True):
            return np.zeros((obs.shape[0], 4), np.float32), None

    res = run_eval_episodes(_Zero(), eval_env, config["seeds"]["eval_episode_0"])
    write_json_atomic(os.path.join(run_dir, "eval_acs_reference.json"), res)


def main(argv: list[str] | None = None) -> int:
    """Console entry point."""
    from .atomic import write_json_atomic

    parser = build_parser()
    args = parser.parse_args(argv)
    args.command = ["hydrofoil-train"] + (sys.argv[1:] if argv is None else list(argv))
    try:
        if args.resume is not None:
            config, run_dir = _resume_config(args)
        else:
            config, run_dir = make_train_config(args), args.out
            os.makedirs(run_dir, exist_ok=True)
            write_json_atomic(os.path.join(run_dir, "config.json"), config)
    except CraftFileError as exc:  # one line naming the file, the key, its unit and range
        craft_file_error(parser, exc)
    except ValueError as exc:
        usage_error(parser, exc)
    try:
        state = train(config, run_dir, resume=args.resume is not None, progress_bar=not args.no_progress_bar)
    except KeyboardInterrupt as exc:
        print(f"hydrofoil-train: {exc}", file=sys.stderr)
        return exit_code(exc)
    print(f"hydrofoil-train: {state['num_timesteps']} steps in {run_dir} "
          f"({state['segments'][-1]['wall_s']:.0f} s this segment, {state['wall_s_total']:.0f} s total)")
    return 0


def _resume_config(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import json

    from .atomic import write_json_atomic

    run_dir = args.resume
    path = os.path.join(run_dir, "config.json")
    if not os.path.isfile(path) or not os.path.isfile(os.path.join(run_dir, "checkpoint.zip")):
        raise ValueError(f"--resume {run_dir!r} is not a run directory with config.json and checkpoint.zip")
    if args.out is not None:
        raise ValueError("--out cannot be given with --resume (the run continues in its own directory)")
    check_output_dir("--resume", run_dir, create=False)
    fixed = [k for k in DEFAULTS if k not in RESUME_CHANGEABLE and getattr(args, k) not in (None, [])]
    if fixed:
        names = ", ".join("--" + k.replace("_", "-") for k in fixed)
        raise ValueError(f"{names} cannot be changed on --resume (the run's config.json fixes it); "
                         "only --timesteps (a new total) can")
    with open(path, encoding="utf-8") as f:
        config = json.load(f)
    craft = config.get("craft") or {}
    if craft.get("sha256") is not None:
        try:
            now = craft_file_sha256(craft["path"])
        except OSError as exc:
            raise ValueError(f"--resume {run_dir!r}: its craft file {craft['path']} cannot be read "
                             f"({exc.strerror or exc})") from None
        if now != craft["sha256"]:
            raise ValueError(f"--resume {run_dir!r}: its craft file {craft['path']} changed since the run started "
                             f"(SHA-256 {now[:12]}..., the run's {craft['sha256'][:12]}...; its text is in "
                             "config.json's \"craft\")")
    kw = config.setdefault("env_kwargs", {})
    if "hydro" not in kw:  # keep the foil model the run was trained in when the defaults have moved on
        kw["hydro"] = _run_hydro(config)
        write_json_atomic(path, config)
    if args.timesteps is not None:
        config["timesteps"] = int_in("--timesteps", args.timesteps, 1, MAX_TIMESTEPS)
        config.setdefault("resumes", []).append({"timesteps": config["timesteps"],
                                                 "command": args.command})
        write_json_atomic(path, config)
    return config, run_dir


def _run_hydro(config: dict[str, Any]) -> dict[str, Any]:
    """The foil-model options a run's checkpoints were trained with (its metadata's; none: the old defaults)."""
    from baselines.policy_io import HYDRO_BEFORE_FORMAT_2, recorded_hydro

    meta = config.get("policy")
    return recorded_hydro(meta) if isinstance(meta, dict) else dict(HYDRO_BEFORE_FORMAT_2)


if __name__ == "__main__":
    sys.exit(main())
