"""Seeded determinism (500-step rollouts across resets) and pickling."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from envhelpers import make
from gymnasium.utils.env_checker import data_equivalence


def rollout(env, seed: int, n_steps: int, action_seed: int = 1):
    rng = np.random.default_rng(action_seed)
    out = [env.reset(seed=seed)]
    for _ in range(n_steps):
        a = rng.uniform(-1, 1, 4).astype(np.float32)
        step = env.step(a)
        out.append(step)
        if step[2] or step[3]:
            out.append(env.reset())
    return out


@pytest.mark.parametrize("kwargs", [dict(sensor_noise=True), dict(sea="shaped_noise", control="residual")],
                         ids=["spectral-direct-noise", "shaped_noise-residual"])
def test_same_seed_bit_identical_500_steps(kwargs):
    a = rollout(make(**kwargs), seed=7, n_steps=500)
    b = rollout(make(**kwargs), seed=7, n_steps=500)
    assert len(a) == len(b)
    assert data_equivalence(a, b, exact=True)


def test_different_seeds_differ():
    a = rollout(make(), seed=1, n_steps=5)
    b = rollout(make(), seed=2, n_steps=5)
    assert not np.array_equal(a[-1][0], b[-1][0])


@pytest.mark.parametrize("sea", ["spectral", "shaped_noise"])
def test_pickle_round_trip(sea):
    env = make(sea=sea, control="residual", sensor_noise=True)
    env.reset(seed=3)
    for _ in range(10):
        env.step(np.full(4, 0.1, np.float32))
    clone = pickle.loads(pickle.dumps(env))
    rng = np.random.default_rng(0)
    for _ in range(30):
        a = rng.uniform(-1, 1, 4).astype(np.float32)
        assert data_equivalence(env.step(a), clone.step(a), exact=True)
    assert data_equivalence(env.reset(), clone.reset(), exact=True)
