"""API conformance: registration, both env checkers with zero warnings, spaces, render, docstring."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from envhelpers import ENV_ID, make, make_vec
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from hydrofoil_env.envs import HydrofoilEnv, HydrofoilVectorEnv
from hydrofoil_env.envs.rewards import REWARD_TERMS
from hydrofoil_env.envs.spaces import N_OBS, OBS_NAMES

SEAS = ("calm", "regular", "shaped_noise", "spectral")


def test_registration():
    spec = gym.spec(ENV_ID)
    assert spec.entry_point == "hydrofoil_env.envs.hydrofoil:HydrofoilEnv"
    assert spec.vector_entry_point == "hydrofoil_env.envs.hydrofoil_vector:HydrofoilVectorEnv"
    assert spec.max_episode_steps == 1000
    env = gym.make(ENV_ID)
    assert isinstance(env.unwrapped, HydrofoilEnv)
    venv = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(venv, HydrofoilVectorEnv)
    assert venv.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    assert venv.config.max_episode_steps == 1000


@pytest.mark.parametrize("control", ["direct", "residual"])
@pytest.mark.parametrize("sea", SEAS)
def test_checkers_zero_warnings(sea, control):
    env = make(sea=sea, control=control, render_mode="rgb_array" if sea == "spectral" else None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=sea != "spectral")
        sb3_check_env(env.unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []


def test_spaces_and_info():
    env = make()
    assert env.action_space == gym.spaces.Box(-1, 1, (4,), np.float32)
    assert env.observation_space.shape == (N_OBS,) == (len(OBS_NAMES),)
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    obs, r, term, trunc, info = env.step(np.zeros(4, np.float32))
    for k in REWARD_TERMS:
        assert k in info
    assert r == pytest.approx(sum(float(info[k]) for k in REWARD_TERMS), rel=1e-12, abs=1e-12)
    assert info["foil_submergence"].shape == (3,) and info["broached"].shape == (3,)
    for k in ("az_steering", "pitch", "roll", "bow_height", "hull_contact", "keel_clearance"):
        assert k in info
    assert env.unwrapped.dt == pytest.approx(0.05)


def test_calm_trim_is_equilibrium():
    env = make(sea="calm")
    env.reset(seed=0)
    for _ in range(20):
        obs, r, term, trunc, info = env.step(np.zeros(4, np.float32))
    # direct zero action ~ trim flaps (a few thousandths of a rad): the craft stays foilborne
    assert not term
    assert abs(info["az_steering"]) < 0.5


def test_render_rgb_array():
    env = make(render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.zeros(4, np.float32))
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.std() > 0
    venv = make_vec(2, render_mode="rgb_array")
    venv.reset(seed=0)
    frames = venv.render()
    assert len(frames) == 2 and frames[0].shape == frame.shape


def test_docstring_is_the_spec():
    doc = HydrofoilEnv.__doc__
    for section in ("## Description", "## Action Space", "## Observation Space", "## Rewards", "## Starting State",
                    "## Episode End", "## Arguments", "## Version History"):
        assert section in doc
    for k in REWARD_TERMS:
        assert k in doc
