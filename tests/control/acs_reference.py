"""NumPy reference of the compiled ACS law (:func:`hydrofoil_env.control.acs.acs_command`), for tests only.

Written independently of the numba kernel, array-wise over the craft; ``test_acs.py`` pins the two
together to 1e-13. It lives under tests/ because nothing in the package runs it (issue 19).
"""

from __future__ import annotations

import math

import numpy as np

from hydrofoil_env.control.acs import (  # noqa: F401 - the kernel's layout constants
    C_PORT,
    C_RUDDER,
    C_SINGLE,
    C_STBD,
    C_THROTTLE,
    K_AZF,
    K_CRF,
    K_H,
    K_HDOT,
    K_IH,
    K_INIT,
    K_IR,
    K_ITH,
    K_IU,
    K_LAST,
    K_QDF,
    K_TRIM,
    M_AZ_AFT,
    M_AZ_CG,
    M_AZ_FWD,
    M_BOW,
    M_P,
    M_PHI,
    M_Q,
    M_R,
    M_SPEED,
    M_THETA,
    NS_ACS,
    AcsParams,
    _check_inputs,
    _clamp_integral,
    acs_command,
    acs_reset,
    bank_command,
    overtaking_weight,
)


def acs_command_reference(p: AcsParams, state: np.ndarray, measured: np.ndarray, setpoint: np.ndarray,
                          dt: float) -> tuple[np.ndarray, np.ndarray]:
    """NumPy reference of :func:`~hydrofoil_env.control.acs.acs_command`: the same arguments, results
    and errors (see its docstring), written array-wise instead of as the compiled loop."""
    x, y, sp, dt = _check_inputs(state, measured, setpoint, dt)
    n = x.shape[0]
    sp = np.broadcast_to(sp, (n, sp.shape[1]))

    phi, theta = y[:, M_PHI], y[:, M_THETA]
    p_rate, q_rate, r_rate = y[:, M_P], y[:, M_Q], y[:, M_R]
    az = y[:, M_AZ_CG]
    speed = y[:, M_SPEED]
    trim_u = x[:, K_TRIM:K_TRIM + 5]

    # --- height: bow reading referred to the CG, complementary filter with the CG accelerometer
    ct, st = np.cos(theta), np.sin(theta)
    cf, sf = np.cos(phi), np.sin(phi)
    # NED z of the sensor = z_cg - x_s sin(theta) + y_s cos(theta) sin(phi) + z_s cos(theta) cos(phi)
    lever = -p.sensor_x * st + p.sensor_y * ct * sf + p.sensor_z * ct * cf
    h_meas = y[:, M_BOW] + lever  # CG height above the surface under the sensor [m]
    lever_c = -p.sensor_x * math.sin(p.theta_c) + p.sensor_z * math.cos(p.theta_c)
    w_q = sp[:, 4] if sp.shape[1] > 4 else np.zeros(n)  # quartering-sea weight
    h_set = sp[:, 0] + lever_c + p.height_bias + w_q * p.height_bias_quartering
    init = x[:, K_INIT] > 0.5
    h_prev = np.where(init, x[:, K_H], h_meas)
    v_prev = np.where(init, x[:, K_HDOT], 0.0)
    k1 = 2.0 * p.zeta_c * p.omega_c
    k2 = p.omega_c * p.omega_c
    # predict with the accelerometer, correct with the sensor (semi-implicit, stable for omega_c dt < 1)
    v_pred = v_prev + dt * az
    h_pred = h_prev + dt * 0.5 * (v_prev + v_pred)
    e_f = h_meas - h_pred
    h_hat = h_pred + dt * k1 * e_f
    v_hat = v_pred + dt * k2 * e_f

    # --- heave and pitch commands (accelerations), allocated to the flaps
    e_h = h_set - h_hat
    w_ot = sp[:, 3] if sp.shape[1] > 3 else np.zeros(n)  # overtaking-sea weight
    margin = w_ot * p.crest_margin + (1.0 - w_ot) * p.crest_margin_head
    deficit = np.maximum(h_set - margin - h_meas, 0.0)  # crest at the bow
    lpc = math.exp(-2.0 * math.pi * p.crest_lp_hz * dt) if p.crest_lp_hz > 0.0 else 0.0
    deficit = np.where(init, lpc * x[:, K_CRF] + (1.0 - lpc) * deficit, deficit)
    e_th0 = p.theta_c - theta
    e_th = e_th0 + np.minimum(p.k_crest_pitch * deficit, p.crest_pitch_limit)
    ih = x[:, K_IH]
    ith = x[:, K_ITH]
    # first-order low-pass (exact discretisation) of the acceleration feedbacks
    lp = math.exp(-2.0 * math.pi * p.accel_lp_hz * dt) if p.accel_lp_hz > 0.0 else 0.0
    qdot_raw = (y[:, M_AZ_FWD] - y[:, M_AZ_AFT]) / (p.accel_fwd_x - p.accel_aft_x)
    az_f = np.where(init, lp * x[:, K_AZF] + (1.0 - lp) * az, az)
    qdot_f = np.where(init, lp * x[:, K_QDF] + (1.0 - lp) * qdot_raw, qdot_raw)
    a_cmd = p.k_h * e_h - p.k_hdot * v_hat + p.k_hi * ih - p.k_a * az_f
    a_cmd = a_cmd - (p.k_trough * np.maximum(h_meas - h_set - p.trough_margin, 0.0)
                     + p.k_trough_lin * (h_meas - h_set - p.trough_lin_ref))
    a_cmd = a_cmd + p.k_crest * deficit
    al_cmd = p.k_theta * e_th - p.k_q * q_rate + p.k_thetai * ith
    # vertical accelerometers (+ up) at x_f and x_a: a_f - a_a = (x_f - x_a) q_dot (rigid body)
    al_cmd = al_cmd - p.k_qdot * qdot_f
    alloc = np.asarray(p.alloc, dtype=float)
    h_sym, h_aft = alloc[0, 0] * a_cmd, alloc[1, 0] * a_cmd  # heave parts
    p_sym, p_aft = alloc[0, 1] * al_cmd, alloc[1, 1] * al_cmd  # pitch parts

    # --- roll with coordinated-turn bank command
    r_c = sp[:, 1]
    phi_c = bank_command(np.maximum(speed, 0.0), r_c, p.bank_limit)
    d_diff = p.k_phi * (phi_c - phi) - p.k_p * p_rate

    # --- yaw rate to rudder
    e_r = r_c - r_rate
    ir = x[:, K_IR]
    d_rud = p.k_r * e_r + p.k_ri * ir

    # --- speed by throttle
    e_u = sp[:, 2] - speed
    iu = x[:, K_IU]
    thr = trim_u[:, C_THROTTLE] + p.k_u * e_u + p.k_ui * iu

    base = np.stack([trim_u[:, C_PORT] + p_sym + d_diff, trim_u[:, C_STBD] + p_sym - d_diff,
                     trim_u[:, C_SINGLE] + p_aft], axis=1)
    part = np.stack([h_sym, h_sym, h_aft], axis=1)
    lam = np.ones(n)
    if p.pitch_priority > 0.5:  # the largest fraction of the heave part that fits beside pitch and roll
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(part > 0, (p.flap_limit - base) / part,
                            np.where(part < 0, (-p.flap_limit - base) / part, 1.0))
        lam = np.clip(room, 0.0, 1.0).min(axis=1)
    raw = np.empty((n, 5))
    raw[:, :3] = base + lam[:, None] * part
    raw[:, C_RUDDER] = trim_u[:, C_RUDDER] + d_rud
    raw[:, C_THROTTLE] = thr
    lo = np.array([-p.flap_limit, -p.flap_limit, -p.flap_limit, -p.rudder_limit, 0.0])
    hi = np.array([p.flap_limit, p.flap_limit, p.flap_limit, p.rudder_limit, 1.0])
    cmd = np.clip(raw, lo, hi)

    # --- anti-windup: conditional integration (freeze an integrator whose push would deepen a saturation)
    sat_hi = raw > hi
    sat_lo = raw < lo
    # heave integral raises the symmetric flaps of both foils (alloc row signs)
    s_f = np.sign(alloc[0, 0])
    s_a = np.sign(alloc[1, 0])
    push_f = s_f * np.sign(e_h)
    push_a = s_a * np.sign(e_h)
    blocked_h = (((push_f > 0) & (sat_hi[:, C_PORT] | sat_hi[:, C_STBD]))
                 | ((push_f < 0) & (sat_lo[:, C_PORT] | sat_lo[:, C_STBD]))
                 | ((push_a > 0) & sat_hi[:, C_SINGLE]) | ((push_a < 0) & sat_lo[:, C_SINGLE]))
    blocked_h = blocked_h | ((lam < 1.0) & (np.sign(e_h) * a_cmd > 0.0))
    ih_new = np.where(blocked_h, ih, ih + dt * e_h)
    t_f = np.sign(alloc[0, 1])
    t_a = np.sign(alloc[1, 1])
    pf = t_f * np.sign(e_th0)
    pa = t_a * np.sign(e_th0)
    blocked_th = (((pf > 0) & (sat_hi[:, C_PORT] | sat_hi[:, C_STBD]))
                  | ((pf < 0) & (sat_lo[:, C_PORT] | sat_lo[:, C_STBD]))
                  | ((pa > 0) & sat_hi[:, C_SINGLE]) | ((pa < 0) & sat_lo[:, C_SINGLE]))
    ith_new = np.where(blocked_th, ith, ith + dt * e_th0)
    blocked_r = ((e_r > 0) & sat_hi[:, C_RUDDER]) | ((e_r < 0) & sat_lo[:, C_RUDDER])
    ir_new = np.where(blocked_r, ir, ir + dt * e_r)
    blocked_u = ((e_u > 0) & sat_hi[:, C_THROTTLE]) | ((e_u < 0) & sat_lo[:, C_THROTTLE])
    iu_new = np.where(blocked_u, iu, iu + dt * e_u)

    new = x.copy()
    new[:, K_INIT] = 1.0
    new[:, K_H] = h_hat
    new[:, K_HDOT] = v_hat
    new[:, K_IH] = _clamp_integral(ih_new, ih, p.k_hi, p.ih_limit)
    new[:, K_ITH] = _clamp_integral(ith_new, ith, p.k_thetai, p.ith_limit)
    new[:, K_IR] = _clamp_integral(ir_new, ir, p.k_ri, p.ir_limit)
    new[:, K_IU] = _clamp_integral(iu_new, iu, p.k_ui, p.iu_limit)
    new[:, K_LAST:K_LAST + 5] = cmd
    new[:, K_AZF] = az_f
    new[:, K_QDF] = qdot_f
    new[:, K_CRF] = deficit
    return cmd, new
