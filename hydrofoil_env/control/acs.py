"""The paper's automatic control system (ACS) as a pure control law, batched over n craft.

Structure (paper, "Computer Model" and Fig 3 text; ``reference/physics.md`` 1.2-1.3):

* **Height hold** from the bow height sensor, blended with the CG vertical accelerometer in a
  second-order complementary filter (crossover ``omega_c``): below the crossover the estimate
  follows the sensor (the craft *contours* long waves), above it the doubly integrated
  acceleration (the craft *platforms* through short ones). The bow reading is referred to the CG
  with the vertical gyro's pitch and roll, so a pitch change is not mistaken for a height change.
* **Heave and pitch** are commanded as a vertical acceleration and a pitch acceleration
  (proportional + rate + integral on height, proportional + rate + integral on pitch) and
  *allocated* to the symmetric forward flaps and the aft flap by inverting the 2 x 2 flap-power
  matrix of the linearised craft (:mod:`hydrofoil_env.control.allocation`), so the heave loop
  does not pitch the craft and the pitch loop does not heave it.
* **Roll** by differential forward flaps (port +, starboard -) on the roll error and roll rate.
* **Coordinated (banked) turns**: bank command ``phi_c = atan(U r_c / g)`` from the helm's
  yaw-rate command and the measured speed (zero lateral acceleration in a steady turn).
* **Helm to rudder with yaw-rate feedback**: ``delta_r = K_r (r_c - r) + K_ri int(r_c - r)``
  (the paper's fix for beam-to-quartering headings).
* **Speed hold** by throttle (PI).

Everything is an explicit function of ``(params, state, inputs)``: no module state, inputs are
never mutated, and every output is a new array. All arithmetic is NumPy over a leading batch axis
``n``. Integrators use conditional integration (anti-windup): an integrator does not move in the
direction that would push an already saturated output further into its limit, and each is
clamped to a stated authority. Commands are clipped to the servo position limits (the servo
model adds the rate limit and the lag).

Timing contract: the law is a sampled-data controller run at a fixed period ``dt`` (0.05 s =
20 Hz, the environment's default agent rate). ``hydrofoil-eval --controller acs`` calls it
through ``simulate(..., command=callable, control_dt=0.05)``; the environment's residual mode
with a zero action calls the same two functions at the same instants with the same measured
sensors, so it reproduces that run exactly.

State layout (``NS_ACS`` columns per craft, see the ``K_*`` constants): the trim command (5),
an "initialised" flag, the height estimate [m] and its rate [m/s] (CG above the surface under
the bow sensor), the integrals of height error [m s], pitch error [rad s], yaw-rate error [rad]
and speed error [m], the last command (5), the low-passed CG vertical acceleration
[m/s^2] and pitch acceleration [rad/s^2], and the low-passed crest deficit [m].
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..constants import DEG, G
from ..frames import point_depth, point_depth_inline
from ..validation import check_range
from .acs_gains import (  # noqa: F401 - re-exported
    OVERTAKING_HEADINGS,
    TUNINGS,
    AcsParams,
    acs_params,
    overtaking_weight,
    trough_equivalent,
    with_gains,
)

__all__ = [
    "NS_ACS",
    "TUNINGS",
    "AcsParams",
    "acs_command",
    "acs_params",
    "acs_reset",
    "bank_command",
    "overtaking_weight",
    "trough_equivalent",
    "with_gains",
]

# sensor columns (hydrofoil_env.craft.layout.SENSOR_NAMES order; repeated here so control/ does
# not import the craft kernels; a test pins them to SENSOR_NAMES)
M_PHI, M_THETA, M_P, M_Q, M_R, M_AZ_CG, M_AZ_STEER, M_AZ_FWD, M_AZ_AFT, M_BOW, M_SPEED = range(11)
N_MEASURED = 11
# command columns
C_PORT, C_STBD, C_SINGLE, C_RUDDER, C_THROTTLE = range(5)
# controller-state columns
K_TRIM = 0  # 5 columns: trim command
K_INIT = 5  # 1.0 once the filter has been initialised from a measurement
K_H = 6  # height estimate [m]
K_HDOT = 7  # height-rate estimate [m/s] (+ = up)
K_IH = 8  # integral of height error [m s]
K_ITH = 9  # integral of pitch error [rad s]
K_IR = 10  # integral of yaw-rate error [rad]
K_IU = 11  # integral of speed error [m]
K_LAST = 12  # 5 columns: last command
K_AZF = 17  # low-passed CG vertical acceleration [m/s^2]
K_QDF = 18  # low-passed pitch acceleration [rad/s^2]
K_CRF = 19  # low-passed crest deficit at the bow [m]
NS_ACS = 20
"""Number of controller-state columns per craft."""

def bank_command(speed: np.ndarray, yaw_rate_command: np.ndarray, limit: float = 60.0 * DEG) -> np.ndarray:
    """Coordinated-turn bank angle phi_c = atan(U r_c / g) [rad], clipped to +-limit.

    Args:
        speed: (n,) speed [m/s].
        yaw_rate_command: (n,) yaw-rate command [rad/s] (+ = turning to starboard).
        limit: Largest |bank| [rad].

    Returns:
        (n,) bank command [rad] (+ = starboard down, into a starboard turn).
    """
    return np.clip(np.arctan(np.asarray(speed, dtype=float) * np.asarray(yaw_rate_command, dtype=float) / G),
                   -limit, limit)


def acs_reset(p: AcsParams, trim_command: np.ndarray) -> np.ndarray:
    """Initial controller state from the trim command.

    Args:
        p: ACS parameters.
        trim_command: (5,) or (n, 5) trim command [rad, rad, rad, rad, -].

    Returns:
        (n, NS_ACS) controller state (the height filter initialises itself on the first call of
        :func:`acs_command`).
    """
    u = np.asarray(trim_command, dtype=float)
    if u.ndim == 1:
        u = u[None, :]
    if u.ndim != 2 or u.shape[1] != 5:
        raise ValueError(f"trim_command must have shape (5,) or (n, 5), got {np.shape(trim_command)}")
    if not np.isfinite(u).all():
        raise ValueError("trim_command must be finite")
    s = np.zeros((u.shape[0], NS_ACS))
    s[:, K_TRIM:K_TRIM + 5] = u
    s[:, K_LAST:K_LAST + 5] = u
    return s


def _clamp_integral(i_new: np.ndarray, i_old: np.ndarray, gain: float, limit: float) -> np.ndarray:
    if gain <= 0.0:
        return np.zeros_like(i_new)
    lim = limit / gain
    return np.clip(i_new, -lim, lim)


def _check_inputs(state: np.ndarray, measured: np.ndarray, setpoint: np.ndarray, dt: float):
    x = np.asarray(state, dtype=float)
    y = np.asarray(measured, dtype=float)
    sp = np.asarray(setpoint, dtype=float)
    if x.ndim != 2 or x.shape[1] != NS_ACS:
        raise ValueError(f"state must have shape (n, {NS_ACS}), got {np.shape(state)}")
    n = x.shape[0]
    if y.shape != (n, N_MEASURED):
        raise ValueError(f"measured must have shape ({n}, {N_MEASURED}), got {np.shape(measured)}")
    if sp.ndim == 1:
        sp = sp[None, :]
    if sp.ndim != 2 or sp.shape[1] not in (3, 4) or sp.shape[0] not in (1, n):
        raise ValueError(f"setpoint must have shape (3,), (4,), ({n}, 3) or ({n}, 4), got {np.shape(setpoint)}")
    if sp.shape[1] == 4 and not ((sp[:, 3] >= 0.0) & (sp[:, 3] <= 1.0)).all():
        raise ValueError(f"setpoint[:, 3] (overtaking-sea weight) must be in [0, 1], got {sp[:, 3]!r}")
    if not (isinstance(dt, (int, float, np.floating)) and 0.0 < dt <= 1.0):
        dt = check_range("dt", dt, 0.0, 1.0, lo_open=True, unit="s")
    return x, y, sp, float(dt)


def _pack(p: AcsParams, dt: float) -> np.ndarray:
    """Gains and constants as one float array for the compiled kernel (order: ``_G_*``)."""
    a = p.alloc
    lever_c = point_depth(0.0, p.sensor_x, p.sensor_y, p.sensor_z, 1.0, 0.0, math.cos(p.theta_c), math.sin(p.theta_c))
    lp = math.exp(-2.0 * math.pi * p.accel_lp_hz * dt) if p.accel_lp_hz > 0.0 else 0.0
    return np.array([p.sensor_x, p.sensor_y, p.sensor_z, lever_c + p.height_bias, 2.0 * p.zeta_c * p.omega_c,
                     p.omega_c * p.omega_c, p.theta_c, lp, p.accel_fwd_x - p.accel_aft_x, p.k_h, p.k_hdot, p.k_hi,
                     p.k_a, p.k_trough, p.trough_margin, p.k_theta, p.k_q, p.k_thetai, p.k_qdot, a[0][0], a[0][1],
                     a[1][0], a[1][1], p.bank_limit, p.k_phi, p.k_p, p.k_r, p.k_ri, p.k_u, p.k_ui, p.flap_limit,
                     p.rudder_limit, p.ih_limit, p.ith_limit, p.ir_limit, p.iu_limit, G, dt, p.k_trough_lin,
                     p.trough_lin_ref, p.k_crest, p.crest_margin, p.k_crest_pitch, p.crest_pitch_limit,
                     p.pitch_priority, math.exp(-2.0 * math.pi * p.crest_lp_hz * dt) if p.crest_lp_hz > 0.0 else 0.0,
                     p.crest_margin_head])


def _sgn(v: float) -> float:
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


def _freeze(limit_sign: float, sat_hi_f: bool, sat_lo_f: bool, sat_hi_a: bool, sat_lo_a: bool,
            push_f: float, push_a: float) -> bool:
    return ((push_f > 0 and sat_hi_f) or (push_f < 0 and sat_lo_f) or (push_a > 0 and sat_hi_a)
            or (push_a < 0 and sat_lo_a))


def _room(base: float, part: float, limit: float) -> float:
    """Largest fraction in [0, 1] of ``part`` that keeps ``base + part`` inside +-limit."""
    if part > 0.0:
        r = (limit - base) / part
    elif part < 0.0:
        r = (-limit - base) / part
    else:
        return 1.0
    return min(max(r, 0.0), 1.0)


def _clamp_i(i_new: float, gain: float, limit: float) -> float:
    if gain <= 0.0:
        return 0.0
    lim = limit / gain
    return min(max(i_new, -lim), lim)


def _kernel(g, x, y, sp, cmd, new):  # pragma: no cover - compiled below; mirrored by tests/control/acs_reference.py
    n = x.shape[0]
    dt = g[37]
    for i in range(n):
        spi = sp[i] if sp.shape[0] > 1 else sp[0]
        phi = y[i, 0]
        theta = y[i, 1]
        cf, sf = math.cos(phi), math.sin(phi)
        ct, st = math.cos(theta), math.sin(theta)
        h_meas = point_depth_inline(y[i, 9], g[0], g[1], g[2], cf, sf, ct, st)  # CG height over the sea at the bow
        h_set = spi[0] + g[3]
        init = x[i, 5] > 0.5
        h_prev = x[i, 6] if init else h_meas
        v_prev = x[i, 7] if init else 0.0
        az = y[i, 5]
        v_pred = v_prev + dt * az
        h_pred = h_prev + dt * 0.5 * (v_prev + v_pred)
        e_f = h_meas - h_pred
        h_hat = h_pred + dt * g[4] * e_f
        v_hat = v_pred + dt * g[5] * e_f
        e_h = h_set - h_hat
        w_ot = spi[3] if sp.shape[1] > 3 else 0.0  # overtaking-sea weight
        deficit = max(h_set - (w_ot * g[41] + (1.0 - w_ot) * g[46]) - h_meas, 0.0)  # crest at the bow
        deficit = g[45] * x[i, 19] + (1.0 - g[45]) * deficit if init else deficit
        e_th0 = g[6] - theta
        e_th = e_th0 + min(g[42] * deficit, g[43])
        ih = x[i, 8]
        ith = x[i, 9]
        lp = g[7]
        qdot_raw = (y[i, 7] - y[i, 8]) / g[8]
        az_f = lp * x[i, 17] + (1.0 - lp) * az if init else az
        qdot_f = lp * x[i, 18] + (1.0 - lp) * qdot_raw if init else qdot_raw
        a_cmd = g[9] * e_h - g[10] * v_hat + g[11] * ih - g[12] * az_f
        a_cmd -= g[13] * max(h_meas - h_set - g[14], 0.0) + g[38] * (h_meas - h_set - g[39])
        a_cmd += g[40] * deficit
        al_cmd = g[15] * e_th - g[16] * y[i, 3] + g[17] * ith - g[18] * qdot_f
        h_sym = g[19] * a_cmd
        h_aft = g[21] * a_cmd
        p_sym = g[20] * al_cmd
        p_aft = g[22] * al_cmd
        r_c = spi[1]
        speed = y[i, 10]
        phi_c = math.atan(max(speed, 0.0) * r_c / g[36])
        phi_c = min(max(phi_c, -g[23]), g[23])
        d_diff = g[24] * (phi_c - phi) - g[25] * y[i, 2]
        e_r = r_c - y[i, 4]
        ir = x[i, 10]
        d_rud = g[26] * e_r + g[27] * ir
        e_u = spi[2] - speed
        iu = x[i, 11]
        fl = g[30]
        rl = g[31]
        b0 = x[i, 0] + p_sym + d_diff
        b1 = x[i, 1] + p_sym - d_diff
        b2 = x[i, 2] + p_aft
        lam = 1.0
        if g[44] > 0.5:  # priority allocation: the heave part scaled to fit beside pitch and roll
            lam = min(_room(b0, h_sym, fl), _room(b1, h_sym, fl), _room(b2, h_aft, fl))
        raw0 = b0 + lam * h_sym
        raw1 = b1 + lam * h_sym
        raw2 = b2 + lam * h_aft
        raw3 = x[i, 3] + d_rud
        raw4 = x[i, 4] + g[28] * e_u + g[29] * iu
        cmd[i, 0] = min(max(raw0, -fl), fl)
        cmd[i, 1] = min(max(raw1, -fl), fl)
        cmd[i, 2] = min(max(raw2, -fl), fl)
        cmd[i, 3] = min(max(raw3, -rl), rl)
        cmd[i, 4] = min(max(raw4, 0.0), 1.0)
        hi_f = raw0 > fl or raw1 > fl
        lo_f = raw0 < -fl or raw1 < -fl
        hi_a = raw2 > fl
        lo_a = raw2 < -fl
        sh = _sgn(e_h)
        blocked_h = _freeze(0.0, hi_f, lo_f, hi_a, lo_a, _sgn(g[19]) * sh, _sgn(g[21]) * sh) or \
            (lam < 1.0 and sh * a_cmd > 0.0)
        sth = _sgn(e_th0)
        blocked_th = _freeze(0.0, hi_f, lo_f, hi_a, lo_a, _sgn(g[20]) * sth, _sgn(g[22]) * sth)
        blocked_r = (e_r > 0 and raw3 > rl) or (e_r < 0 and raw3 < -rl)
        blocked_u = (e_u > 0 and raw4 > 1.0) or (e_u < 0 and raw4 < 0.0)
        for j in range(x.shape[1]):
            new[i, j] = x[i, j]
        new[i, 5] = 1.0
        new[i, 6] = h_hat
        new[i, 7] = v_hat
        new[i, 8] = _clamp_i(ih if blocked_h else ih + dt * e_h, g[11], g[32])
        new[i, 9] = _clamp_i(ith if blocked_th else ith + dt * e_th0, g[17], g[33])
        new[i, 10] = _clamp_i(ir if blocked_r else ir + dt * e_r, g[27], g[34])
        new[i, 11] = _clamp_i(iu if blocked_u else iu + dt * e_u, g[29], g[35])
        for j in range(5):
            new[i, 12 + j] = cmd[i, j]
        new[i, 17] = az_f
        new[i, 18] = qdot_f
        new[i, 19] = deficit


_sgn = njit(cache=True, inline="always")(_sgn)
_freeze = njit(cache=True, inline="always")(_freeze)
_clamp_i = njit(cache=True, inline="always")(_clamp_i)
_room = njit(cache=True, inline="always")(_room)
_kernel_jit = njit(cache=True, nogil=True)(_kernel)


def acs_command(p: AcsParams, state: np.ndarray, measured: np.ndarray, setpoint: np.ndarray,
                dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One controller step for n craft.

    Args:
        p: ACS parameters.
        state: (n, NS_ACS) controller state (from :func:`acs_reset` or the previous call).
        measured: (n, 11) sensor readings in ``SENSOR_NAMES`` order [SI].
        setpoint: (n, 3) or (3,): bow-height setpoint [m] (height of the bow sensor above the
            surface at trim), yaw-rate (helm) command [rad/s], speed setpoint [m/s]; an optional
            4th column is the overtaking-sea weight in [0, 1] that sets the crest margin
            (:func:`overtaking_weight` of the wave heading; 0 = head sea when absent).
        dt: Controller period [s].

    Returns:
        (command (n, 5) within the actuator limits [rad, rad, rad, rad, -], new state (n, NS_ACS)).

    Raises:
        ValueError: for shape mismatches or a non-positive ``dt``.

    The arithmetic is a compiled (numba) loop over the craft; an independent NumPy reference
    (``tests/control/acs_reference.py``) is pinned to it by a test.
    """
    x, y, sp, dt = _check_inputs(state, measured, setpoint, dt)
    n = x.shape[0]
    cmd = np.empty((n, 5))
    new = np.empty_like(x)
    _kernel_jit(_pack(p, dt), np.ascontiguousarray(x), np.ascontiguousarray(y), np.ascontiguousarray(sp), cmd, new)
    return cmd, new
