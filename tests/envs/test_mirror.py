"""The mirror maps: a flight at wave heading -h is the mirror of the one at +h, and the
mirror-equivariant policy is exactly equivariant."""

from __future__ import annotations

import numpy as np
import pytest
from envhelpers import make

from hydrofoil_env.envs.mirror import check_mirror_symmetric, mirror_action, mirror_obs
from hydrofoil_env.envs.spaces import ACTION_NAMES, OBS_NAMES


def test_maps_are_involutions_and_swap_the_forward_flaps():
    o = np.arange(len(OBS_NAMES), dtype=float) + 1.0
    np.testing.assert_array_equal(mirror_obs(mirror_obs(o)), o)
    m = mirror_obs(o)
    assert m[OBS_NAMES.index("phi")] == -o[OBS_NAMES.index("phi")]
    assert m[OBS_NAMES.index("theta")] == o[OBS_NAMES.index("theta")]
    assert m[OBS_NAMES.index("delta_port")] == o[OBS_NAMES.index("delta_stbd")]
    a = np.array([0.1, -0.2, 0.3, 0.4])
    np.testing.assert_array_equal(mirror_action(a), [-0.2, 0.1, 0.3, -0.4])
    np.testing.assert_array_equal(mirror_action(mirror_action(a)), a)
    assert ACTION_NAMES == ("delta_port", "delta_stbd", "delta_single", "delta_rudder")


@pytest.mark.parametrize("control", ["residual", "direct"])
def test_env_at_minus_heading_is_the_mirror_of_plus_heading(control):
    """Same seed, wave heading +40 / -40 deg, mirrored random actions: the observations are mirrors."""
    rng = np.random.default_rng(4)
    acts = rng.uniform(-0.3, 0.3, (60, 4)).astype(np.float32)
    obs = {}
    for h in (40.0, -40.0):
        env = make(control=control, heading_deg=h, sea_state=4)
        o, _ = env.reset(seed=21)
        seq = [o]
        for a in acts:
            o, _, term, trunc, _ = env.step(a if h > 0 else mirror_action(a))
            assert not (term or trunc)
            seq.append(o)
        obs[h] = np.array(seq)
    assert np.abs(obs[40.0][:, OBS_NAMES.index("phi")]).max() > 0.05  # the craft does roll (scaled units)
    np.testing.assert_allclose(obs[-40.0], mirror_obs(obs[40.0]), rtol=0, atol=1e-4)


def test_mirror_symmetric_craft_check():
    from types import SimpleNamespace

    from hydrofoil_env.craft import build_model, ref70

    m = build_model(ref70())
    check_mirror_symmetric(m)
    bad = SimpleNamespace(strip=m.strip, servo=m.servo, sens=np.asarray(m.sens) + np.array([0.0, 0.5, 0.0]))
    with pytest.raises(ValueError, match="centreline"):
        check_mirror_symmetric(bad)


def test_mirror_policy_is_exactly_equivariant(tmp_path):
    pytest.importorskip("stable_baselines3")
    import torch as th
    from stable_baselines3 import PPO

    from agents.hparams import build_algo_kwargs
    from hydrofoil_env.envs.sb3_vec_env import HydrofoilSB3VecEnv

    venv = HydrofoilSB3VecEnv(1, control="residual")
    kw = build_algo_kwargs("ppo", {"policy": "MirrorMlpPolicy", "n_steps": 64, "batch_size": 64,
                                   "policy_kwargs": {"net_arch": [16, 16]}}, n_actions=4)
    model = PPO(env=venv, device="cpu", seed=3, verbose=0, **kw)
    o = np.random.default_rng(2).normal(0, 1, (32, len(OBS_NAMES))).astype(np.float32)
    a, _ = model.predict(o, deterministic=True)
    am, _ = model.predict(mirror_obs(o), deterministic=True)
    np.testing.assert_allclose(am, mirror_action(a), rtol=0, atol=1e-6)
    v = model.policy.predict_values(th.as_tensor(o)).detach().numpy()
    vm = model.policy.predict_values(th.as_tensor(mirror_obs(o))).detach().numpy()
    np.testing.assert_allclose(vm, v, rtol=0, atol=1e-6)
    assert model.policy.log_std.shape == (3,)
    model.save(tmp_path / "m.zip")  # a saved model loads back as the same symmetric policy
    back = PPO.load(tmp_path / "m.zip", device="cpu")
    assert type(back.policy).__name__ == "MirrorMlpPolicy"
    np.testing.assert_array_equal(back.predict(o, deterministic=True)[0], a)
    with pytest.raises(ValueError, match="for ppo"):
        build_algo_kwargs("sac", {"policy": "MirrorMlpPolicy"}, n_actions=4)


def test_shipped_whole_envelope_policy_loads_and_is_mirror_equivariant():
    """agents/policies/ppo_residual_mirror_ss2345: one loader gives the policy and its env; +h and -h alike."""
    pytest.importorskip("stable_baselines3")
    import gymnasium as gym

    import hydrofoil_env  # noqa: F401 - registers the env
    from baselines import load_policy

    policy, env_kwargs = load_policy("agents/policies/ppo_residual_mirror_ss2345/best_model.zip")
    assert type(policy.policy).__name__ == "MirrorMlpPolicy"
    assert env_kwargs["control"] == "residual" and env_kwargs["residual_scale"] == 0.25
    o = np.random.default_rng(7).normal(0, 1, (64, len(OBS_NAMES))).astype(np.float32)
    a, _ = policy.predict(o, deterministic=True)
    np.testing.assert_allclose(policy.predict(mirror_obs(o), deterministic=True)[0], mirror_action(a), atol=1e-6)
    env = gym.make("hydrofoil_env/Seakeeping-v0", sea_state=3, heading_deg=60.0, **env_kwargs)
    obs, _ = env.reset(seed=0)
    for _ in range(20):
        obs, _, term, trunc, _ = env.step(policy.predict(obs, deterministic=True)[0])
        assert not (term or trunc)
