"""Foil strip kernels: depth factor, ventilation blend, lift and drag coefficients, strip force.

Per strip (physics.md 2.1-2.6), with local relative velocity (vx, vz) in the body x-z plane
(velocity of the strip *through the water*; vz > 0 = moving down = flow from below) and local
submergence h under the instantaneous surface:

* alpha = atan2(vz, |vx|); alpha_eff = alpha + incidence + tau delta_flap - epsilon (rear foil);
* C_L,wet = K_fs(h/c) F(Fn_h) C_La alpha_eff with the image factor
  K_fs = (1 + 16 r^2) / (2 + 16 r^2), r = h/c, and (optionally) the Hough & Moran finite-Froude
  ratio F = K_HM(Fn) / K_HM(inf) (capped at 1). The Hough & Moran table is for h/c = 1, where
  Fn_h = Fn_c; we evaluate it at the chord Froude number Fn_c = U / sqrt(g c), so depth enters
  through the image factor only (choice, estimate), and with the craft's surge speed rather than
  each strip's local speed (it is a speed effect; this keeps it to one exp per chord and
  derivative). Evaluating it at the local Fn_h instead makes the lift *grow* as a foil rises at
  40 kn, which gives spurious heave and roll divergence;
* ventilated: C_L = vent_lift_factor * C_La alpha_eff (Tulin pi/2 alpha vs 2 pi alpha);
* wetted strips blend smoothly to the ventilated value for h/c < proximity_depth, and every strip
  ramps to zero lift as h/c -> 0 (a strip out of the water lifts nothing);
* |C_L| <= cl_max; C_D = C_D0 + flap drag + C_L^2/(pi e A) (1 + sigma) + wave drag (wetted),
  C_D0 + |C_L alpha_eff| (ventilated);
* force = q S (C_L * lift direction - C_D * flow direction), written without dividing by |V|.
"""

from __future__ import annotations

import math

from numba import njit

# Hough & Moran (1969) 2-D, h/c = 1 (physics.md 2.3): K vs Fn_h
#   Fn: 0, 1, 1.5, 2, 2.5, 4, 6, 8, 10, 25 -> K: 1.00, 0.72, 0.60, 0.62, 0.65, 0.76, 0.85, 0.90, 0.91, 0.92.
# For Fn >= 2 we use the smooth fit K = 0.925 - 0.615 exp(-Fn / 2.85) (within 0.02 of every entry),
# so the lift is smooth in speed where the craft flies (a piecewise-linear table would put kinks in
# the dynamics and spoil RK4's order); below Fn = 2 the table is interpolated linearly.
_HM_LOW_FN = (0.0, 1.0, 1.5, 2.0)
_HM_LOW_K = (1.00, 0.72, 0.60, 0.925 - 0.615 * math.exp(-2.0 / 2.85))  # last = the fit at Fn = 2
_K_INF_H1 = 17.0 / 18.0  # image factor at h/c = 1: the table's infinite-Froude reference


@njit(inline="always")
def smoothstep(s):
    """Cubic 0 -> 1 ramp on s in [0, 1], clamped outside."""
    if s <= 0.0:
        return 0.0
    if s >= 1.0:
        return 1.0
    return s * s * (3.0 - 2.0 * s)


@njit(inline="always")
def froude_ratio(fn):
    """Hough & Moran finite-Froude lift ratio relative to the infinite-Froude image factor [-]."""
    if fn >= 2.0:
        k = 0.925 - 0.615 * math.exp(-fn / 2.85)
    elif fn <= 0.0:
        k = 1.0
    else:
        k = _HM_LOW_K[3]
        for j in range(1, 4):
            if fn <= _HM_LOW_FN[j]:
                f = (fn - _HM_LOW_FN[j - 1]) / (_HM_LOW_FN[j] - _HM_LOW_FN[j - 1])
                k = _HM_LOW_K[j - 1] + f * (_HM_LOW_K[j] - _HM_LOW_K[j - 1])
                break
    r = k / _K_INF_H1
    return r if r < 1.0 else 1.0


@njit(inline="always")
def depth_factor(h, chord, speed2, g, use_froude):
    """Free-surface lift factor K_fs(h/c) [* F(Fn_c)] for submergence h [m] (h > 0)."""
    r = h / chord
    k = (1.0 + 16.0 * r * r) / (2.0 + 16.0 * r * r)
    if use_froude:
        k *= froude_ratio(math.sqrt(speed2 / (g * chord)))
    return k


@njit(inline="always")
def strip_coefficients_at(ae, h, vx, vz, delta, ventilated, chord, a, cd0, indk, bspan, clmax, froude, wave_drag,
                          flap_drag, vent_lift, prox, emerge, g, ichord=0.0, hb16=0.0, iprox=0.0, iemerge=0.0):
    """Lift and drag coefficients of one strip at the effective angle of attack ``ae`` [rad].

    ``ae`` is measured from the zero-lift line: quasi-steady, atan2(vz, |vx|) + incidence + tau delta
    - downwash; with the unsteady-lift filters the filtered angle (the circulation's angle), so the
    nonlinear part (depth and Froude factors, ventilation blend, emergence ramp, cl_max cap) acts on
    the instantaneous lift.

    Args:
        ae: Effective angle of attack [rad].
        h: Submergence of the strip quarter chord under the instantaneous surface [m].
        vx, vz: Strip velocity through the water, body x and z [m/s].
        delta: Flap angle [rad] (+ = trailing edge down).
        ventilated: Hysteresis flag (True = ventilated).
        chord, a, cd0, indk, bspan: Strip geometry and section data (see model.py).
        froude: Finite-Froude ratio F(Fn_c) of this strip (1 = off), see :func:`froude_ratio`.
        clmax, wave_drag, flap_drag, vent_lift, prox, emerge: HydroParams values.
        g: Gravity [m/s^2].
        ichord, hb16, iprox, iemerge: Optional precomputed 1/chord, 16/bspan, 1/prox, 1/emerge
            (0 = compute them here); they save divisions in the hot loop.

    Returns:
        (C_L target, C_D, ae).
    """
    if ichord == 0.0:
        ichord = 1.0 / chord
        hb16 = 16.0 / bspan
        iprox = 1.0 / prox if prox > 0.0 else 0.0
        iemerge = 1.0 / emerge
    if h <= 0.0:
        return 0.0, cd0, ae
    cll = a * ae
    r = h * ichord
    e = smoothstep(r * iemerge)
    if ventilated or r < prox:
        clv = vent_lift * cll
        if clv > clmax:
            clv = clmax
        elif clv < -clmax:
            clv = -clmax
        cdv = cd0 + abs(clv * ae)
        if ventilated:
            return e * clv, cdv, ae
    else:
        clv = 0.0
        cdv = 0.0
    rr = 16.0 * r * r
    clw = froude * (1.0 + rr) / (2.0 + rr) * cll
    if clw > clmax:
        clw = clmax
    elif clw < -clmax:
        clw = -clmax
    hb = h * hb16
    d10 = delta * 5.729577951308232  # delta / 10 deg
    clw2 = clw * clw
    cdw = cd0 + flap_drag * d10 * d10 + clw2 * indk * (1.0 + 1.0 / (1.0 + hb * hb))
    v2 = vx * vx + vz * vz
    if wave_drag and v2 > 1e-6:
        gv = g / v2
        cdw += 0.5 * clw2 * (gv * chord) * math.exp(-2.0 * gv * h)
    if r < prox:
        s = smoothstep(r * iprox)
        return e * (s * clw + (1.0 - s) * clv), s * cdw + (1.0 - s) * cdv, ae
    return e * clw, cdw, ae


@njit(inline="always")
def strip_force(half_rho_s, vx, vz, cl, cd):
    """Body-frame (X, Z) force [N] of a strip moving at (vx, vz) through the water.

    Lift is perpendicular to the flow in the x-z plane (upwards for forward motion), drag along
    the flow: F = 1/2 rho S |V| (C_L (vz, -vx) - C_D (vx, vz)).
    """
    v = math.sqrt(vx * vx + vz * vz)
    k = half_rho_s * v
    return k * (cl * vz - cd * vx), k * (-cl * vx - cd * vz)
