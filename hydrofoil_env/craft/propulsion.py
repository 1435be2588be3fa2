"""Waterjet thrust vs speed with throttle; optional variable-area nozzle curve."""

from __future__ import annotations

from numba import njit


@njit(inline="always")
def thrust(throttle, u, t_design, u_design, slope, variable_nozzle):
    """Thrust [N] along body x.

    Fixed nozzle: T = throttle * T_d * max(0, 1 - slope (u/U_d - 1)). Variable-area nozzle: times
    min(1.3, 1 + 0.81 (u/U_d - 1)^2) (+15 % at 43 % overspeed, equal at design, paper file's
    first paragraph). ``throttle`` is clamped to [0, 1] and ``u`` to >= 0.

    Args:
        throttle: Throttle command [-].
        u: Surge speed [m/s].
        t_design: Full-throttle thrust at the design speed [N].
        u_design: Design speed [m/s].
        slope: Relative thrust loss per unit u/U_d [-].
        variable_nozzle: Use the variable-area curve.
    """
    th = throttle if throttle > 0.0 else 0.0
    th = th if th < 1.0 else 1.0
    uu = u if u > 0.0 else 0.0
    s = uu / u_design - 1.0
    c = 1.0 - slope * s
    if c < 0.0:
        c = 0.0
    if variable_nozzle:
        m = 1.0 + 0.81 * s * s
        c *= m if m < 1.3 else 1.3
    return th * t_design * c
