"""A saved policy says how it must be flown: its metadata, checked before anything is unpickled, and one loader.

Metadata (format :data:`POLICY_FORMAT`) is a JSON object::

    {"format": 2, "framework": "sb3", "algo": "ppo",
     "env": {"control": "residual", "residual_scale": 0.25, "physics_dt": 0.025, "agent_hz": 20.0,
             "n_components": 100, "sea_sampling": "call", "acs_tuning": "default", "sensor_noise": false,
             "craft": "ref70", "hydro": {"cl_max": 0.9, ..., "downwash_delay": true, "wave_inertia": true}},
     "observation": {"layout_version": 1, "n_obs": 16, "names": [...]},
     "action": {"n": 4, "names": [...]}}

A policy trained on a craft file has ``"craft"`` set to the file's absolute path, and the
metadata adds ``"craft_file": {"path": ..., "name": ..., "sha256": ...}`` (the SHA-256 of the
file's bytes when the model was trained; ``config.json``'s ``"craft"`` keeps the file's text).
``"hydro"`` records every foil-model option it was trained with
(:func:`hydrofoil_env.craft.params.hydro_record`), so a later change of the defaults does not change
the physics a saved model is flown in. Format 1 (before ``"hydro"``) was written while the downwash
delay and the wave inertia were off by default: such a model reads as :data:`HYDRO_BEFORE_FORMAT_2`
(:func:`format1_hydro`: for a craft file, only the keys the file does not set; a fact of its
version, not a guess, so format-1 metadata reads without a warning). A pre-metadata ``config.json``
takes it from :data:`LEGACY_FALLBACK`, with the :class:`LegacyPolicyWarning` every assumed setting
gets.

``hydrofoil-train`` writes it twice: as the ``.zip`` member :data:`POLICY_MEMBER` of every model it
saves (``checkpoint.zip``, ``best_model.zip``, ``final_model.zip``) and under ``"policy"`` in the
run's ``config.json``. :func:`make_metadata` builds it from a run's env kwargs.

:func:`read_policy_info` reads a model's metadata **without unpickling anything**: the ``.zip`` is
opened with :mod:`zipfile`, its ``data`` member is parsed as plain JSON (the observation and
action shapes and the policy class's module are read from its text), and ``config.json`` beside
the model is parsed as JSON. It refuses, with :class:`PolicyFileError` (a ``ValueError``):

* a file that is not a zip archive, or a zip archive without SB3's ``data`` / ``policy.pth``;
* metadata that is malformed, of a newer format, or for another observation layout
  (:data:`hydrofoil_env.envs.spaces.OBS_LAYOUT_VERSION`) or observation / action size;
* a ``config.json`` that is not a JSON object, or whose settings disagree with the ``.zip``'s
  metadata, or whose algorithm disagrees with the policy class stored in the ``.zip``.

Models saved before the metadata existed (the shipped ``agents/policies/ppo_residual_ss345``) have
only a ``config.json`` with ``control`` and some ``env_kwargs``. Every field it does not record is
taken from :data:`LEGACY_FALLBACK`, the env defaults of ``hydrofoil-train`` at the commit that
trained the shipped policy (e364452: physics step 0.01 s, 200 spectral components, sea sampled at
every RK4 step), and a :class:`LegacyPolicyWarning` names each field so taken. Runs trained later
without metadata (between commit 3920310 and this module) flew 100 components, ``"call"`` sampling
and a 0.025 s step: write those into their ``config.json``'s ``env_kwargs`` (read first). A bare SB3
``.zip`` with no metadata and no ``config.json`` records nothing: every setting is unknown (the
caller's defaults apply and ``--control`` must be given on the command line).

:func:`load_policy` then unpickles the model with the algorithm class the metadata names
(stable-baselines3's ``load``) and returns it with the env kwargs to fly it in::

    from baselines import load_policy
    policy, env_kwargs = load_policy("agents/policies/ppo_residual_ss345/best_model.zip")
    env = gym.make("hydrofoil_env/Seakeeping-v0", sea_state=4, **env_kwargs)

**Loading a model runs code.** An SB3 ``.zip`` stores parts of the model (schedules, spaces, the
policy class) as cloudpickle inside its ``data`` member, and an RLlib checkpoint is pickled too;
unpickling can execute arbitrary code. Load only models from a source you trust. The checks above
come first and read text only, so a file that is not a model, or whose metadata does not fit, is
refused before any unpickling.

Flying a model in an env that differs from its metadata (:func:`env_differences`) warns with a
:class:`PolicyEnvMismatchWarning` listing every difference (:func:`warn_mismatch`, :func:`check_env`;
the evaluator calls it for every model it flies).

The loader lives in ``baselines`` (layers import downwards: ``hydrofoil_env`` never imports
``baselines``), so it is ``baselines.load_policy``, not ``hydrofoil_env.load_policy``.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import warnings
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "FLY_KEYS",
    "HYDRO_BEFORE_FORMAT_2",
    "LEGACY_FALLBACK",
    "POLICY_FORMAT",
    "POLICY_MEMBER",
    "LegacyPolicyWarning",
    "PolicyEnvMismatchWarning",
    "PolicyFileError",
    "PolicyInfo",
    "check_env",
    "embed_metadata",
    "env_differences",
    "format1_hydro",
    "load_model",
    "load_policy",
    "make_metadata",
    "model_hydro",
    "read_policy_info",
    "recorded_hydro",
    "same_craft",
    "warn_mismatch",
]

POLICY_FORMAT = 2
"""Version of the metadata layout written by :func:`make_metadata` (2: the env block records ``hydro``)."""

POLICY_MEMBER = "hydrofoil_policy.json"
"""Name of the metadata member inside an SB3 ``.zip`` (SB3's loader ignores members it does not know)."""

FLY_KEYS = ("control", "residual_scale", "physics_dt", "agent_hz", "n_components", "sea_sampling", "acs_tuning",
            "sensor_noise", "craft", "hydro")
"""Env settings a policy must be flown with (keyword arguments of ``hydrofoil_env.envs.mdp.make_config``)."""

HYDRO_BEFORE_FORMAT_2: dict[str, Any] = {"downwash_delay": False, "wave_inertia": False}
"""The foil-model options of every model saved before metadata format 2 (the defaults of their time)."""

def format1_hydro(craft: object, sha256: str | None = None) -> dict[str, Any]:
    """The ``hydro`` overrides a model saved before metadata format 2 was trained with, for its ``craft``.

    :data:`HYDRO_BEFORE_FORMAT_2` for a shipped craft (its name or its data file: those files set
    both keys false then); for a craft file, only those of its keys the file's ``[hydro]`` table
    does not set (a file that sets one flew it as it said). A file that is gone, unreadable or no
    longer the one trained on (``sha256`` recorded and different) gives the old defaults.
    """
    import tomllib

    from hydrofoil_env.craft.craft_file import SHIPPED, shipped_craft_path

    if not isinstance(craft, (str, os.PathLike)) or str(craft) in SHIPPED:
        return dict(HYDRO_BEFORE_FORMAT_2)

    path = os.path.realpath(os.path.expanduser(os.fspath(craft)))
    if any(path == os.path.realpath(shipped_craft_path(name)) for name in SHIPPED):
        return dict(HYDRO_BEFORE_FORMAT_2)
    try:
        with open(path, "rb") as f:
            raw = f.read()
        table = tomllib.loads(raw.decode("utf-8")).get("hydro", {})
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return dict(HYDRO_BEFORE_FORMAT_2)  # the env's own check names the file's problem
    if not isinstance(table, dict) or sha256 is not None and hashlib.sha256(raw).hexdigest() != sha256:
        return dict(HYDRO_BEFORE_FORMAT_2)
    return {k: v for k, v in HYDRO_BEFORE_FORMAT_2.items() if k not in table}


def recorded_hydro(meta: Mapping[str, Any]) -> dict[str, Any]:
    """The foil-model options a policy metadata object says its model was trained with.

    Format 2: its ``env.hydro``; format 1: :func:`format1_hydro` of its craft (and the craft file's
    recorded SHA-256).
    """
    env = meta.get("env") if isinstance(meta.get("env"), dict) else {}
    if meta.get("format") != 1 and isinstance(env.get("hydro"), dict):
        return dict(env["hydro"])
    cf = meta.get("craft_file") if isinstance(meta.get("craft_file"), dict) else {}
    return format1_hydro(env.get("craft", "ref70"), cf.get("sha256"))


LEGACY_FALLBACK: dict[str, Any] = {"residual_scale": 0.25, "physics_dt": 0.01, "agent_hz": 20.0, "n_components": 200,
                                   "sea_sampling": "step", "acs_tuning": "default", "sensor_noise": False,
                                   "craft": "ref70", "hydro": HYDRO_BEFORE_FORMAT_2}
"""Settings of a pre-metadata ``config.json`` that it does not record: the env defaults at commit e364452."""

ALGOS = ("ppo", "sac", "td3", "a2c", "ddpg")
_POLICY_MODULE_ALGOS = {"stable_baselines3.common.policies": ("ppo", "a2c"), "stable_baselines3.sac.policies": ("sac",),
                        "stable_baselines3.td3.policies": ("td3", "ddpg")}
_SB3_MEMBERS = ("data", "policy.pth")
_MAX_JSON_BYTES = 64 * 2**20


class PolicyFileError(ValueError):
    """A model file, or its metadata, that cannot be flown; the message names the file and the reason."""


class PolicyEnvMismatchWarning(UserWarning):
    """A model flown in an env whose settings differ from the ones it was trained with."""


class LegacyPolicyWarning(UserWarning):
    """A model whose metadata lacks settings; they were taken from :data:`LEGACY_FALLBACK`."""


@dataclass(frozen=True, slots=True, kw_only=True)
class PolicyInfo:
    """What a saved model's metadata says (read without unpickling).

    Attributes:
        path: The model (``.zip`` or RLlib checkpoint folder).
        framework: ``"sb3"`` or ``"rllib"``.
        algo: Algorithm name (``ppo``, ``sac``, ``td3``, ...), None when nothing records it.
        env: Known env settings (keys of :data:`FLY_KEYS`); a key is absent when nothing records it.
        assumed: Keys of ``env`` taken from :data:`LEGACY_FALLBACK`.
        source: Where the metadata came from: ``"zip"``, ``"config.json"``, ``"zip+config.json"``,
            ``"legacy config.json"`` or ``"none"``.
        config_path: The ``config.json`` read, if any.
    """

    path: str
    framework: str
    algo: str | None
    env: dict[str, Any]
    assumed: tuple[str, ...] = ()
    source: str = "none"
    config_path: str | None = None
    metadata: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments for ``gym.make("hydrofoil_env/Seakeeping-v0", **env_kwargs)`` (known settings only)."""
        return dict(self.env)

    def evaluate_kwargs(self) -> dict[str, Any]:
        """The same settings as keyword arguments of :func:`baselines.evaluate.evaluate` (known ones only)."""
        names = {"control": "sb3_control", "residual_scale": "residual_scale", "physics_dt": "dt",
                 "n_components": "n_components", "sea_sampling": "sea_sampling", "acs_tuning": "acs_tuning",
                 "hydro": "hydro"}
        out = {names[k]: v for k, v in self.env.items() if k in names}
        if "agent_hz" in self.env:
            out["control_dt"] = 1.0 / float(self.env["agent_hz"])
        return out


# --------------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------------

def make_metadata(*, algo: str, env_kwargs: Mapping[str, Any], framework: str = "sb3") -> dict[str, Any]:
    """The metadata of a policy trained in the env of ``env_kwargs`` (validated; defaults filled in).

    Raises:
        ValueError: for env kwargs the env refuses.
    """
    from hydrofoil_env.envs.mdp import make_config
    from hydrofoil_env.envs.spaces import ACTION_NAMES, N_OBS, OBS_LAYOUT_VERSION, OBS_NAMES

    kw = dict(env_kwargs)
    for k in ("sea_state", "heading_deg", "speed_kn", "hs_m", "wind_speed_kn"):
        if isinstance(kw.get(k), list):
            kw[k] = tuple(kw[k])
    kw.pop("max_episode_steps", None)
    cfg = make_config(**kw)
    env = {k: getattr(cfg, k) for k in FLY_KEYS}
    env["residual_scale"] = float(env["residual_scale"])
    env["physics_dt"] = float(env["physics_dt"])
    env["agent_hz"] = float(env["agent_hz"])
    env["n_components"] = int(env["n_components"])
    craft_file = None
    if not isinstance(env["craft"], str):  # read from a craft file: record the file (a CraftParams is not JSON)
        given = kw.get("craft")
        if not isinstance(given, (str, os.PathLike)):
            raise ValueError("craft: policy metadata records a shipped craft name or the path of a craft file, "
                             "not a CraftParams (save it with hydrofoil_env.craft.craft_file.save_craft)")
        path = os.path.abspath(os.path.expanduser(os.fspath(given)))
        with open(path, "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()
        craft_file = {"path": path, "name": env["craft"].name, "sha256": digest}
        env["craft"] = path
    meta = {"format": POLICY_FORMAT, "framework": framework, "algo": algo, "env": env,
            "observation": {"layout_version": OBS_LAYOUT_VERSION, "n_obs": N_OBS, "names": list(OBS_NAMES)},
            "action": {"n": len(ACTION_NAMES), "names": list(ACTION_NAMES)}}
    if craft_file is not None:
        meta["craft_file"] = craft_file
    return meta


def embed_metadata(zip_bytes: bytes, metadata: Mapping[str, Any]) -> bytes:
    """An SB3 ``.zip`` (as bytes) with :data:`POLICY_MEMBER` set to ``metadata`` (replaced if present)."""
    import io

    src = zipfile.ZipFile(io.BytesIO(zip_bytes))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            if item.filename != POLICY_MEMBER:
                dst.writestr(item, src.read(item.filename))
        dst.writestr(POLICY_MEMBER, json.dumps(dict(metadata), indent=2))
    return out.getvalue()


# --------------------------------------------------------------------------------------------------
# Reading (no unpickling)
# --------------------------------------------------------------------------------------------------

def _json_text(text: str | bytes, where: str) -> Any:
    try:
        return json.loads(text)
    except (ValueError, UnicodeDecodeError) as exc:
        raise PolicyFileError(f"{where} is not valid JSON ({exc})") from None


def _read_member(z: zipfile.ZipFile, name: str, where: str) -> bytes:
    info = z.getinfo(name)
    if info.file_size > _MAX_JSON_BYTES:
        raise PolicyFileError(f"{where}: member {name!r} is {info.file_size} bytes, too large for metadata")
    try:
        return z.read(name)
    except (zipfile.BadZipFile, OSError, RuntimeError, EOFError) as exc:  # corrupt member
        raise PolicyFileError(f"{where}: cannot read member {name!r} ({exc})") from None


def _shape(space: Any) -> tuple[int, ...] | None:
    """``_shape`` of a serialized gymnasium Box in SB3's ``data`` JSON (its text, e.g. ``"[16]"``)."""
    if not isinstance(space, dict) or "_shape" not in space:
        return None
    raw = space["_shape"]
    try:
        val = json.loads(raw) if isinstance(raw, str) else raw
        return tuple(int(v) for v in val)
    except (ValueError, TypeError):
        return None


def _check_env(env: Any, where: str) -> dict[str, Any]:
    """The known settings of a metadata ``env`` block, each checked against the env's own rules."""
    from hydrofoil_env.envs.mdp import make_config

    if not isinstance(env, dict):
        raise PolicyFileError(f"{where}: 'env' must be an object, got {type(env).__name__}")
    unknown = sorted(set(env) - set(FLY_KEYS))
    if unknown:
        raise PolicyFileError(f"{where}: unknown env settings {unknown} (known: {', '.join(FLY_KEYS)})")
    try:
        cfg = make_config(**env)
    except (ValueError, TypeError) as exc:
        raise PolicyFileError(f"{where}: the env refuses its settings ({exc})") from None
    env = dict(env)
    if "hydro" in env:  # every option, as the env reads it
        env["hydro"] = cfg.hydro
    return env


def _check_metadata(meta: Any, where: str) -> dict[str, Any]:
    """A metadata object of format 1 to :data:`POLICY_FORMAT`, validated (layout, sizes, env settings)."""
    from hydrofoil_env.envs.spaces import ACTION_NAMES, N_OBS, OBS_LAYOUT_VERSION

    if not isinstance(meta, dict):
        raise PolicyFileError(f"{where}: policy metadata must be a JSON object, got {type(meta).__name__}")
    fmt = meta.get("format")
    if isinstance(fmt, bool) or not isinstance(fmt, int) or not 1 <= fmt <= POLICY_FORMAT:
        raise PolicyFileError(f"{where}: policy metadata format {fmt!r} is not one this code reads "
                              f"(1 to {POLICY_FORMAT}; a newer hydrofoil-env wrote it?)")
    if meta.get("framework") not in ("sb3", "rllib"):
        raise PolicyFileError(f"{where}: framework must be 'sb3' or 'rllib', got {meta.get('framework')!r}")
    if meta.get("algo") not in ALGOS:
        raise PolicyFileError(f"{where}: algo must be one of {', '.join(ALGOS)}, got {meta.get('algo')!r}")
    obs, act = meta.get("observation"), meta.get("action")
    if not isinstance(obs, dict) or not isinstance(act, dict):
        raise PolicyFileError(f"{where}: 'observation' and 'action' must be objects")
    if obs.get("layout_version") != OBS_LAYOUT_VERSION:
        raise PolicyFileError(f"{where}: the model was saved for observation layout version "
                              f"{obs.get('layout_version')!r}; this hydrofoil-env has version {OBS_LAYOUT_VERSION}")
    if obs.get("n_obs") != N_OBS or act.get("n") != len(ACTION_NAMES):
        raise PolicyFileError(f"{where}: the model has {obs.get('n_obs')!r} observations and {act.get('n')!r} "
                              f"actions; the env has {N_OBS} and {len(ACTION_NAMES)}")
    env = meta.get("env")
    if fmt == 1 and isinstance(env, dict) and "hydro" not in env:
        env = {**env, "hydro": recorded_hydro(meta)}
    if fmt >= 2 and isinstance(env, dict):
        from hydrofoil_env.craft.params import HydroParams, hydro_record

        hydro = env.get("hydro")
        missing = sorted(set(hydro_record(HydroParams())) - set(hydro)) if isinstance(hydro, dict) else ["(all)"]
        if missing:
            raise PolicyFileError(f"{where}: format-{fmt} metadata must record every 'hydro' option; "
                                  f"missing {', '.join(missing)}")
    env = _check_env(env, where)
    if "control" not in env:
        raise PolicyFileError(f"{where}: the env settings must include 'control'")
    return {**meta, "env": env}


def _legacy_env(cfg: dict[str, Any], where: str) -> dict[str, Any]:
    """The settings a pre-metadata ``config.json`` records (``control``, ``env_kwargs``)."""
    kw = cfg.get("env_kwargs", {})
    if not isinstance(kw, dict):
        raise PolicyFileError(f"{where}: 'env_kwargs' must be an object, got {type(kw).__name__}")
    env = {k: kw[k] for k in FLY_KEYS if k in kw}
    control = cfg.get("control", kw.get("control"))
    if "control" in kw and control != kw["control"]:
        raise PolicyFileError(f"{where}: 'control' ({control!r}) and env_kwargs.control ({kw['control']!r}) differ")
    if control is not None:
        env["control"] = control
    return _check_env(env, where)


def _config_beside(path: str) -> str | None:
    here = os.path.abspath(path)
    if os.path.isdir(here):  # an RLlib run folder, or its checkpoint/ inside it
        cands = [os.path.join(here, "config.json"), os.path.join(os.path.dirname(here), "config.json")]
    else:
        cands = [os.path.join(os.path.dirname(here), "config.json")]
    return next((c for c in cands if os.path.isfile(c)), None)


def _read_config(path: str) -> dict[str, Any]:
    try:
        size = os.path.getsize(path)
        if size > _MAX_JSON_BYTES:
            raise PolicyFileError(f"{path} is {size} bytes, too large for a config.json")
        with open(path, "rb") as f:
            doc = _json_text(f.read(), path)
    except OSError as exc:
        raise PolicyFileError(f"cannot read {path} ({exc.strerror or exc})") from None
    if not isinstance(doc, dict):
        raise PolicyFileError(f"{path} must hold a JSON object, got {type(doc).__name__}")
    return doc


def _differ(a: Mapping[str, Any], b: Mapping[str, Any]) -> list[str]:
    out = []
    for k in FLY_KEYS:
        if k in a and k in b and not _same(a[k], b[k]):
            out.append(f"{k} {a[k]!r} vs {b[k]!r}")
    return out


def _same(x: Any, y: Any) -> bool:
    if isinstance(x, Mapping) and isinstance(y, Mapping):
        return set(x) == set(y) and all(_same(x[k], y[k]) for k in x)
    if isinstance(x, (int, float)) and isinstance(y, (int, float)) and not isinstance(x, bool) \
            and not isinstance(y, bool):
        return math.isclose(float(x), float(y), rel_tol=1e-9, abs_tol=1e-12)
    return x == y


def _sb3_zip(path: str) -> tuple[dict[str, Any] | None, dict[str, Any]]:
    """(embedded metadata or None, SB3 ``data`` JSON) of an SB3 ``.zip``; text only, nothing unpickled."""
    if not zipfile.is_zipfile(path):
        raise PolicyFileError(f"{path} is not a saved model: not a zip archive (an SB3 model is a .zip)")
    try:
        with zipfile.ZipFile(path) as z:
            names = set(z.namelist())
            missing = [m for m in _SB3_MEMBERS if m not in names]
            if missing:
                raise PolicyFileError(f"{path} is a zip archive but not a stable-baselines3 model "
                                      f"(no {', '.join(repr(m) for m in missing)} member)")
            data = _json_text(_read_member(z, "data", path), f"{path}: member 'data'")
            meta = None
            if POLICY_MEMBER in names:
                meta = _json_text(_read_member(z, POLICY_MEMBER, path), f"{path}: member {POLICY_MEMBER!r}")
    except zipfile.BadZipFile as exc:
        raise PolicyFileError(f"{path} is not a readable zip archive ({exc})") from None
    if not isinstance(data, dict):
        raise PolicyFileError(f"{path}: member 'data' is not a JSON object (not an SB3 model)")
    return meta, data


def _sb3_algos(data: dict[str, Any]) -> tuple[str, ...] | None:
    """Algorithms whose policy class the ``data`` member names (from its text), None when unknown."""
    pc = data.get("policy_class")
    mod = pc.get("__module__") if isinstance(pc, dict) else None
    return _POLICY_MODULE_ALGOS.get(mod)


def read_policy_info(path: str | os.PathLike, *, warn: bool = True) -> PolicyInfo:
    """A saved model's metadata, checked, without unpickling anything (module docstring).

    Args:
        path: SB3 ``.zip`` (``X`` is tried as ``X.zip`` too) or RLlib checkpoint folder.
        warn: Issue a :class:`LegacyPolicyWarning` for settings taken from :data:`LEGACY_FALLBACK`.

    Raises:
        PolicyFileError: for a path that is not a model or metadata that does not fit (module docstring).
    """
    from hydrofoil_env.envs.spaces import ACTION_NAMES, N_OBS

    path = os.fspath(path)
    legacy_note = ""
    if not os.path.exists(path) and os.path.isfile(path + ".zip"):
        path += ".zip"
    if not os.path.exists(path):
        raise PolicyFileError(f"no saved model at {path!r} (no such file or folder)")
    framework = "rllib" if os.path.isdir(path) else "sb3"
    zip_meta, data = (None, {}) if framework == "rllib" else _sb3_zip(path)
    if framework == "sb3":
        obs, act = _shape(data.get("observation_space")), _shape(data.get("action_space"))
        if obs is not None and obs != (N_OBS,) or act is not None and act != (len(ACTION_NAMES),):
            raise PolicyFileError(f"{path}: the model's observation / action shapes are {obs} / {act}; the "
                                  f"Seakeeping env's are ({N_OBS},) / ({len(ACTION_NAMES)},)")
    if zip_meta is not None:
        zip_meta = _check_metadata(zip_meta, f"{path} (member {POLICY_MEMBER})")
    cfg_path = _config_beside(path)
    cfg = _read_config(cfg_path) if cfg_path else None
    cfg_meta, cfg_env = None, None
    if cfg is not None:
        if "policy" in cfg:
            cfg_meta = _check_metadata(cfg["policy"], f"{cfg_path} ('policy')")
        else:
            cfg_env = _legacy_env(cfg, cfg_path)
    # which one speaks, and do they agree
    if zip_meta is not None and cfg_meta is not None:
        diff = _differ(zip_meta["env"], cfg_meta["env"])
        if cfg_meta["algo"] != zip_meta["algo"]:
            diff.append(f"algo {zip_meta['algo']!r} vs {cfg_meta['algo']!r}")
        if diff:
            raise PolicyFileError(f"{cfg_path} does not match the model {path} (model vs config.json): "
                                  + "; ".join(diff))
    if zip_meta is not None and cfg_env is not None:
        diff = _differ(zip_meta["env"], cfg_env)
        if diff:
            raise PolicyFileError(f"{cfg_path} does not match the model {path} (model vs config.json): "
                                  + "; ".join(diff))
    meta = zip_meta or cfg_meta
    assumed: tuple[str, ...] = ()
    if meta is not None:
        env, algo = dict(meta["env"]), meta["algo"]
        source = ("zip+config.json" if zip_meta is not None and cfg is not None else
                  "zip" if zip_meta is not None else "config.json")
        framework = meta["framework"] if framework == "sb3" and meta["framework"] == "sb3" else framework
    elif cfg_env is not None:
        algo = cfg.get("algo")
        if algo is not None and algo not in ALGOS:
            raise PolicyFileError(f"{cfg_path}: algo must be one of {', '.join(ALGOS)}, got {algo!r}")
        if "control" not in cfg_env:
            raise PolicyFileError(f"{cfg_path} does not say how the model acts: it has no 'control'")
        assumed = tuple(k for k in FLY_KEYS if k not in cfg_env and k in LEGACY_FALLBACK)
        env = _check_env({**cfg_env, **{k: LEGACY_FALLBACK[k] for k in assumed}}, cfg_path)
        source = "legacy config.json"
        legacy_note = (f"{cfg_path} predates saved-policy metadata: it does not record "
                       + ", ".join(f"{k} (assumed {LEGACY_FALLBACK[k]!r})" for k in assumed)
                       + "; these are the env defaults of the commit that trained the shipped policy "
                       "(baselines.policy_io.LEGACY_FALLBACK). Add the real values to its env_kwargs if they "
                       "differ.")
    else:
        env, algo, source = {}, None, "none"
    if framework == "sb3":
        fam = _sb3_algos(data)
        if algo is not None and fam is not None and algo not in fam:
            raise PolicyFileError(f"{cfg_path or path} says algo {algo!r}, but the model's policy class is one of "
                                  f"{'/'.join(fam)} (a config.json from another run?)")
        if algo is None and fam is not None:
            algo = fam[0]
    if warn and assumed:  # every check passed: now say what was assumed
        warnings.warn(legacy_note, LegacyPolicyWarning, stacklevel=1)
    if warn and env.get("craft") == "ref70_canard" and (meta is None or meta.get("format", 1) < 2):
        warnings.warn(f"{path} was trained on ref70_canard before metadata format 2, when the env put the "
                      "canard's bow height sensor 10 m forward of the CG; the env (as the evaluator always did) "
                      "now flies the canard's own 11 m station, so the model's height observations differ",
                      LegacyPolicyWarning, stacklevel=1)
    return PolicyInfo(path=path, framework=framework, algo=algo, env=env, assumed=assumed, source=source,
                      config_path=cfg_path, metadata=meta or {})


# --------------------------------------------------------------------------------------------------
# Loading (unpickles) and checking an env
# --------------------------------------------------------------------------------------------------

def load_model(info: PolicyInfo) -> Any:
    """Unpickle the model of ``info`` (from :func:`read_policy_info`): SB3's ``load`` on CPU, or RLlib.

    Runs code from the file (module docstring): call it only on models from a trusted source.
    """
    if info.framework == "rllib":
        from .rllib_policy import load_rllib_policy  # needs the [ray] extra; RLlib checkpoints only

        return load_rllib_policy(info.path)
    try:
        import stable_baselines3 as sb3
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise NotImplementedError("loading a saved model needs stable-baselines3 (pip install hydrofoil-env[rl])"
                                  ) from exc
    names = [info.algo] if info.algo is not None else ["ppo", "sac", "td3", "a2c", "ddpg"]
    errors = []
    for name in names:
        try:
            return getattr(sb3, name.upper()).load(info.path, device="cpu")
        except Exception as exc:  # noqa: BLE001 - report every class tried
            errors.append(f"{name}: {exc}")
    raise PolicyFileError(f"{info.path} is not a loadable SB3 model ({'; '.join(errors)[:400]})")


def load_policy(path: str | os.PathLike) -> tuple[Any, dict[str, Any]]:
    """The saved model at ``path`` and the env kwargs to fly it in (metadata checked before unpickling).

    Returns:
        ``(policy, env_kwargs)``: the model (SB3 ``predict`` protocol) and the keyword arguments of
        ``gym.make("hydrofoil_env/Seakeeping-v0", **env_kwargs)`` its metadata records.

    Raises:
        PolicyFileError: for a path that is not a model or metadata that does not fit, before any unpickling.
    """
    info = read_policy_info(path, warn=True)
    return load_model(info), info.env_kwargs


def model_hydro(info: PolicyInfo, craft: str | os.PathLike | None) -> dict[str, Any] | None:
    """The foil-model options to fly the model of ``info`` with on ``craft`` (a ``--craft`` value; None: REF-70).

    Its full ``hydro`` record on the craft it was trained on; on another craft only the options
    that choose the foil model (:data:`~hydrofoil_env.craft.params.HYDRO_MODEL_CHOICES`), so the
    other craft keeps its own foil properties. None when the metadata records none.
    """
    from hydrofoil_env.craft.params import HYDRO_MODEL_CHOICES

    hydro = info.env.get("hydro")
    if hydro is None:
        return None
    if same_craft(info.env.get("craft"), craft):
        return dict(hydro)
    return {k: hydro[k] for k in HYDRO_MODEL_CHOICES if k in hydro}


def same_craft(a: object, b: object) -> bool:
    """Whether two ``craft`` values (None: ``"ref70"``, the default of every face) name the same craft."""
    from hydrofoil_env.craft.craft_file import SHIPPED

    def norm(c: object) -> str:
        c = "ref70" if c is None else os.fspath(c)
        return c if c in SHIPPED else os.path.realpath(os.path.expanduser(c))

    return norm(a) == norm(b)


def env_differences(expected: Mapping[str, Any], actual: Mapping[str, Any],
                    assumed: tuple[str, ...] = ()) -> list[str]:
    """``"key: model X, env Y"`` for each setting of :data:`FLY_KEYS` known to both that differs.

    A key in ``assumed`` (taken from :data:`LEGACY_FALLBACK`) reads ``"key: model X (assumed), env Y"``.
    """
    out = []
    for k in FLY_KEYS:
        if k not in expected or k not in actual or _same(expected[k], actual[k]):
            continue
        note = " (assumed)" if k in assumed else ""
        if k == "hydro" and isinstance(expected[k], Mapping) and isinstance(actual[k], Mapping):
            out += [f"hydro.{o}: model {expected[k].get(o)!r}{note}, env {actual[k].get(o)!r}"
                    for o in sorted(set(expected[k]) | set(actual[k]))
                    if not _same(expected[k].get(o), actual[k].get(o))]
        else:
            out.append(f"{k}: model {expected[k]!r}{note}, env {actual[k]!r}")
    return out


def warn_mismatch(info: PolicyInfo, actual: Mapping[str, Any], *, where: str = "env") -> list[str]:
    """Warn (:class:`PolicyEnvMismatchWarning`) when ``actual`` settings differ from the model's; the differences."""
    diff = env_differences(info.env, actual, info.assumed)
    if diff:
        warnings.warn(f"{info.path} is flown with settings ({where}) that differ from its training env: "
                      + "; ".join(diff), PolicyEnvMismatchWarning, stacklevel=1)
    return diff


def check_env(info: PolicyInfo, env: Any) -> list[str]:
    """:func:`warn_mismatch` against a Seakeeping env (single or vector; reads its ``config``)."""
    cfg = getattr(getattr(env, "unwrapped", env), "config", None)
    if cfg is None:
        raise ValueError(f"{env!r} is not a Seakeeping env (no config)")
    return warn_mismatch(info, {k: getattr(cfg, k) for k in FLY_KEYS}, where="env")
