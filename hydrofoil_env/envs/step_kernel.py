"""The fused per-agent-step post-processing of the environment: one numba call for n craft.

From the core's end-of-step diagnostics it computes, per craft, the measured sensors, the
observation (:func:`~hydrofoil_env.envs.spaces.observe_row`), the foil submergence, the episode
end (crash conditions, shaped-noise validity, time limit), the reward terms
(:func:`~hydrofoil_env.envs.rewards.reward_terms_row`) and every ``info`` quantity, into
preallocated arrays. ``info`` values live in two buffers, floats (NF, n) and flags (NB, n), one
row per scalar (three rows for ``foil_submergence``, ...); :func:`info_views` turns them into the
dict of (n, ...) arrays, :func:`info_row` into one craft's dict.
"""

from __future__ import annotations

import operator

import numpy as np
from numba import njit

from ..caches import Memo
from ..constants import DEG
from ..craft.layout import (
    A_BROACH_NOW,
    A_HULL_NOW,
    A_SAT_NOW,
    D_KEEL_CLEAR,
    D_SENS,
    D_TAU_HULL,
    IPHI,
    IPSI,
    ITHETA,
    IU,
    N_SENS,
    SENSOR_NAMES,
)
from ..sim.termination import (
    MAX_HULL_LOAD,
    MAX_KEEL_IMMERSION,
    MAX_PITCH,
    MAX_ROLL,
    MIN_FOIL_DEPTH,
    MIN_SPEED_FRACTION,
    crash_flags,
)
from .rewards import REWARD_TERMS, reward_terms_row
from .spaces import observe_row, wrap_angle

__all__ = ["FLAG_FIELDS", "FLOAT_FIELDS", "MAX_HULL_LOAD", "MAX_KEEL_IMMERSION", "MAX_PITCH", "MAX_ROLL",
           "MIN_FOIL_DEPTH", "MIN_SPEED_FRACTION", "SHAPED_NOISE_HEADING_TOL", "SHAPED_NOISE_SPEED_TOL", "finish_step",
           "direct_command", "info_row", "info_views", "nonfinite_rows", "post_step", "prepare_direct",
           "step_times"]

SHAPED_NOISE_SPEED_TOL = 0.5
"""Shaped-noise validity (as ``ShapedNoiseSea.check_motion``'s default): |speed - fitted| [m/s]."""
SHAPED_NOISE_HEADING_TOL = 5.0 * DEG
"""Shaped-noise validity (as ``ShapedNoiseSea.check_motion``'s default): |course change| [rad]."""

_AZ = SENSOR_NAMES.index("az_steering")
_BOW = SENSOR_NAMES.index("bow_height")
_SPEED = SENSOR_NAMES.index("speed")

FLOAT_FIELDS = (("az_steering", 1), ("roll", 1), ("pitch", 1), ("bow_height", 1), ("height_error", 1), ("speed", 1),
                ("heading_error", 1), ("keel_clearance", 1), ("time", 1), ("foil_submergence", 3),
                *((k, 1) for k in REWARD_TERMS))
"""Rows of the float info buffer: (key, width)."""
FLAG_FIELDS = (("crash", 1), ("capsize", 1), ("hull_slam", 1), ("flight_lost", 1), ("numerical_failure", 1),
               ("sea_valid", 1), ("hull_contact", 1), ("broached", 3), ("saturated", 4))
"""Rows of the flag info buffer: (key, width)."""
N_FLOAT = sum(w for _, w in FLOAT_FIELDS)
N_FLAG = sum(w for _, w in FLAG_FIELDS)
_F_DEPTH = 9
_F_TERMS = 12
assert FLOAT_FIELDS[_F_DEPTH][0] == "foil_submergence" and FLOAT_FIELDS[10][0] == REWARD_TERMS[0]


def _rows(fields) -> dict[str, tuple[int, int]]:
    out, r = {}, 0
    for k, w in fields:
        out[k] = (r, w)
        r += w
    return out


_FLOAT_ROWS = _rows(FLOAT_FIELDS)
_FLAG_ROWS = _rows(FLAG_FIELDS)


@njit(cache=True, nogil=True)
def post_step(diag, x, aux, u, u_prev, noise, h_set, v_set, theta0, psi_ref, sn_speed, steps, t, bad, max_steps,
              table_mode, reset, scales, limits, wv, weight, foil_cols, foil_count, measured, obs, reward,
              terminated, truncated, fb, bb):
    """Everything an agent step returns besides the physics, for n craft, into the output arrays.

    Args:
        diag: (n, ND) core diagnostics at the new instant.
        x, aux: (n, NX), (n, NA) core state and flags at the new instant.
        u, u_prev: (n, 5) command of this and of the previous step [rad, -].
        noise: (n, 11) additive sensor noise, or (0, 11) for none.
        h_set, v_set, theta0, psi_ref, sn_speed: (n,) set-points, trim pitch, reference heading,
            shaped-noise fitted speed [m, m/s, rad, rad, m/s].
        steps: (n,) agent steps taken in the episode; t: (n,) time [s]; bad: (n,) non-finite state.
        max_steps: Episode length [steps] (0 = none); table_mode: shaped-noise sea (validity check).
        reset: The instant is an episode start (no crash, valid sea, no reward).
        scales, limits: (16,) observation scales, (4,) actuator limits [rad].
        wv: Reward weights (:func:`~hydrofoil_env.envs.rewards.weight_vector`); weight: m g [N].
        foil_cols, foil_count: strip-submergence diag columns of each foil, and their number.
        measured: (n, 11) output measured sensors; obs: (n, 16) float32 output observation.
        reward, terminated, truncated: (n,) outputs (not written when ``reset``).
        fb, bb: (N_FLOAT, n) float and (N_FLAG, n) bool info buffers (``FLOAT_FIELDS``, ``FLAG_FIELDS``).
    """
    n = diag.shape[0]
    has_noise = noise.shape[0] > 0
    for i in range(n):
        for c in range(N_SENS):
            measured[i, c] = diag[i, D_SENS + c] + noise[i, c] if has_noise else diag[i, D_SENS + c]
        observe_row(measured[i], x[i], h_set[i], v_set[i], psi_ref[i], scales, obs[i])
        roll = x[i, IPHI]
        pitch = x[i, ITHETA]
        dmin = np.inf
        nan_depth = False
        for k in range(3):
            acc = 0.0
            for m in range(foil_count[k]):
                acc = acc + diag[i, foil_cols[k, m]]
            d = acc / max(1, foil_count[k])
            fb[_F_DEPTH + k, i] = d
            if d != d:
                nan_depth = True
            elif d < dmin:
                dmin = d
        dpsi = wrap_angle(x[i, IPSI] - psi_ref[i])
        az = diag[i, D_SENS + _AZ]
        bow = diag[i, D_SENS + _BOW]
        hull = aux[i, A_HULL_NOW] > 0.5
        n_broach = 0
        for f in range(3):
            b = aux[i, A_BROACH_NOW + f] > 0.5
            bb[7 + f, i] = b
            n_broach += 1 if b else 0
        for a in range(4):
            bb[10 + a, i] = aux[i, A_SAT_NOW + a] > 0.5
        bb[6, i] = hull
        capsize = False
        hull_slam = False
        flight_lost = False
        term = False
        sea_valid = True
        if not reset:
            capsize, hull_slam, flight_lost = crash_flags(roll, pitch - theta0[i], diag[i, D_KEEL_CLEAR],
                                                          diag[i, D_TAU_HULL + 2], weight, x[i, IU], v_set[i],
                                                          np.nan if nan_depth else dmin)
            term = capsize or hull_slam or flight_lost or bad[i]
            if table_mode:
                sea_valid = abs(x[i, IU] - sn_speed[i]) <= SHAPED_NOISE_SPEED_TOL and \
                    abs(dpsi) <= SHAPED_NOISE_HEADING_TOL
            terminated[i] = term
            truncated[i] = (not sea_valid) or (max_steps > 0 and steps[i] >= max_steps)
            # bounded by construction (capped terms, rewards.reward_bounds), even on a crashing step
            reward[i] = reward_terms_row(wv, az, bow - h_set[i], roll, pitch - theta0[i], u[i, :4], u_prev[i, :4],
                                         limits, n_broach, hull, term, fb[_F_TERMS:, i])
        bb[0, i] = term
        bb[1, i] = capsize
        bb[2, i] = hull_slam
        bb[3, i] = flight_lost
        bb[4, i] = bad[i]
        bb[5, i] = sea_valid
        fb[0, i] = az
        fb[1, i] = roll
        fb[2, i] = pitch
        fb[3, i] = bow
        fb[4, i] = bow - h_set[i]
        fb[5, i] = diag[i, D_SENS + _SPEED]
        fb[6, i] = dpsi
        fb[7, i] = diag[i, D_KEEL_CLEAR]
        fb[8, i] = t[i]


@njit(cache=True, nogil=True)
def step_times(steps, n_substeps, physics_dt):
    """(time now (steps n_sub) dt, steps + 1, time after the step) per craft [s, -, s]."""
    t0 = (steps * n_substeps) * physics_dt
    s1 = steps + 1
    return t0, s1, (s1 * n_substeps) * physics_dt


@njit(cache=True, nogil=True)
def direct_command(action, limits, u):
    """(n, 5) core command of direct control: a copy of ``u`` with the surface columns ``action * limits`` [rad]."""
    cmd = u.copy()
    for i in range(action.shape[0]):
        for j in range(action.shape[1]):
            cmd[i, j] = action[i, j] * limits[j]
    return cmd


@njit(cache=True, nogil=True)
def prepare_direct(action, limits, u, x, aux, steps, n_substeps, physics_dt):
    """The inputs of one direct-control agent step in one call.

    Returns:
        (:func:`direct_command`, copies of ``x`` and ``aux`` for the core to advance in place, then
        :func:`step_times`).
    """
    t0, s1, t1 = step_times(steps, n_substeps, physics_dt)
    return direct_command(action, limits, u), x.copy(), aux.copy(), t0, s1, t1


@njit(cache=True, nogil=True)
def nonfinite_rows(x, diag):
    """((n,) rows with a NaN or inf in the state x or the diagnostics diag, whether there is any)."""
    bad = np.zeros(x.shape[0], dtype=np.bool_)
    found = False
    for i in range(x.shape[0]):
        for a in (x, diag):
            for j in range(a.shape[1]):
                if not np.isfinite(a[i, j]):
                    bad[i] = True
                    found = True
                    break
    return bad, found


@njit(cache=True, nogil=True)
def finish_step(x, bad, diag, aux, u, u_prev, noise, h_set, v_set, theta0, psi_ref, sn_speed, steps, t, max_steps,
                table_mode, scales, limits, wv, weight, foil_cols, foil_count, measured, obs, reward, terminated,
                truncated, fb, bb):
    """:func:`nonfinite_rows` of the advanced state and diagnostics into ``bad``, then :func:`post_step`.

    :func:`post_step` runs only if every row is finite.

    One call after the core's step instead of two (the arguments are :func:`post_step`'s, ``reset`` False).
    Non-fast-math code only, so it gives the bits of the two separate calls.

    Returns:
        True if a row went non-finite: :func:`post_step` was then not run (the caller restores those
        rows and posts).
    """
    b, any_bad = nonfinite_rows(x, diag)
    for i in range(b.shape[0]):  # (a slice assignment compiles numba's shape-error formatting)
        bad[i] = b[i]
    if any_bad:
        return True
    reset = x.shape[0] < 0  # False, typed bool: a literal False would compile a second post_step
    post_step(diag, x, aux, u, u_prev, noise, h_set, v_set, theta0, psi_ref, sn_speed, steps, t, bad, max_steps,
              table_mode, reset, scales, limits, wv, weight, foil_cols, foil_count, measured, obs, reward, terminated,
              truncated, fb, bb)
    return False


def info_views(fb: np.ndarray, bb: np.ndarray, keys: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The info dict of n craft: (n,) or (n, w) views of the buffers, in ``keys`` order."""
    out: dict[str, np.ndarray] = {}
    for k in keys:
        buf, rows = (fb, _FLOAT_ROWS) if k in _FLOAT_ROWS else (bb, _FLAG_ROWS)
        r, w = rows[k]
        out[k] = buf[r] if w == 1 else buf[r:r + w].T
    return out


_ROW_PLANS = Memo("envs.step_kernel._ROW_PLANS", 64)
"""info keys (tuple of str) -> the plan of :func:`_row_plan`.

Owner: this module. Lifetime: the 64 key tuples seen last (one per env configuration), or until
:func:`~hydrofoil_env.caches.clear_caches`."""


def _row_plan(keys: tuple[str, ...]) -> tuple:
    """(getter of the scalar values in key order from float + flag column, [(key, buffer 0/1, row, width)])."""
    plan = _ROW_PLANS.lookup(keys)
    if plan is None:
        idx, multi = [], []
        for k in keys:
            is_float = k in _FLOAT_ROWS
            r, w = _FLOAT_ROWS[k] if is_float else _FLAG_ROWS[k]
            idx.append(r if is_float else N_FLOAT + r)  # a placeholder for w > 1, replaced below
            if w > 1:
                multi.append((k, 0 if is_float else 1, r, w))
        plan = _ROW_PLANS.store(keys, (operator.itemgetter(*idx), tuple(multi)))
    return plan


def info_row(fb: np.ndarray, bb: np.ndarray, keys: tuple[str, ...], i: int) -> dict:
    """The info dict of craft i: the i-th entries of :func:`info_views` (Python floats and bools, (w,) views)."""
    getter, multi = _row_plan(keys)
    out = dict(zip(keys, getter(fb[:, i].tolist() + bb[:, i].tolist()), strict=True))  # one C call per buffer
    for k, which, r, w in multi:
        out[k] = (fb, bb)[which][r:r + w, i]
    return out
