"""Fuzz: 100,000 random env-steps across sea states, headings, speeds and both control modes, vectorised;
observations and rewards stay finite."""

from __future__ import annotations

import numpy as np
import pytest
from envhelpers import make_vec


@pytest.mark.parametrize(("control", "n_envs", "n_steps"), [("direct", 500, 100), ("residual", 500, 100)])  # 2 x 50,000
def test_fuzz_no_nan_or_inf(control, n_envs, n_steps):
    venv = make_vec(n_envs, control=control, sea_state=(0, 7), heading_deg=(-180.0, 180.0), speed_kn=(32.0, 45.0),
                    n_components=4, sensor_noise=True, max_episode_steps=60,
                    physics_dt=0.025)  # 2 RK4 steps per agent step: the fuzz targets the env, not the integrator
    obs, _ = venv.reset(seed=2024)
    rng = np.random.default_rng(1)
    ends = 0
    for _ in range(n_steps):
        a = rng.uniform(-1.0, 1.0, (n_envs, 4)).astype(np.float32)
        obs, rew, term, trunc, info = venv.step(a)
        assert np.isfinite(obs).all() and np.isfinite(rew).all()
        assert venv.observation_space.contains(obs)
        ends += int((term | trunc).sum())
    assert ends > 0
