"""``HydrofoilVectorEnv``: n Seakeeping envs in one batched core (Gymnasium ``VectorEnv``, next-step autoreset)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..validation import check_int
from . import spaces
from .mdp import Batch, make_config

__all__ = ["HydrofoilVectorEnv", "seed_list"]


def seed_list(seed: int | list[int | None] | None, n: int) -> list[int | None]:
    """Per-sub-env seeds: ``seed + i`` for an int (Gymnasium's Sync/Async convention), a list as is."""
    if seed is None:
        return [None] * n
    if isinstance(seed, (list, tuple)):
        if len(seed) != n:
            raise ValueError(f"seed list must have num_envs = {n} entries, got {len(seed)}")
        return list(seed)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, a list of them, or None, got {seed!r}")
    return [int(seed) + i for i in range(n)]


def _info_with_masks(info: dict[str, np.ndarray], mask: np.ndarray) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for k, v in info.items():
        out[k] = v
        out["_" + k] = mask
    return out


class HydrofoilVectorEnv(VectorEnv):
    """``num_envs`` independent Seakeeping episodes stepped together by the batched core.

    Same keyword arguments, spaces, reward and episode end as :class:`~hydrofoil_env.envs.hydrofoil.HydrofoilEnv`
    (whose docstring is the spec), through the same code (:class:`~hydrofoil_env.envs.mdp.Batch`):
    column k equals a single env seeded with ``seed + k`` at every step. ``max_episode_steps``
    (default 1000) truncates inside the vector env.

    Autoreset is next-step (``metadata["autoreset_mode"]``): the step after a sub-env terminates or
    truncates resets it, returning its first observation with reward 0 and both flags False.
    ``reset(options={"reset_mask": mask, ...})`` resets only the masked sub-envs. ``info`` is a dict
    of (num_envs, ...) arrays with ``_key`` masks.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, *, max_episode_steps: int | None = 1000, render_mode: str | None = None,
                 **kwargs: Any) -> None:
        num_envs = check_int("num_envs", num_envs, 1, 1_000_000)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.num_envs = num_envs
        self.render_mode = render_mode
        self.config = make_config(max_episode_steps=max_episode_steps, **kwargs)
        self.metadata = {**self.metadata, "render_fps": int(round(self.config.agent_hz))}
        self._batch = Batch(self.config, self.num_envs)
        self.single_action_space = spaces.action_space()
        self.single_observation_space = spaces.observation_space()
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.dt = self.config.dt
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._prev_done = np.zeros(self.num_envs, dtype=bool)
        self._ready = False

    @property
    def batch(self) -> Batch:
        """The underlying batch (model, core state, sea view)."""
        return self._batch

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None):
        """Reset all sub-envs (or those in ``options["reset_mask"]``); sub-env i is seeded with ``seed + i``."""
        super().reset(seed=seed if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) else None)
        options = dict(options) if options else {}
        mask = options.pop("reset_mask", None)
        if mask is None:
            rows = np.arange(self.num_envs)
        else:
            m = np.asarray(mask)
            if m.dtype != bool or m.shape != (self.num_envs,):
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({self.num_envs},), got "
                                 f"{m.dtype} {m.shape}")
            if not self._ready and not m.all():
                raise ValueError("the first reset must reset every sub-env (reset_mask all True)")
            rows = np.flatnonzero(m)
        seeds = seed_list(seed, self.num_envs)
        for i in rows:
            if seeds[i] is not None or not self._ready:
                self._rngs[i] = seeding.np_random(seeds[i])[0]
        obs_rows, info_rows = self._batch.reset_rows(rows, [self._rngs[i] for i in rows], options or None)
        obs = self._last_obs if self._ready else np.zeros((self.num_envs, spaces.N_OBS), np.float32)
        obs = obs.copy()
        obs[rows] = obs_rows
        self._last_obs = obs
        self._prev_done[rows] = False
        self._ready = True
        info = {}
        for k, v in info_rows.items():
            full = np.zeros((self.num_envs, *v.shape[1:]), dtype=v.dtype)
            full[rows] = v
            info[k] = full
        m = np.zeros(self.num_envs, dtype=bool)
        m[rows] = True
        return obs, _info_with_masks(info, m)

    def step(self, actions: Any):
        """Step every sub-env; those that ended on the previous step are reset instead (next-step autoreset)."""
        if not self._ready:
            raise gym.error.ResetNeeded("call reset() before step()")
        a = spaces.validate_action(actions, self.num_envs)
        obs, reward, terminated, truncated, info = self._batch.step(a)
        done_rows = np.flatnonzero(self._prev_done)
        if done_rows.size:
            obs_r, info_r = self._batch.reset_rows(done_rows, [self._rngs[i] for i in done_rows], None)
            obs[done_rows] = obs_r
            reward[done_rows] = 0.0
            terminated[done_rows] = False
            truncated[done_rows] = False
            for k, v in info.items():
                if k in info_r:
                    v[done_rows] = info_r[k]
                else:
                    v[done_rows] = 0
        self._prev_done = terminated | truncated
        self._last_obs = obs
        return obs, reward, terminated, truncated, _info_with_masks(info, np.ones(self.num_envs, dtype=bool))

    def render(self):
        """Frames (tuple of RGB arrays) of the first min(num_envs, 4) sub-envs (``rgb_array``)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without render_mode; pass render_mode='rgb_array'")
            return None
        from .render import render_frame

        b = self._batch
        return tuple(render_frame(b.model, b.x[i], b.sea.view, i, float(b.time[i]))
                     for i in range(min(self.num_envs, 4)))

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""
