"""A saved stable-baselines3 model flown by the evaluator (loaded lazily; SB3 is an optional extra).

The model sees the Gymnasium environment's observation (``hydrofoil_env.envs.spaces.observe``:
16 scaled channels built from the measured sensors, the heading error and the actuator
positions) and returns the env's ``Box(-1, 1, (4,))`` action. ``control="direct"`` maps it to the
surfaces (action x limit, throttle held at trim, as the env's direct mode does);
``control="residual"`` adds ``residual_scale`` x action x limit to the ACS command (the env's
residual mode).
"""

from __future__ import annotations

import numpy as np

from hydrofoil_env.craft.model import CraftModel
from hydrofoil_env.sim.trim import TrimResult
from hydrofoil_env.validation import check_choice, check_range

from .acs_policy import AcsPolicy, trim_bow_height

__all__ = ["SB3SensorPolicy"]


def _load(path: str):
    """The saved model at ``path`` (SB3 ``.zip`` or RLlib folder) and its :class:`~baselines.policy_io.PolicyInfo`.

    The metadata is read and checked first (:func:`baselines.policy_io.read_policy_info`: text only);
    only then is the model unpickled. Settings a legacy ``config.json`` lacks are marked "assumed" in
    the evaluator's mismatch warning rather than warned here (once per flight would be noise).
    """
    from .policy_io import load_model, read_policy_info

    info = read_policy_info(path, warn=False)
    return load_model(info), info


class SB3SensorPolicy:
    """Adapter: saved SB3 model -> ``simulate`` command via the env's observation layout.

    Args:
        path: Saved model (``.zip``).
        model: Craft model.
        tr: Trim at the evaluation speed.
        dt: Controller period [s].
        control: ``"direct"`` or ``"residual"`` (must match how the model was trained).
        residual_scale: Residual-mode scale (env default 0.25).
        acs_tuning: ACS tuning under the residual.
        heading: Wave heading [rad] the residual ACS is set for (its crest terms, as in the env).

    Attributes:
        info: The model's metadata (:class:`~baselines.policy_io.PolicyInfo`), read before it was unpickled.
    """

    def __init__(self, path: str, model: CraftModel, tr: TrimResult, *, dt: float = 0.05, control: str = "direct",
                 residual_scale: float = 0.25, acs_tuning: str = "default", heading: float = 0.0) -> None:
        try:
            from hydrofoil_env.envs import spaces
        except ImportError as exc:  # pragma: no cover - env not installed
            raise NotImplementedError("evaluating a saved model needs hydrofoil_env.envs (the Gymnasium env)") from exc
        check_choice("control", control, ("direct", "residual"))
        self.residual_scale = check_range("residual_scale", residual_scale, 0.0, 2.0)
        self._spaces = spaces
        self.sb3, self.info = _load(path)
        self.model = model
        self.trim = tr
        self.control = control
        self.limits = spaces.action_limits(model)
        self.scales = spaces.obs_scales(model)
        self.bow_height = trim_bow_height(model, tr)
        self.acs = (AcsPolicy(model, tuning=acs_tuning, trim_result=tr, dt=dt, heading=heading)
                    if control == "residual" else None)

    def command(self, t: float, measured: np.ndarray, x: np.ndarray, state: object) -> tuple[np.ndarray, object]:
        """Evaluator hook: (n, 5) command from the measured sensors and the core state x."""
        n = measured.shape[0]
        obs = self._spaces.observe(measured, x, np.full(n, self.bow_height), np.full(n, self.trim.speed),
                                   np.zeros(n), self.scales)
        action, _ = self.sb3.predict(obs[0] if n == 1 else obs, deterministic=True)
        action = np.clip(np.asarray(action, dtype=float).reshape(n, 4), -1.0, 1.0)
        # the env's own action mapping (envs.spaces.action_to_surfaces), so a model flies here as it trained
        if self.acs is None:
            u = np.repeat(self.trim.command[None, :], n, axis=0)
            u[:, :4] = self._spaces.action_to_surfaces(action, self.limits)
            return u, state
        u, state = self.acs.command(t, measured, x, state)
        u = u.copy()
        u[:, :4] = u[:, :4] + self._spaces.action_to_surfaces(action, self.limits, self.residual_scale)
        return u, state
