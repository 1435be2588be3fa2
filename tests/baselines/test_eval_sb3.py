import gymnasium as gym
import numpy as np
import pytest

from baselines.evaluate import METRIC_KEYS, evaluate

sb3 = pytest.importorskip("stable_baselines3")


class _Spaces(gym.Env):
    observation_space = gym.spaces.Box(-np.inf, np.inf, (16,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(16, np.float32), {}

    def step(self, action):
        return np.zeros(16, np.float32), 0.0, False, False, {}


def test_saved_sb3_model_runs_through_the_same_evaluator(tmp_path):
    model = sb3.PPO("MlpPolicy", _Spaces(), n_steps=8, batch_size=8, seed=0, device="cpu")
    path = tmp_path / "ppo_dummy"
    model.save(path)
    m = evaluate(str(path) + ".zip", sea="calm", duration=5.0, warmup=1.0).metrics
    assert set(METRIC_KEYS) <= set(m)
    assert m["controller"].endswith("ppo_dummy.zip")
