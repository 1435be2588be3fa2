"""One core, three adapters: make_vec column k == single env (seed + k) at every step incl. autoreset;
sub-env independence; reset_mask; the SB3 adapter's same-step reset."""

from __future__ import annotations

import numpy as np
import pytest
from envhelpers import make, make_vec
from gymnasium.utils.env_checker import data_equivalence

from hydrofoil_env.envs.rewards import REWARD_TERMS
from hydrofoil_env.envs.sb3_vec_env import HydrofoilSB3VecEnv

SEED = 100
CASES = [
    dict(sea="spectral", max_episode_steps=25),
    dict(sea="shaped_noise", control="residual", max_episode_steps=30, sensor_noise=True),
    dict(sea="regular", heading_deg=(-90.0, 90.0), speed_kn=(34.0, 44.0), max_episode_steps=20),
    dict(sea="spectral", control="residual", sea_state=(2, 5), n_components=50, max_episode_steps=15),
]


@pytest.mark.parametrize("kwargs", CASES, ids=["spectral", "shaped_noise-residual-noise", "regular-random",
                                                "spectral-residual-random-sea"])
def test_make_vec_column_equals_single_env(kwargs):
    n = 3
    venv = make_vec(n, **kwargs)
    singles = [make(**kwargs) for _ in range(n)]
    obs, _ = venv.reset(seed=SEED)
    for k, env in enumerate(singles):
        o, _ = env.reset(seed=SEED + k)
        assert np.array_equal(obs[k], o)
    rng = np.random.default_rng(5)
    prev_done = np.zeros(n, dtype=bool)
    n_autoreset = 0
    for _ in range(70):
        a = rng.uniform(-1, 1, (n, 4)).astype(np.float32)
        obs, rew, term, trunc, info = venv.step(a)
        for k, env in enumerate(singles):
            if prev_done[k]:
                o, inf = env.reset()
                r, te, tr = 0.0, False, False
                n_autoreset += 1
            else:
                o, r, te, tr, inf = env.step(a[k])
                for key in REWARD_TERMS + ("az_steering", "foil_submergence", "broached"):
                    # the single env gives Python scalars, the vector env (n,) arrays: compare values and dtypes
                    assert data_equivalence(np.asarray(info[key][k]), np.asarray(inf[key]), exact=True), key
            assert np.array_equal(obs[k], o)
            assert rew[k] == r and term[k] == te and trunc[k] == tr
            assert np.array_equal(venv.batch.x[k], env.unwrapped.batch.x[0])
        prev_done = term | trunc
    assert n_autoreset >= n  # every column went through at least one autoreset


def test_threaded_batch_column_equals_single_env():
    """n >= 16: the core runs the batch in one thread per core (a separately compiled entry); same bits."""
    n, cols = 16, (0, 7, 15)
    venv = make_vec(n, control="residual")
    singles = {k: make(control="residual") for k in cols}
    venv.reset(seed=SEED)
    for k, env in singles.items():
        env.reset(seed=SEED + k)
    rng = np.random.default_rng(9)
    for _ in range(40):
        a = rng.uniform(-0.2, 0.2, (n, 4)).astype(np.float32)
        obs, rew, term, trunc, _ = venv.step(a)
        assert not (term.any() or trunc.any())
        for k, env in singles.items():
            o, r, _, _, _ = env.step(a[k])
            assert np.array_equal(obs[k], o) and rew[k] == r
            assert np.array_equal(venv.batch.x[k], env.unwrapped.batch.x[0])


def test_sub_envs_are_independent():
    n = 4
    a_env = make_vec(n)
    b_env = make_vec(n)
    a_env.reset(seed=1)
    b_env.reset(seed=1)
    rng = np.random.default_rng(0)
    for _ in range(10):
        act = rng.uniform(-0.5, 0.5, (n, 4)).astype(np.float32)
        act_b = act.copy()
        act_b[0] = -act_b[0]  # only sub-env 0 differs
        oa = a_env.step(act)[0]
        ob = b_env.step(act_b)[0]
    assert not np.array_equal(oa[0], ob[0])
    assert np.array_equal(oa[1:], ob[1:])


def test_reset_mask_resets_only_masked():
    venv = make_vec(3)
    obs0, _ = venv.reset(seed=4)
    for _ in range(5):
        obs, *_ = venv.step(np.zeros((3, 4), np.float32))
    mask = np.array([False, True, False])
    obs2, info = venv.reset(options={"reset_mask": mask})
    assert np.array_equal(obs2[[0, 2]], obs[[0, 2]])
    assert not np.array_equal(obs2[1], obs[1])
    assert info["_time"].tolist() == mask.tolist()
    with pytest.raises(ValueError, match="reset_mask"):
        venv.reset(options={"reset_mask": np.array([1, 0, 1])})


def test_sb3_adapter_same_step_reset_equals_single_env():
    n = 2
    kwargs = dict(sea="spectral", max_episode_steps=12)
    venv = HydrofoilSB3VecEnv(n, **kwargs)
    venv.seed(SEED)
    obs = venv.reset()
    singles = [make(**kwargs) for _ in range(n)]
    for k, env in enumerate(singles):
        assert np.array_equal(obs[k], env.reset(seed=SEED + k)[0])
    rng = np.random.default_rng(9)
    n_done = 0
    for _ in range(40):
        a = rng.uniform(-1, 1, (n, 4)).astype(np.float32)
        obs, rew, done, infos = venv.step(a)
        for k, env in enumerate(singles):
            o, r, te, tr, _ = env.step(a[k])
            assert np.float32(r) == rew[k] and (te or tr) == done[k]
            if te or tr:
                n_done += 1
                assert np.array_equal(infos[k]["terminal_observation"], o)
                assert infos[k]["TimeLimit.truncated"] == (tr and not te)
                o, _ = env.reset()
            assert np.array_equal(obs[k], o)
    assert n_done >= n


def test_sb3_ppo_trains_on_adapter():
    from stable_baselines3 import PPO

    venv = HydrofoilSB3VecEnv(8, sea="calm", control="residual", max_episode_steps=40)
    model = PPO("MlpPolicy", venv, n_steps=16, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(256)
    a, _ = model.predict(venv.reset(), deterministic=True)
    assert a.shape == (8, 4)
