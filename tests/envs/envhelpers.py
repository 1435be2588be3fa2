"""Shared helpers of the environment tests.

Fitting the shaped-noise filters takes seconds; the tests share fitted filters between env
instances through ``share_fits`` (a test-session dict, not library state).
"""

from __future__ import annotations

import gymnasium as gym

import hydrofoil_env  # noqa: F401  (registers the env)

ENV_ID = "hydrofoil_env/Seakeeping-v0"
_FITS: dict = {}


def share_fits(env) -> None:
    """Give ``env`` (any of our envs or wrappers) the fits fitted so far, and collect its own."""
    batch = env.unwrapped.batch if hasattr(env, "unwrapped") and hasattr(env.unwrapped, "batch") else env.batch
    batch._fits.update(_FITS)
    _FITS_REFS.append(batch._fits)


_FITS_REFS: list = []


def collect_fits() -> None:
    """Keep the fits of the envs made so far for later tests."""
    for d in _FITS_REFS:
        _FITS.update(d)
    _FITS_REFS.clear()


def make(**kwargs):
    """``gym.make`` of our env with shared shaped-noise fits."""
    env = gym.make(ENV_ID, **kwargs)
    share_fits(env)
    return env


def make_vec(num_envs: int, **kwargs):
    """``gym.make_vec`` (vector entry point) with shared shaped-noise fits."""
    env = gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
    share_fits(env)
    return env
