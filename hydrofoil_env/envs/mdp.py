"""The batched MDP of the Seakeeping environment over :mod:`hydrofoil_env.sim.core`.

One implementation serves the single env (a batch of one), the Gymnasium vector env and the SB3
VecEnv adapter: :class:`EnvConfig` (validated keyword arguments, SI inside), :class:`Batch` (the
state of n craft with ``reset_rows`` and ``step``). Per agent step, whatever n is, Python makes a
fixed number of calls: the ACS law (residual mode), one core call of ``n_substeps`` RK4 steps
that also returns the sensors and diagnostics at the new instant
(:func:`~hydrofoil_env.sim.core.advance_final`; equal to :func:`~hydrofoil_env.sim.core.evaluate`
there), and one fused kernel (:func:`~hydrofoil_env.envs.step_kernel.finish_step`: finiteness, then
:func:`~hydrofoil_env.envs.step_kernel.post_step`) for the
measured sensors, observation, reward terms, episode end and the ``info`` buffers. The core
samples the sea once per agent step by default (``sea_sampling="call"``; ``"step"`` = once per
RK4 step, ``"stage"`` = exact sea at every RK4 stage) in a spectral sea of 100 components
(:data:`ENV_COMPONENTS`, :data:`ENV_SEA_SAMPLING`). Only
resets (and the streaming extension of the shaped-noise tables, every ``SHAPED_NOISE_CHUNK``
seconds per craft) loop over craft in Python.

Randomness: each craft row owns a ``numpy.random.Generator`` (the single env's ``np_random``,
or the vector env's per-sub-env generators). A reset of row i draws, in this order, from its
generator only: the randomised episode conditions, the sea realisation, the sensor-noise key.
So a row's episode depends only on its own seed, never on the batch around it. Sensor noise is
counter-based (:mod:`hydrofoil_env.craft.sensor_noise`, the one model ``simulate`` uses too: a hash
of the row's key, the step index and the channel), so it needs no generator calls per step and is
identical in every batch layout.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from ..constants import KNOT, G, kn_to_mps
from ..craft.layout import (
    C_THROTTLE,
    D_SENS,
    D_STRIP_H,
    IPSI,
    N_SENS,
    SENSOR_NAMES,
)
from ..craft.model import P_MASS, P_SENSOR_LAG, CraftModel, build_model
from ..craft.sensor_noise import draw_noise_keys, sensor_noise
from ..sea.factory import make_sea
from ..sim.core import advance_final, evaluate
from ..sim.state import CoreState
from ..sim.trim import TrimResult, trim
from . import spaces
from .config import (  # noqa: F401 - re-exported
    _LIMITS,
    CRAFTS,
    ENV_COMPONENTS,
    ENV_SEA_SAMPLING,
    EPISODE_KEYS,
    INFO_KEYS,
    SEA_SELECTORS,
    SENSOR_NOISE_RMS,
    SHAPED_NOISE_CHUNK,
    SPEED_KN_RANGE,
    STEP_INFO_KEYS,
    EnvConfig,
    Episode,
    draw_episode,
    make_config,
    merge_options,
)
from .rewards import weight_vector
from .sea_batch import SeaBatch  # noqa: F401 - re-exported
from .step_kernel import (  # noqa: F401  (the thresholds are part of this module's interface)
    MAX_HULL_LOAD,
    MAX_KEEL_IMMERSION,
    MAX_PITCH,
    MAX_ROLL,
    MIN_FOIL_DEPTH,
    MIN_SPEED_FRACTION,
    N_FLAG,
    N_FLOAT,
    SHAPED_NOISE_HEADING_TOL,
    SHAPED_NOISE_SPEED_TOL,
    direct_command,
    finish_step,
    info_row,
    info_views,
    nonfinite_rows,
    post_step,
    prepare_direct,
    step_times,
)

__all__ = [
    "CRAFTS",
    "ENV_COMPONENTS",
    "ENV_SEA_SAMPLING",
    "EPISODE_KEYS",
    "INFO_KEYS",
    "SENSOR_NOISE_RMS",
    "Batch",
    "EnvConfig",
    "make_config",
]


# ---------------------------------------------------------------------------------------------
# the batch


def _craft_params(cfg: EnvConfig):
    """The craft of ``cfg`` (its ``hydro`` options applied): its own sensor stations, the env's sensor noise."""
    params = cfg.craft_params
    noise = SENSOR_NOISE_RMS if cfg.sensor_noise else dict.fromkeys(SENSOR_NOISE_RMS, 0.0)
    return replace(params, sensors=replace(params.sensors, **noise))


class Batch:
    """State and dynamics of n craft: the MDP shared by every env class.

    Args:
        cfg: Validated configuration.
        n: Number of craft.
    """

    def __init__(self, cfg: EnvConfig, n: int) -> None:
        self.cfg = cfg
        self.n = n
        self.model: CraftModel = build_model(_craft_params(cfg))
        if float(self.model.scal[P_SENSOR_LAG]) != 0.0:
            raise ValueError("sensor lag is not supported by the environment (SensorParams.lag must be 0)")
        self.limits = spaces.action_limits(self.model)
        self.scales = spaces.obs_scales(self.model)
        self.noise_rms = np.asarray(self.model.sensor_noise, dtype=float)
        self.weight = float(self.model.scal[P_MASS]) * G
        foil = self.model.foil_of_strip.astype(int)
        self._foil_strips = [np.flatnonzero(foil == k) + D_STRIP_H for k in range(3)]
        self._foil_cols = np.full((3, max(c.size for c in self._foil_strips)), -1, dtype=np.int64)
        for k, cols in enumerate(self._foil_strips):
            self._foil_cols[k, :cols.size] = cols
        self._foil_count = np.array([c.size for c in self._foil_strips], dtype=np.int64)
        self._trims: dict[float, tuple[TrimResult, float]] = {}
        self._acs = None
        if cfg.control == "residual":
            from ..control.acs import acs_command, acs_reset, overtaking_weight, quartering_weight
            from ..control.design import acs_for_craft

            self._acs = (acs_reset, acs_command, overtaking_weight, quartering_weight)  # pickle by reference
            self.acs_p = acs_for_craft(self.model, tuning=cfg.acs_tuning)[0]  # REF-70's gains, or designed
        self.sea = SeaBatch(cfg.sea, n, cfg.n_components, cfg.physics_dt, cfg.sea_ramp_s)
        tr, _ = self.trim_at(kn_to_mps(40.0))
        self.x = np.repeat(tr.state.x, n, axis=0)
        self.aux = np.repeat(tr.state.aux, n, axis=0)
        self.steps = np.zeros(n, dtype=np.int64)
        self.u = np.repeat(tr.command[None, :], n, axis=0)
        self.h_set = np.zeros(n)
        self.v_set = np.full(n, tr.speed)
        self.theta0 = np.zeros(n)
        self.psi_ref = np.zeros(n)
        self.noise_key = np.zeros(n, dtype=np.uint64)
        self.measured = np.zeros((n, N_SENS))
        self.acs_state: np.ndarray | None = None
        self.episodes: list[Episode | None] = [None] * n
        self.sn_speed = np.zeros(n)
        self.crest_w = np.zeros(n)  # the residual ACS's overtaking-sea weight (control.acs.overtaking_weight)
        self.quart_w = np.zeros(n)  # and its quartering-sea weight (control.acs.quartering_weight)
        self._wv = weight_vector(cfg.reward_weights)
        self._no_noise = np.zeros((0, N_SENS))
        self._max_steps = 0 if cfg.max_episode_steps is None else int(cfg.max_episode_steps)
        self._last_info = (np.zeros((N_FLOAT, n)), np.zeros((N_FLAG, n), dtype=bool))

    # ---- helpers -------------------------------------------------------------------------

    def trim_at(self, speed: float) -> tuple[TrimResult, float]:
        """Trim at ``speed`` [m/s] (cached) and the calm-water bow-height reading there [m]."""
        key = float(speed)
        if key not in self._trims:
            try:
                tr = trim(self.model, speed=key)
            except (ValueError, np.linalg.LinAlgError) as e:
                raise ValueError(f"speed_kn = {key / KNOT:.4g} kn: the craft does not trim foilborne ({e})") from None
            from ..sea.core_view import calm_view

            _, d = evaluate(self.model, tr.state, tr.command, calm_view(1))
            self._trims[key] = (tr, float(d[0, D_SENS + SENSOR_NAMES.index("bow_height")]))
        return self._trims[key]

    @property
    def time(self) -> np.ndarray:
        """(n,) simulation time of each craft [s] (integer step count times the physics step)."""
        return (self.steps * self.cfg.n_substeps) * self.cfg.physics_dt

    def _make_sea(self, ep: Episode, rng: np.random.Generator) -> Any:
        cfg = self.cfg
        # a shaped-noise sea reuses its filters: fit_shaped_noise memoises per process
        return make_sea(cfg.sea, rng=rng, speed=ep.speed, heading=ep.heading, spectrum=ep.spectrum,
                        wave_height=ep.wave_height, wave_length=ep.wave_length, dt=cfg.physics_dt, n=1,
                        n_components=cfg.n_components)

    def _noise(self, rows: np.ndarray | slice, steps: np.ndarray | None = None) -> np.ndarray:
        """(m, 11) additive sensor noise of the rows at their current step (or ``steps``), or (0, 11) without noise."""
        if not self.cfg.sensor_noise:
            return self._no_noise
        at = self.steps[rows] if steps is None else steps
        return sensor_noise(self.noise_key[rows], at, self.noise_rms)

    def _post(self, rows, diag, x, aux, u, u_prev, t, bad, reset):
        """Run :func:`~hydrofoil_env.envs.step_kernel.post_step` on the given rows (all: ``slice(None)``)."""
        measured, obs, reward, terminated, truncated, fb, bb = out = _post_outputs(diag.shape[0])
        post_step(diag, x, aux, u, u_prev, self._noise(rows), self.h_set[rows], self.v_set[rows], self.theta0[rows],
                  self.psi_ref[rows], self.sn_speed[rows], self.steps[rows], t, bad, self._max_steps,
                  self.sea.table_mode, reset, self.scales, self.limits, self._wv, self.weight, self._foil_cols,
                  self._foil_count, measured, obs, reward, terminated, truncated, fb, bb)
        return out

    # ---- reset ---------------------------------------------------------------------------

    def reset_rows(self, rows: np.ndarray, rngs: list[np.random.Generator], options: dict | None = None
                   ) -> tuple[np.ndarray, dict]:
        """Start new episodes in ``rows`` (each drawing only from its own generator).

        Returns:
            (observations (len(rows), 16) float32, info dict of (len(rows), ...) arrays).
        """
        rows = np.asarray(rows, dtype=np.intp)
        ep_cfg = merge_options(self.cfg, options, allow=("reset_mask",))
        for i, rng in zip(rows, rngs, strict=True):
            i = int(i)
            ep = draw_episode(self.cfg, ep_cfg, rng)
            tr, h_bow = self.trim_at(ep.speed)
            sea = self._make_sea(ep, rng)
            self.noise_key[i] = draw_noise_keys(rng, 1)[0]
            self.x[i] = tr.state.x[0]
            self.aux[i] = tr.state.aux[0]
            self.u[i] = tr.command
            self.steps[i] = 0
            self.h_set[i] = h_bow
            self.v_set[i] = tr.speed
            self.theta0[i] = tr.pitch
            self.psi_ref[i] = tr.state.x[0, IPSI]
            self.sn_speed[i] = ep.speed
            self.crest_w[i] = self._acs[2](ep.heading) if self._acs is not None else 0.0
            self.quart_w[i] = self._acs[3](ep.heading) if self._acs is not None else 0.0
            self.episodes[i] = ep
            self.sea.set_row(i, sea, 0.0)
        if self._acs is not None:
            s0 = self._acs[0](self.acs_p, self.u[rows])
            if self.acs_state is None:
                self.acs_state = np.zeros((self.n, s0.shape[1]))
            self.acs_state[rows] = s0
        st = CoreState(self.x[rows], self.aux[rows])
        t = self.time[rows]
        _, diag = evaluate(self.model, st, self.u[rows], self.sea.rows_view(rows), t, zeta_bound=self.sea.zb[rows])
        measured, obs, _, _, _, fb, bb = self._post(rows, diag, st.x, st.aux, self.u[rows], self.u[rows], t,
                                                     np.zeros(rows.size, dtype=bool), True)
        self.measured[rows] = measured
        return obs, info_views(fb, bb, INFO_KEYS)

    # ---- step ----------------------------------------------------------------------------

    def command(self, action: np.ndarray) -> np.ndarray:
        """(n, 5) core command for (n, 4) actions in [-1, 1] (advances the ACS state in residual mode)."""
        cfg = self.cfg
        if self._acs is None:
            return direct_command(action, self.limits, self.u)
        setpoint = np.stack([self.h_set, np.zeros(self.n), self.v_set, self.crest_w, self.quart_w], axis=1)
        u, self.acs_state = self._acs[1](self.acs_p, self.acs_state, self.measured, setpoint, cfg.dt)
        u = np.array(u, dtype=float)
        if cfg.residual_scale > 0.0:
            u[:, :4] = u[:, :4] + spaces.action_to_surfaces(action, self.limits, cfg.residual_scale)
        u[:, C_THROTTLE] = np.clip(u[:, C_THROTTLE], 0.0, 1.0)
        return u

    def step(self, action: np.ndarray):
        """Advance all n craft one agent step with (n, 4) actions in [-1, 1] (validated by the caller).

        Returns:
            (obs (n, 16) float32, reward (n,), terminated (n,), truncated (n,), info dict of (n, ...) arrays
            with ``INFO_KEYS`` and the reward terms, ``STEP_INFO_KEYS`` in order).
        """
        out = self.step_arrays(action)
        return (*out, self.info())

    def info(self) -> dict[str, np.ndarray]:
        """The ``info`` dict of the last :meth:`step_arrays` ((n, ...) views of its buffers)."""
        return info_views(*self._last_info, STEP_INFO_KEYS)

    def info_row(self, i: int) -> dict:
        """Row i of :meth:`info` (Python floats and bools, small views), built without the batch dict."""
        return info_row(*self._last_info, STEP_INFO_KEYS, i)

    def step_arrays(self, action: np.ndarray):
        """:meth:`step` without building the info dict (see :meth:`info`, :meth:`info_row`).

        Returns:
            (obs (n, 16) float32, reward (n,), terminated (n,), truncated (n,)).
        """
        cfg = self.cfg
        u_prev = self.u
        if self._acs is None:  # one call: command, state copies, times (t1 = self.time after this step)
            u, x, aux, t0, steps, t1 = prepare_direct(action, self.limits, u_prev, self.x, self.aux, self.steps,
                                                      cfg.n_substeps, cfg.physics_dt)
        else:
            u = self.command(action)
            t0, steps, t1 = step_times(self.steps, cfg.n_substeps, cfg.physics_dt)
            x = self.x.copy()
            aux = self.aux.copy()
        self.sea.ensure(t0, cfg.dt)
        # one kernel call: the substeps and the sensors/diagnostics at the new instant
        diag = advance_final(self.model, x, aux, u, self.sea.view, t0, cfg.physics_dt, cfg.n_substeps, self.sea.zb,
                             t1, sea_sampling=cfg.sea_sampling)
        # one kernel call: the finiteness check and (all rows finite) the post-step
        n = self.n
        bad = np.empty(n, dtype=bool)
        posted = _post_outputs(n)
        noise = self._noise(slice(None), steps) if cfg.sensor_noise else self._no_noise
        any_bad = finish_step(x, bad, diag, aux, u, u_prev, noise, self.h_set, self.v_set, self.theta0, self.psi_ref,
                              self.sn_speed, steps, t1, self._max_steps, self.sea.table_mode, self.scales, self.limits,
                              self._wv, self.weight, self._foil_cols, self._foil_count, *posted)
        if any_bad:  # keep the last finite state for these rows; they terminate below
            x[bad] = self.x[bad]
            rows = np.flatnonzero(bad)
            _, diag[rows] = evaluate(self.model, CoreState(x[rows], aux[rows]), u[rows], self.sea.rows_view(rows),
                                     t1[rows], zeta_bound=self.sea.zb[rows])
        self.x = x
        self.aux = aux
        self.u = u
        self.steps = steps
        if any_bad:
            posted = self._post(slice(None), diag, x, aux, u, u_prev, t1, bad, False)
        measured, obs, reward, terminated, truncated, fb, bb = posted
        self.measured = measured
        self._last_info = (fb, bb)
        return obs, reward, terminated, truncated


def _post_outputs(m: int) -> tuple:
    """Fresh output arrays of :func:`~hydrofoil_env.envs.step_kernel.post_step` for m craft."""
    return (np.empty((m, N_SENS)), np.empty((m, spaces.N_OBS), dtype=np.float32), np.zeros(m), np.zeros(m, dtype=bool),
            np.zeros(m, dtype=bool), np.empty((N_FLOAT, m)), np.empty((N_FLAG, m), dtype=bool))
