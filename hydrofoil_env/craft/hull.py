"""Hull contact / slam kernel per keel station (physics.md 2.7; Zarnick-type strip model).

Each station is a wedge of deadrise beta and half-beam b. With keel immersion d under the local
surface (d > 0 = contact) and normal entry velocity V_n (body z, + = into the water):

* hydrostatic: rho g A_sub dx, A_sub of the wedge (capped at the chine), acting earth-up;
* momentum (von Karman added mass, Wagner splash-up): m_a = pi/2 rho c_w^2,
  c_w = min(pi/2 d cot beta, b), force (dm_a/dd) V_n^2 dx while entering (V_n capped at 4 m/s
  in this term for numerical robustness), plus a linear damping ``damping * V_n * dx``;
* friction, spray and speed loss: 1/2 rho C_f girth dx |V| V_x; cross-flow drag on the sides.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True)
def station_force(d, vx, vy, vz, dx, halfb, tanb, rho, g, cf, damp):
    """Forces of one immersed keel station.

    Args:
        d: Keel immersion under the local surface [m] (<= 0: no contact).
        vx, vy, vz: Station velocity through the water, body axes [m/s].
        dx: Station length [m].
        halfb: Half-beam at the chine [m].
        tanb: tan(deadrise) [-].
        rho, g: Water density [kg/m^3], gravity [m/s^2].
        cf: Friction / speed-loss coefficient [-].
        damp: Linear damping per metre [N s/m^2].

    Returns:
        (hydrostatic force magnitude (earth up) [N], body X, Y, Z of the dynamic forces [N]).
    """
    if d <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    hc = halfb * tanb  # chine height above keel
    if d < hc:
        area = d * d / tanb
        cs = d / tanb
    else:
        area = halfb * hc + 2.0 * halfb * (d - hc)
        cs = halfb
    f_hs = rho * g * area * dx
    cw = 0.5 * math.pi * d / tanb
    dma = 0.0
    if cw < halfb:
        dma = math.pi * rho * cw * 0.5 * math.pi / tanb
    fz = -damp * vz * dx
    if vz > 0.0:
        vn = vz if vz < 4.0 else 4.0
        fz -= dma * vn * vn * dx
    v = math.sqrt(vx * vx + vy * vy + vz * vz)
    girth = 2.0 * cs * math.sqrt(1.0 + tanb * tanb)
    fx = -0.5 * rho * cf * girth * dx * v * vx
    side = d if d < 2.0 * hc + 1.0 else 2.0 * hc + 1.0
    fy = -0.5 * rho * 1.0 * side * dx * abs(vy) * vy
    return f_hs, fx, fy, fz
