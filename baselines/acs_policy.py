"""The ACS and the trim-hold controller as policies with the stable-baselines3 predict protocol.

``policy.predict(observation, state=None, episode_start=None, deterministic=True) -> (action, state)``
is what SB3's ``BasePolicy`` / ``BaseAlgorithm`` expose, so the evaluator runs a learned model and
these baselines through the same code path. The recurrent ``state`` is the ACS controller state
``(n, NS_ACS)``; rows whose ``episode_start`` is true are reset to the trim.

Observation: the raw sensor vector ``(n, 11)`` (or ``(11,)``) in ``SENSOR_NAMES`` order, SI. (The
Gymnasium environment's observation is built over the same sensors; ``obs_to_sensors`` is the
hook where its layout is undone, identity until the env's table is fixed.)

Output (``output=``): ``"command"`` = the full ``(n, 5)`` command (four actuators [rad] and the
throttle [0, 1]) that ``simulate`` takes; ``"action"`` = the env's ``Box(-1, 1, (4,))`` actuator
action, i.e. the four actuator commands divided by their position limits (throttle dropped).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from hydrofoil_env.control.acs import (
    AcsParams,
    acs_command,
    acs_reset,
    overtaking_weight,
    quartering_weight,
    trough_equivalent,
)
from hydrofoil_env.control.design import acs_for_craft
from hydrofoil_env.craft.model import CraftModel, build_model
from hydrofoil_env.craft.params import CraftParams, ref70
from hydrofoil_env.sim.trim import TrimResult, trim
from hydrofoil_env.validation import check_choice, check_range

__all__ = ["AcsPolicy", "TrimPolicy", "trim_bow_height"]

OUTPUTS = ("command", "action")
SetpointFn = Callable[[float], np.ndarray]


def trim_bow_height(model: CraftModel, tr: TrimResult) -> float:
    """Bow height sensor reading at the trim (calm water) [m]: the ACS height setpoint."""
    from hydrofoil_env.craft.layout import D_SENS
    from hydrofoil_env.sea.core_view import calm_view
    from hydrofoil_env.sim.core import evaluate

    _, diag = evaluate(model, tr.state, tr.command, calm_view(1))
    return float(diag[0, D_SENS + 9])


def _as_batch(observation: np.ndarray) -> tuple[np.ndarray, bool]:
    obs = np.asarray(observation, dtype=float)
    single = obs.ndim == 1
    if single:
        obs = obs[None, :]
    if obs.ndim != 2 or obs.shape[1] != 11:
        raise ValueError(f"observation must have shape (11,) or (n, 11) (SENSOR_NAMES order), "
                         f"got {np.shape(observation)}")
    return obs, single


class _Base:
    """Shared setup: craft, trim, setpoint, output scaling."""

    def __init__(self, craft: CraftParams | CraftModel | None, *, speed: float | None, output: str,
                 trim_result: TrimResult | None) -> None:
        check_choice("output", output, OUTPUTS)
        params = ref70() if craft is None else craft
        self.model = params if isinstance(params, CraftModel) else build_model(params)
        if speed is not None:
            check_range("speed", speed, 2.0, 40.0, unit="m/s")
        self.trim = trim_result if trim_result is not None else trim(self.model, speed=speed)
        self.output = output
        self.bow_height = trim_bow_height(self.model, self.trim)
        self._limits = np.asarray(self.model.servo)[:, 2].copy()

    def _out(self, cmd: np.ndarray, single: bool) -> np.ndarray:
        out = cmd if self.output == "command" else np.clip(cmd[:, :4] / self._limits, -1.0, 1.0).astype(np.float32)
        return out[0] if single else out


class TrimPolicy(_Base):
    """``--controller none``: the trim controls held (no feedback at all).

    Args:
        craft: Craft parameters or model (default REF-70).
        speed: Trim speed [m/s] (default the design speed).
        output: ``"command"`` or ``"action"``.
        trim_result: A precomputed trim (skips the solve).
    """

    def __init__(self, craft: CraftParams | CraftModel | None = None, *, speed: float | None = None,
                 output: str = "command", trim_result: TrimResult | None = None) -> None:
        super().__init__(craft, speed=speed, output=output, trim_result=trim_result)

    def command(self, t: float, measured: np.ndarray, x: np.ndarray, state: object) -> tuple[np.ndarray, object]:
        """Evaluator hook: (n, 5) command from the measured sensors (see ``baselines.evaluate``)."""
        return np.repeat(self.trim.command[None, :], np.shape(measured)[0], axis=0), state

    def predict(self, observation: np.ndarray, state: np.ndarray | None = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True):
        """Trim command for every craft; ``state`` passes through unchanged."""
        obs, single = _as_batch(observation)
        cmd = np.repeat(self.trim.command[None, :], obs.shape[0], axis=0)
        return self._out(cmd, single), state


class AcsPolicy(_Base):
    """The paper's ACS over the raw sensor vector, as an SB3-style policy.

    Args:
        craft: Craft parameters or model (default REF-70).
        tuning: ``"default"`` or ``"paper"`` (see :func:`hydrofoil_env.control.acs.acs_params`).
        speed: Trim and speed setpoint [m/s] (default the design speed).
        dt: Controller period [s] (0.05 = 20 Hz: the env's default agent rate).
        yaw_rate: Helm command [rad/s], or a function of time ``t [s] -> r_c [rad/s]``.
        output: ``"command"`` or ``"action"``.
        params: Explicit :class:`AcsParams` (overrides ``tuning``).
        trim_result: A precomputed trim.
        heading: Wave heading relative to the course [rad] (0 head sea, pi following): the
            operator's sea-direction setting, which weights the crest terms
            (:func:`~hydrofoil_env.control.acs.overtaking_weight`) and the quartering-sea ride
            height (:func:`~hydrofoil_env.control.acs.quartering_weight`).
    """

    def __init__(self, craft: CraftParams | CraftModel | None = None, *, tuning: str = "default",
                 speed: float | None = None, dt: float = 0.05, yaw_rate: float | SetpointFn = 0.0,
                 output: str = "command", params: AcsParams | None = None,
                 trim_result: TrimResult | None = None, heading: float = 0.0) -> None:
        super().__init__(craft, speed=speed, output=output, trim_result=trim_result)
        # REF-70 flies its tuned gains; another craft gains designed for it (control.design.acs_for_craft)
        self.params = params if params is not None else acs_for_craft(self.model, tuning=tuning,
                                                                      trim_result=self.trim)[0]
        self.dt = check_range("dt", dt, 0.0, 1.0, lo_open=True, unit="s")
        self.yaw_rate = yaw_rate
        self.speed_setpoint = self.trim.speed
        self.heading = check_range("heading", heading, -2.0 * math.pi, 2.0 * math.pi, unit="rad")
        self.crest_weight = float(overtaking_weight(self.heading))
        self.quartering_weight = float(quartering_weight(self.heading))

    def linearised(self, sigma_h: float) -> AcsPolicy:
        """This ACS with its trough ramp statistically linearised for a height-excess RMS ``sigma_h`` [m].

        The hook of :func:`hydrofoil_env.analysis.superposition.statistical_discrete_method`
        (see :func:`~hydrofoil_env.control.acs.trough_equivalent`).
        """
        return AcsPolicy(self.model, dt=self.dt, yaw_rate=self.yaw_rate, output=self.output,
                         params=trough_equivalent(self.params, sigma_h), trim_result=self.trim, heading=self.heading)

    def setpoint(self, t: float) -> np.ndarray:
        """(5,) setpoint at time t: bow height [m], yaw rate [rad/s], speed [m/s], crest and quartering weights."""
        r = self.yaw_rate(t) if callable(self.yaw_rate) else float(self.yaw_rate)
        return np.array([self.bow_height, r, self.speed_setpoint, self.crest_weight, self.quartering_weight])

    def initial_state(self, n: int) -> np.ndarray:
        """(n, NS_ACS) controller state at the trim."""
        return acs_reset(self.params, np.repeat(self.trim.command[None, :], n, axis=0))

    def command(self, t: float, measured: np.ndarray, x: np.ndarray, state: np.ndarray | None
                ) -> tuple[np.ndarray, np.ndarray]:
        """Evaluator hook: (n, 5) command and new state from the measured sensors at time t [s]."""
        s = self.initial_state(np.shape(measured)[0]) if state is None else state
        return acs_command(self.params, s, measured, self.setpoint(t), self.dt)

    def predict(self, observation: np.ndarray, state: np.ndarray | None = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True, *, t: float = 0.0):
        """One ACS step.

        Args:
            observation: (11,) or (n, 11) sensor readings [SI].
            state: (n, NS_ACS) controller state, or ``None`` (= a fresh trim state).
            episode_start: (n,) bools: rows to reset before this step.
            deterministic: Ignored (the ACS is deterministic).
            t: Time [s] (only used by a time-varying helm command).

        Returns:
            (action or command, new state); nothing passed in is modified.
        """
        obs, single = _as_batch(observation)
        n = obs.shape[0]
        s = self.initial_state(n) if state is None else np.asarray(state, dtype=float)
        if episode_start is not None:
            reset = np.asarray(episode_start, dtype=bool).reshape(-1)
            if reset.any():
                s = np.where(reset[:, None], self.initial_state(n), s)
        cmd, s_new = acs_command(self.params, s, obs, self.setpoint(t), self.dt)
        return self._out(cmd, single), s_new
