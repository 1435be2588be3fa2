"""Gymnasium environments over the batched core: single env, native vector env, SB3 VecEnv adapter.

``HydrofoilSB3VecEnv`` lives in :mod:`hydrofoil_env.envs.sb3_vec_env` (imports stable-baselines3).
"""

from .hydrofoil import HydrofoilEnv
from .hydrofoil_vector import HydrofoilVectorEnv

__all__ = ["HydrofoilEnv", "HydrofoilVectorEnv"]
