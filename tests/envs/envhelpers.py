"""Shared helpers of the environment tests."""

from __future__ import annotations

import gymnasium as gym

import hydrofoil_env  # noqa: F401  (registers the env)

ENV_ID = "hydrofoil_env/Seakeeping-v0"


def make(**kwargs):
    """``gym.make`` of our env (shaped-noise fits are shared through ``fit_shaped_noise``'s memo)."""
    return gym.make(ENV_ID, **kwargs)


def make_vec(num_envs: int, **kwargs):
    """``gym.make_vec`` (vector entry point)."""
    return gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
