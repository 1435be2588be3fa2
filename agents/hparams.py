"""Per-algorithm hyperparameters: rl-zoo-style YAML files (``agents/hyperparams/<algo>.yml``) and ``--set`` overrides.

A file holds one block per environment id; the block's keys are the algorithm's constructor
arguments plus the extra keys of :data:`EXTRA_KEYS`. ``key=value`` overrides (values parsed as
YAML, dotted keys for nested mappings) replace single entries; unknown keys raise ``ValueError``.
"""

from __future__ import annotations

import copy
import inspect
import os
from typing import Any

__all__ = ["ALGOS", "ENV_ID", "EXTRA_KEYS", "MIRROR_POLICY", "algo_class", "apply_overrides", "build_algo_kwargs",
           "load_hyperparams", "parse_override"]

ENV_ID = "hydrofoil_env/Seakeeping-v0"
"""The environment block read from each YAML file."""

ALGOS = ("ppo", "sac", "td3")
"""Supported stable-baselines3 algorithms."""

MIRROR_POLICY = "MirrorMlpPolicy"
"""``policy:`` value that selects :class:`agents.mirror_policy.MirrorMlpPolicy` (PPO only)."""

EXTRA_KEYS = ("policy", "policy_kwargs", "env_kwargs", "max_episode_steps", "action_noise_sigma")
"""Keys that are not constructor arguments of the algorithm (``action_noise_sigma``: off-policy only)."""

HYPERPARAMS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "hyperparams")

_NOT_SETTABLE = ("self", "env", "tensorboard_log", "verbose", "seed", "device", "_init_setup_model", "action_noise")
_ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")


def algo_class(algo: str):
    """The stable-baselines3 class of ``algo`` (``ppo``, ``sac`` or ``td3``)."""
    if algo not in ALGOS:
        raise ValueError(f"--algo must be one of {', '.join(ALGOS)}, got {algo!r}")
    import stable_baselines3 as sb3

    return getattr(sb3, algo.upper())


def allowed_keys(algo: str) -> list[str]:
    """Hyperparameter keys accepted for ``algo`` (constructor arguments + :data:`EXTRA_KEYS`)."""
    params = inspect.signature(algo_class(algo).__init__).parameters
    keys = [k for k in params if k not in _NOT_SETTABLE]
    extra = [k for k in EXTRA_KEYS if k != "action_noise_sigma" or algo != "ppo"]
    return sorted(set(keys) | set(extra))


def load_hyperparams(algo: str, path: str | None = None) -> dict[str, Any]:
    """The hyperparameter block of ``ENV_ID`` from ``path`` (default: the shipped ``<algo>.yml``)."""
    import yaml

    algo_class(algo)
    path = path or os.path.join(HYPERPARAMS_DIR, f"{algo}.yml")
    if not os.path.isfile(path):
        raise ValueError(f"--hyperparams file {path!r} does not exist")
    with open(path, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    if not isinstance(data, dict) or ENV_ID not in data or not isinstance(data[ENV_ID], dict):
        raise ValueError(f"--hyperparams file {path!r} must hold a mapping with a {ENV_ID!r} block")
    hp = copy.deepcopy(data[ENV_ID])
    check_keys(algo, hp, source=path)
    return hp


def check_keys(algo: str, hp: dict[str, Any], *, source: str) -> None:
    """Raise ``ValueError`` for a key ``algo`` does not accept."""
    allowed = allowed_keys(algo)
    bad = sorted(set(hp) - set(allowed))
    if bad:
        raise ValueError(f"unknown {algo} hyperparameter(s) {bad} in {source}; allowed: {', '.join(allowed)}")


def parse_override(text: str) -> tuple[list[str], Any]:
    """``"a.b=value"`` -> (["a", "b"], YAML-parsed value)."""
    import yaml

    if "=" not in text:
        raise ValueError(f"--set expects key=value, got {text!r}")
    key, raw = text.split("=", 1)
    parts = key.strip().split(".")
    if not all(parts):
        raise ValueError(f"--set key must be a dotted name (learning_rate, env_kwargs.residual_scale), got {key!r}")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError as exc:
        raise ValueError(f"--set {key}: cannot parse value {raw!r} ({exc})") from None
    return parts, value


def apply_overrides(algo: str, hp: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """A copy of ``hp`` with each ``key=value`` override applied (top-level keys checked)."""
    out = copy.deepcopy(hp)
    for text in overrides:
        parts, value = parse_override(text)
        check_keys(algo, {parts[0]: None}, source=f"--set {text}")
        node = out
        for p in parts[:-1]:
            if node.get(p) is None:
                node[p] = {}
            if not isinstance(node[p], dict):
                raise ValueError(f"--set {text}: {p!r} is not a mapping")
            node = node[p]
        node[parts[-1]] = value
    return out


def build_algo_kwargs(algo: str, hp: dict[str, Any], n_actions: int) -> dict[str, Any]:
    """Constructor keyword arguments from a hyperparameter block (without env / seed / logging ones).

    Resolves ``policy_kwargs.activation_fn`` by name and ``action_noise_sigma`` into a
    ``NormalActionNoise``; ``env_kwargs`` and ``max_episode_steps`` are left out (they build the env).
    """
    import numpy as np
    import torch.nn as nn

    kw = {k: copy.deepcopy(v) for k, v in hp.items() if k not in ("env_kwargs", "max_episode_steps",
                                                                    "action_noise_sigma")}
    pk = kw.get("policy_kwargs") or {}
    if not isinstance(pk, dict):
        raise ValueError(f"policy_kwargs must be a mapping, got {pk!r}")
    act = pk.get("activation_fn")
    if act is not None:
        if act not in _ACTIVATIONS:
            raise ValueError(f"policy_kwargs.activation_fn must be one of {', '.join(_ACTIVATIONS)}, got {act!r}")
        pk["activation_fn"] = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}[act]
    kw["policy_kwargs"] = pk
    if kw.get("policy") == MIRROR_POLICY:  # the port/starboard-equivariant policy (agents/mirror_policy.py)
        if algo != "ppo":
            raise ValueError(f"policy MirrorMlpPolicy is for ppo (an actor-critic policy), not {algo}")
        from .mirror_policy import MirrorMlpPolicy

        kw["policy"] = MirrorMlpPolicy
    sigma = hp.get("action_noise_sigma")
    if sigma is not None:
        from stable_baselines3.common.noise import NormalActionNoise

        if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or not 0.0 <= sigma <= 1.0:
            raise ValueError(f"action_noise_sigma must be a number in [0, 1], got {sigma!r}")
        kw["action_noise"] = NormalActionNoise(np.zeros(n_actions), np.full(n_actions, float(sigma)))
    return kw
