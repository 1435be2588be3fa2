"""Strut kernel: side force vs local sideslip over the instantaneous wetted depth (physics.md 2.5).

A strut is a vertical lifting surface of span h_wet (wetted depth) and chord c:
``C_Y = C_Ya(A_eff) (beta + steer * delta_r)``, A_eff = aspect_factor * h_wet / c (Helmbold),
capped at |C_Y| <= cl_max; ventilated struts keep ``vent_factor`` of it. Drag: C_D0 on the wetted
area, induced C_Y^2 / (0.9 pi A_eff), and Hoerner spray drag 0.24 q t^2. The force acts at the
centre of pressure, ``cp_fraction * h_wet`` below the local surface.
"""

from __future__ import annotations

import math

from numba import njit


@njit(inline="always")
def strut_force(h_wet, vx, vy, delta_r, steer, ventilated, chord, thick, aspf, vfac, cd0, rho, clmax):
    """Body-frame (X, Y) force [N] of one strut and its effective sideslip.

    Args:
        h_wet: Wetted depth [m] (0 = strut out of the water).
        vx, vy: Strut velocity through the water at the centre of pressure, body x and y [m/s].
        delta_r: Rudder angle [rad] (only used if ``steer`` != 0).
        steer: +1 / -1 for the steerable strut (sign that makes rudder + a positive yaw moment), 0 otherwise.
        ventilated: Hysteresis flag.
        chord, thick, aspf, vfac, cd0: Strut data (model.py ``T_*``).
        rho: Water density [kg/m^3].
        clmax: Side-force coefficient cap [-].

    Returns:
        (X, Y, beta_eff [rad]).
    """
    beta = math.atan2(vy, abs(vx))
    be = beta + steer * delta_r
    if h_wet <= 0.0:
        return 0.0, 0.0, be
    ae = aspf * h_wet / chord
    cya = 2.0 * math.pi * ae / (2.0 + math.sqrt(ae * ae + 4.0))
    cy = cya * be
    if cy > clmax:
        cy = clmax
    elif cy < -clmax:
        cy = -clmax
    if ventilated:
        cy *= vfac
    cd = cd0 + cy * cy / (0.9 * math.pi * ae)
    area = chord * h_wet
    t = thick * chord
    cd += 0.24 * t * t / area
    v = math.sqrt(vx * vx + vy * vy)
    k = 0.5 * rho * area * v
    # side force perpendicular to the flow (to port for a craft slipping to starboard)
    return k * (cy * vy - cd * vx), k * (-cy * vx - cd * vy), be
