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
    quartering_weight,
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
    "quartering_weight",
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

# columns of the kernel's packed gains and constants (:func:`_pack`)
(_G_SENSOR_X, _G_SENSOR_Y, _G_SENSOR_Z, _G_H_OFFSET, _G_FILT_H, _G_FILT_V, _G_THETA_C, _G_ACC_LP, _G_ACC_BASE,
 _G_K_H, _G_K_HDOT, _G_K_HI, _G_K_A, _G_K_TROUGH, _G_TROUGH_MARGIN, _G_K_THETA, _G_K_Q, _G_K_THETAI, _G_K_QDOT,
 _G_ALLOC_00, _G_ALLOC_01, _G_ALLOC_10, _G_ALLOC_11, _G_BANK_LIMIT, _G_K_PHI, _G_K_P, _G_K_R, _G_K_RI, _G_K_U,
 _G_K_UI, _G_FLAP_LIMIT, _G_RUDDER_LIMIT, _G_IH_LIMIT, _G_ITH_LIMIT, _G_IR_LIMIT, _G_IU_LIMIT, _G_GRAVITY, _G_DT,
 _G_K_TROUGH_LIN, _G_TROUGH_LIN_REF, _G_K_CREST, _G_CREST_MARGIN, _G_K_CREST_PITCH, _G_CREST_PITCH_LIMIT,
 _G_PITCH_PRIORITY, _G_CREST_LP, _G_CREST_MARGIN_HEAD, _G_H_BIAS_Q) = range(48)
_N_G = 48
# setpoint columns: bow-height setpoint [m], yaw-rate command [rad/s], speed setpoint [m/s], overtaking-sea
# weight [-], quartering-sea weight [-]
_S_HEIGHT, _S_YAW_RATE, _S_SPEED, _S_OVERTAKING, _S_QUARTERING = range(5)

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
    if sp.ndim != 2 or sp.shape[1] not in (3, 4, 5) or sp.shape[0] not in (1, n):
        raise ValueError(f"setpoint must have shape (3,), (4,), (5,) or ({n}, 3|4|5), got {np.shape(setpoint)}")
    for col, what in ((3, "overtaking-sea weight"), (4, "quartering-sea weight")):
        if sp.shape[1] > col and not ((sp[:, col] >= 0.0) & (sp[:, col] <= 1.0)).all():
            raise ValueError(f"setpoint[:, {col}] ({what}) must be in [0, 1], got {sp[:, col]!r}")
    if not (isinstance(dt, (int, float, np.floating)) and 0.0 < dt <= 1.0):
        dt = check_range("dt", dt, 0.0, 1.0, lo_open=True, unit="s")
    return x, y, sp, float(dt)


def _pack(p: AcsParams, dt: float) -> np.ndarray:
    """Gains and constants as one float array (_N_G,) for the compiled kernel (columns ``_G_*``)."""
    a = p.alloc
    lever_c = point_depth(0.0, p.sensor_x, p.sensor_y, p.sensor_z, 1.0, 0.0, math.cos(p.theta_c), math.sin(p.theta_c))
    lp = math.exp(-2.0 * math.pi * p.accel_lp_hz * dt) if p.accel_lp_hz > 0.0 else 0.0
    g = np.empty(_N_G)
    g[_G_SENSOR_X] = p.sensor_x
    g[_G_SENSOR_Y] = p.sensor_y
    g[_G_SENSOR_Z] = p.sensor_z
    g[_G_H_OFFSET] = lever_c + p.height_bias
    g[_G_FILT_H] = 2.0 * p.zeta_c * p.omega_c
    g[_G_FILT_V] = p.omega_c * p.omega_c
    g[_G_THETA_C] = p.theta_c
    g[_G_ACC_LP] = lp
    g[_G_ACC_BASE] = p.accel_fwd_x - p.accel_aft_x
    g[_G_K_H] = p.k_h
    g[_G_K_HDOT] = p.k_hdot
    g[_G_K_HI] = p.k_hi
    g[_G_K_A] = p.k_a
    g[_G_K_TROUGH] = p.k_trough
    g[_G_TROUGH_MARGIN] = p.trough_margin
    g[_G_K_THETA] = p.k_theta
    g[_G_K_Q] = p.k_q
    g[_G_K_THETAI] = p.k_thetai
    g[_G_K_QDOT] = p.k_qdot
    g[_G_ALLOC_00] = a[0][0]
    g[_G_ALLOC_01] = a[0][1]
    g[_G_ALLOC_10] = a[1][0]
    g[_G_ALLOC_11] = a[1][1]
    g[_G_BANK_LIMIT] = p.bank_limit
    g[_G_K_PHI] = p.k_phi
    g[_G_K_P] = p.k_p
    g[_G_K_R] = p.k_r
    g[_G_K_RI] = p.k_ri
    g[_G_K_U] = p.k_u
    g[_G_K_UI] = p.k_ui
    g[_G_FLAP_LIMIT] = p.flap_limit
    g[_G_RUDDER_LIMIT] = p.rudder_limit
    g[_G_IH_LIMIT] = p.ih_limit
    g[_G_ITH_LIMIT] = p.ith_limit
    g[_G_IR_LIMIT] = p.ir_limit
    g[_G_IU_LIMIT] = p.iu_limit
    g[_G_GRAVITY] = G
    g[_G_DT] = dt
    g[_G_K_TROUGH_LIN] = p.k_trough_lin
    g[_G_TROUGH_LIN_REF] = p.trough_lin_ref
    g[_G_K_CREST] = p.k_crest
    g[_G_CREST_MARGIN] = p.crest_margin
    g[_G_K_CREST_PITCH] = p.k_crest_pitch
    g[_G_CREST_PITCH_LIMIT] = p.crest_pitch_limit
    g[_G_PITCH_PRIORITY] = p.pitch_priority
    g[_G_CREST_LP] = math.exp(-2.0 * math.pi * p.crest_lp_hz * dt) if p.crest_lp_hz > 0.0 else 0.0
    g[_G_CREST_MARGIN_HEAD] = p.crest_margin_head
    g[_G_H_BIAS_Q] = p.height_bias_quartering
    return g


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
    dt = g[_G_DT]
    for i in range(n):
        spi = sp[i] if sp.shape[0] > 1 else sp[0]
        phi = y[i, M_PHI]
        theta = y[i, M_THETA]
        cf, sf = math.cos(phi), math.sin(phi)
        ct, st = math.cos(theta), math.sin(theta)
        # CG height above the surface under the bow sensor
        h_meas = point_depth_inline(y[i, M_BOW], g[_G_SENSOR_X], g[_G_SENSOR_Y], g[_G_SENSOR_Z], cf, sf, ct, st)
        w_q = spi[_S_QUARTERING] if sp.shape[1] > _S_QUARTERING else 0.0  # quartering-sea weight
        h_set = spi[_S_HEIGHT] + g[_G_H_OFFSET] + w_q * g[_G_H_BIAS_Q]
        init = x[i, K_INIT] > 0.5
        h_prev = x[i, K_H] if init else h_meas
        v_prev = x[i, K_HDOT] if init else 0.0
        az = y[i, M_AZ_CG]
        v_pred = v_prev + dt * az
        h_pred = h_prev + dt * 0.5 * (v_prev + v_pred)
        e_f = h_meas - h_pred
        h_hat = h_pred + dt * g[_G_FILT_H] * e_f
        v_hat = v_pred + dt * g[_G_FILT_V] * e_f
        e_h = h_set - h_hat
        w_ot = spi[_S_OVERTAKING] if sp.shape[1] > _S_OVERTAKING else 0.0  # overtaking-sea weight
        margin = w_ot * g[_G_CREST_MARGIN] + (1.0 - w_ot) * g[_G_CREST_MARGIN_HEAD]
        deficit = max(h_set - margin - h_meas, 0.0)  # crest at the bow
        deficit = g[_G_CREST_LP] * x[i, K_CRF] + (1.0 - g[_G_CREST_LP]) * deficit if init else deficit
        e_th0 = g[_G_THETA_C] - theta
        e_th = e_th0 + min(g[_G_K_CREST_PITCH] * deficit, g[_G_CREST_PITCH_LIMIT])
        ih = x[i, K_IH]
        ith = x[i, K_ITH]
        lp = g[_G_ACC_LP]
        qdot_raw = (y[i, M_AZ_FWD] - y[i, M_AZ_AFT]) / g[_G_ACC_BASE]
        az_f = lp * x[i, K_AZF] + (1.0 - lp) * az if init else az
        qdot_f = lp * x[i, K_QDF] + (1.0 - lp) * qdot_raw if init else qdot_raw
        a_cmd = g[_G_K_H] * e_h - g[_G_K_HDOT] * v_hat + g[_G_K_HI] * ih - g[_G_K_A] * az_f
        a_cmd -= (g[_G_K_TROUGH] * max(h_meas - h_set - g[_G_TROUGH_MARGIN], 0.0)
                  + g[_G_K_TROUGH_LIN] * (h_meas - h_set - g[_G_TROUGH_LIN_REF]))
        a_cmd += g[_G_K_CREST] * deficit
        al_cmd = g[_G_K_THETA] * e_th - g[_G_K_Q] * y[i, M_Q] + g[_G_K_THETAI] * ith - g[_G_K_QDOT] * qdot_f
        h_sym = g[_G_ALLOC_00] * a_cmd
        h_aft = g[_G_ALLOC_10] * a_cmd
        p_sym = g[_G_ALLOC_01] * al_cmd
        p_aft = g[_G_ALLOC_11] * al_cmd
        r_c = spi[_S_YAW_RATE]
        speed = y[i, M_SPEED]
        phi_c = math.atan(max(speed, 0.0) * r_c / g[_G_GRAVITY])
        phi_c = min(max(phi_c, -g[_G_BANK_LIMIT]), g[_G_BANK_LIMIT])
        d_diff = g[_G_K_PHI] * (phi_c - phi) - g[_G_K_P] * y[i, M_P]
        e_r = r_c - y[i, M_R]
        ir = x[i, K_IR]
        d_rud = g[_G_K_R] * e_r + g[_G_K_RI] * ir
        e_u = spi[_S_SPEED] - speed
        iu = x[i, K_IU]
        fl = g[_G_FLAP_LIMIT]
        rl = g[_G_RUDDER_LIMIT]
        b0 = x[i, K_TRIM + C_PORT] + p_sym + d_diff
        b1 = x[i, K_TRIM + C_STBD] + p_sym - d_diff
        b2 = x[i, K_TRIM + C_SINGLE] + p_aft
        lam = 1.0
        if g[_G_PITCH_PRIORITY] > 0.5:  # priority allocation: the heave part scaled to fit beside pitch and roll
            lam = min(_room(b0, h_sym, fl), _room(b1, h_sym, fl), _room(b2, h_aft, fl))
        raw0 = b0 + lam * h_sym
        raw1 = b1 + lam * h_sym
        raw2 = b2 + lam * h_aft
        raw3 = x[i, K_TRIM + C_RUDDER] + d_rud
        raw4 = x[i, K_TRIM + C_THROTTLE] + g[_G_K_U] * e_u + g[_G_K_UI] * iu
        cmd[i, C_PORT] = min(max(raw0, -fl), fl)
        cmd[i, C_STBD] = min(max(raw1, -fl), fl)
        cmd[i, C_SINGLE] = min(max(raw2, -fl), fl)
        cmd[i, C_RUDDER] = min(max(raw3, -rl), rl)
        cmd[i, C_THROTTLE] = min(max(raw4, 0.0), 1.0)
        hi_f = raw0 > fl or raw1 > fl
        lo_f = raw0 < -fl or raw1 < -fl
        hi_a = raw2 > fl
        lo_a = raw2 < -fl
        sh = _sgn(e_h)
        blocked_h = _freeze(0.0, hi_f, lo_f, hi_a, lo_a, _sgn(g[_G_ALLOC_00]) * sh, _sgn(g[_G_ALLOC_10]) * sh) or \
            (lam < 1.0 and sh * a_cmd > 0.0)
        sth = _sgn(e_th0)
        blocked_th = _freeze(0.0, hi_f, lo_f, hi_a, lo_a, _sgn(g[_G_ALLOC_01]) * sth, _sgn(g[_G_ALLOC_11]) * sth)
        blocked_r = (e_r > 0 and raw3 > rl) or (e_r < 0 and raw3 < -rl)
        blocked_u = (e_u > 0 and raw4 > 1.0) or (e_u < 0 and raw4 < 0.0)
        for j in range(x.shape[1]):
            new[i, j] = x[i, j]
        new[i, K_INIT] = 1.0
        new[i, K_H] = h_hat
        new[i, K_HDOT] = v_hat
        new[i, K_IH] = _clamp_i(ih if blocked_h else ih + dt * e_h, g[_G_K_HI], g[_G_IH_LIMIT])
        new[i, K_ITH] = _clamp_i(ith if blocked_th else ith + dt * e_th0, g[_G_K_THETAI], g[_G_ITH_LIMIT])
        new[i, K_IR] = _clamp_i(ir if blocked_r else ir + dt * e_r, g[_G_K_RI], g[_G_IR_LIMIT])
        new[i, K_IU] = _clamp_i(iu if blocked_u else iu + dt * e_u, g[_G_K_UI], g[_G_IU_LIMIT])
        for j in range(5):
            new[i, K_LAST + j] = cmd[i, j]
        new[i, K_AZF] = az_f
        new[i, K_QDF] = qdot_f
        new[i, K_CRF] = deficit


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
            (:func:`overtaking_weight` of the wave heading; 0 = head sea when absent) and an
            optional 5th the quartering-sea weight in [0, 1] that lowers the ride height by
            ``height_bias_quartering`` (:func:`quartering_weight`; 0 when absent).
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
