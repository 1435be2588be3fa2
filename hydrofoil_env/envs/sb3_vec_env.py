"""``HydrofoilSB3VecEnv``: a stable-baselines3 ``VecEnv`` over the batched core (imports SB3).

SB3 cannot consume Gymnasium vector envs, so this adapter drives the same
:class:`~hydrofoil_env.envs.mdp.Batch` as ``HydrofoilEnv`` and ``HydrofoilVectorEnv`` with SB3's
semantics: same-step reset (a finished sub-env is reset inside ``step_wait``; its last observation
is in ``info["terminal_observation"]``), ``info["TimeLimit.truncated"]`` for truncations, seeds
and options taken at the next ``reset()`` (``seed(s)`` gives sub-env i the seed ``s + i``).

Example::

    from stable_baselines3 import PPO
    from hydrofoil_env.envs.sb3_vec_env import HydrofoilSB3VecEnv

    venv = HydrofoilSB3VecEnv(8, control="residual", sea_state=4)
    PPO("MlpPolicy", venv).learn(100_000)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvStepReturn

from ..validation import check_int
from . import spaces
from .mdp import Batch, make_config
from .rewards import REWARD_TERMS

__all__ = ["HydrofoilSB3VecEnv"]


class HydrofoilSB3VecEnv(VecEnv):
    """``num_envs`` Seakeeping episodes as one SB3 ``VecEnv`` (keyword arguments as ``HydrofoilEnv``).

    Args:
        num_envs: Number of sub-envs.
        max_episode_steps: Truncation length [agent steps] (default 1000 = 50 s at 20 Hz).
        render_mode: None or "rgb_array" (frames of the first min(num_envs, 4) sub-envs).
        full_info: Also put the reward terms and the physical quantities in every sub-env's info
            dict (costs O(num_envs) dict writes per step; off by default).
        **kwargs: Environment arguments (see ``HydrofoilEnv``).
    """

    def __init__(self, num_envs: int = 1, *, max_episode_steps: int | None = 1000, render_mode: str | None = None,
                 full_info: bool = False, **kwargs: Any) -> None:
        num_envs = check_int("num_envs", num_envs, 1, 1_000_000)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.full_info = bool(full_info)
        self.config = make_config(max_episode_steps=max_episode_steps, **kwargs)
        self._batch = Batch(self.config, num_envs)
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._actions: np.ndarray | None = None
        self.dt = self.config.dt
        super().__init__(num_envs, spaces.observation_space(), spaces.action_space())

    @property
    def batch(self) -> Batch:
        """The underlying batch (model, core state, sea view)."""
        return self._batch

    def _infos(self, info: dict[str, np.ndarray], rows: Sequence[int]) -> list[dict[str, Any]]:
        if not self.full_info:
            return [{} for _ in rows]
        keys = [k for k in info if k in REWARD_TERMS or not k.startswith("_")]
        return [{k: info[k][j] for k in keys} for j in range(len(rows))]

    def reset(self):
        """Reset every sub-env (using seeds from ``seed()`` and options from ``set_options()``)."""
        n = self.num_envs
        for i in range(n):
            if self._seeds[i] is not None:
                self._rngs[i] = seeding.np_random(int(self._seeds[i]))[0]
        opts = [o or None for o in self._options]
        obs = np.zeros((n, spaces.N_OBS), np.float32)
        self.reset_infos = [{} for _ in range(n)]
        groups: dict[str, list[int]] = {}
        for i, o in enumerate(opts):
            groups.setdefault(repr(sorted(o.items())) if o else "", []).append(i)
        for rows in groups.values():
            r = np.asarray(rows)
            o, info = self._batch.reset_rows(r, [self._rngs[i] for i in rows], opts[rows[0]])
            obs[r] = o
            for j, d in zip(rows, self._infos(info, rows), strict=True):
                self.reset_infos[j] = d
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Store the (num_envs, 4) actions for :meth:`step_wait`."""
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        """Step every sub-env; finished ones are reset at once (same-step reset)."""
        if self._actions is None:
            raise gym.error.ResetNeeded("call step_async(actions) before step_wait()")
        a = spaces.validate_action(self._actions, self.num_envs)
        self._actions = None
        obs, reward, terminated, truncated, info = self._batch.step(a)
        dones = terminated | truncated
        infos = self._infos(info, range(self.num_envs))
        rows = np.flatnonzero(dones)
        if rows.size:
            for i in rows:
                infos[i]["terminal_observation"] = obs[i].copy()
                infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            obs_r, info_r = self._batch.reset_rows(rows, [self._rngs[i] for i in rows], None)
            obs[rows] = obs_r
            for j, d in zip(rows, self._infos(info_r, list(rows)), strict=True):
                self.reset_infos[j] = d
        return obs, reward.astype(np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release."""

    def get_images(self) -> Sequence[np.ndarray | None]:
        """RGB frames of the first min(num_envs, 4) sub-envs (``render_mode="rgb_array"``)."""
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        from .render import render_frame

        b = self._batch
        return [render_frame(b.model, b.x[i], b.sea.view, i, float(b.time[i])) for i in range(min(self.num_envs, 4))]

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The attribute of this adapter (the same for every sub-env)."""
        return [getattr(self, attr_name) for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Sub-envs share one batch: only whole-env attributes can be set."""
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None,
                   **method_kwargs: Any) -> list[Any]:
        """Call a method of this adapter once per requested index."""
        return [getattr(self, method_name)(*method_args, **method_kwargs) for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        """Sub-envs are never Gymnasium-wrapped."""
        return [False for _ in self._indices(indices)]
