"""The simulation core's view of any sea: plain arrays plus one numba dispatch kernel.

Every generator (calm, regular, shaped noise, spectral) exports a :class:`SeaView` for a batch of
n craft through its ``core_view()`` method. The craft core calls :func:`sea_at` for each strip,
strut, hull station and sensor at each RK4 stage; nothing else of a sea object enters the hot path.

Mode 0, components (calm N = 0, regular N = 1, spectral N >= 1): exact Airy kinematics at the NED
point (see :mod:`hydrofoil_env.sea.kinematics`).

Mode 1, table (shaped noise, eqs 11-16): the sampled lead signal ``table[i]`` (L, 3) =
[zeta, u_h, w] at the craft's reference point, read at the delayed time
``t - (delay0 + cdx * dx_b + cdy * dy_b)`` where (dx_b, dy_b) is the point's body-frame offset from
the CG [m] (eq 16: the foils see the height sensor's sea displaced in time). The table's u_h and w
hold at the fitted depth s0; at depth d below the mean surface they are scaled by
``exp(-k_c (max(d, 0) - s0))`` (k_c: wavenumber of the velocity spectrum's centroid). u_h is along
the earth direction of wave travel (chi_cos, chi_sin); w is positive up.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .kinematics import components_point, table_point

MODE_COMPONENTS = 0
MODE_TABLE = 1


class SeaView(NamedTuple):
    """Arrays describing the sea for n craft (see module docstring for the two modes)."""

    mode: int
    amp: np.ndarray  # (n, N) [m]
    omega: np.ndarray  # (n, N) [rad/s]
    kx: np.ndarray  # (n, N) [rad/m]
    ky: np.ndarray  # (n, N) [rad/m]
    phase: np.ndarray  # (n, N) [rad]
    table: np.ndarray  # (n, L, 3) [m, m/s, m/s]
    t0: np.ndarray  # (n,) time of table sample 0 [s]
    dt: float  # table sample spacing [s]
    delay0: np.ndarray  # (n,) [s]
    cdx: np.ndarray  # (n,) [s/m]
    cdy: np.ndarray  # (n,) [s/m]
    chi_cos: np.ndarray  # (n,) [-]
    chi_sin: np.ndarray  # (n,) [-]
    k_c: np.ndarray  # (n,) [rad/m]
    s0: np.ndarray  # (n,) [m]


def components_view(amp: np.ndarray, omega: np.ndarray, kx: np.ndarray, ky: np.ndarray,
                    phase: np.ndarray) -> SeaView:
    """A mode-0 view from (n, N) component arrays (N may be 0 for calm water)."""
    n = amp.shape[0]
    z1 = np.zeros(n)
    return SeaView(MODE_COMPONENTS, *(np.ascontiguousarray(a, dtype=float) for a in (amp, omega, kx, ky, phase)),
                   np.zeros((n, 1, 3)), z1, 1.0, z1, z1, z1, z1 + 1.0, z1, z1, z1)


def calm_view(n: int) -> SeaView:
    """Calm water for n craft."""
    e = np.zeros((n, 0))
    return components_view(e, e, e, e, e)


@njit(cache=True, fastmath=False, nogil=True)
def sea_at(mode, amp, omega, kx, ky, phase, table, t0, dt, delay0, cdx, cdy, chi_cos, chi_sin, k_c, s0,
           i, t, x, y, z, dx_b, dy_b):
    """Elevation (up) [m] and NED orbital velocity [m/s] for craft ``i`` at NED point (x, y, z), time t.

    ``dx_b, dy_b`` are the point's body-frame offsets from the CG [m] (used by mode 1 only).
    """
    if mode == 0:
        return components_point(amp[i], omega[i], kx[i], ky[i], phase[i], t, x, y, z)
    delay = delay0[i] + cdx[i] * dx_b + cdy[i] * dy_b
    zeta, uh, w = table_point(table[i], t0[i], dt, t - delay)
    depth = z if z > 0.0 else 0.0
    f = math.exp(-k_c[i] * (depth - s0[i]))
    return zeta, f * uh * chi_cos[i], f * uh * chi_sin[i], -f * w
