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

SEA_RAMP_S = 5.0
"""Default sea ramp-in of runs and episodes [s] (``hydrofoil-eval --sea-ramp-s``, the env's ``sea_ramp_s``):
the sea grows from calm to full over the first 5 s (:func:`ramp_factor`), so no run starts with the
craft at calm-water trim inside a crest or a trough; statistics start after the 10 s warm-up."""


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
    ramp_on: float = 0.0  # time the sea starts to ramp in [s] (:func:`ramp_factor`)
    ramp_s: float = 0.0  # ramp duration [s]; 0 = the full sea at every time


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


@njit(inline="always")
def ramp_factor(t, ramp_on, ramp_s):
    """Sea ramp-in factor at time t [s]: 0 before ``ramp_on``, 1 from ``ramp_on + ramp_s`` on.

    A cubic smoothstep 3 s^2 - 2 s^3 of s = (t - ramp_on) / ramp_s in between (value and slope
    continuous), so a run starts in calm water and meets the full sea after ``ramp_s`` seconds;
    ``ramp_s <= 0`` is 1 at every time (no ramp). Every sea sample the core takes (elevation and
    orbital velocity at every point, the bow sensor's surface) is multiplied by it.
    """
    if ramp_s <= 0.0:
        return 1.0
    r = (t - ramp_on) / ramp_s
    if r <= 0.0:
        return 0.0
    if r >= 1.0:
        return 1.0
    return r * r * (3.0 - 2.0 * r)


@njit(cache=True, fastmath=False, nogil=True)
def sea_at(mode, amp, omega, kx, ky, phase, table, t0, dt, delay0, cdx, cdy, chi_cos, chi_sin, k_c, s0,
           ramp_on, ramp_s, i, t, x, y, z, dx_b, dy_b):
    """Elevation (up) [m] and NED orbital velocity [m/s] for craft ``i`` at NED point (x, y, z), time t.

    ``dx_b, dy_b`` are the point's body-frame offsets from the CG [m] (used by mode 1 only). The
    sample is scaled by :func:`ramp_factor` (exactly 1 without a ramp).
    """
    f_r = ramp_factor(t, ramp_on, ramp_s)
    if mode == 0:
        zeta, vn, ve, vd = components_point(amp[i], omega[i], kx[i], ky[i], phase[i], t, x, y, z)
        return f_r * zeta, f_r * vn, f_r * ve, f_r * vd
    delay = delay0[i] + cdx[i] * dx_b + cdy[i] * dy_b
    zeta, uh, w = table_point(table[i], t0[i], dt, t - delay)
    depth = z if z > 0.0 else 0.0
    f = math.exp(-k_c[i] * (depth - s0[i]))
    return f_r * zeta, f_r * (f * uh * chi_cos[i]), f_r * (f * uh * chi_sin[i]), f_r * (-f * w)


def with_ramp(view: SeaView, ramp_s: float, ramp_on: float = 0.0) -> SeaView:
    """``view`` with the sea ramped in over ``ramp_s`` seconds from time ``ramp_on`` (:func:`ramp_factor`).

    Raises:
        ValueError: for a ramp outside [0, 600] s or a non-finite start.
    """
    ramp_s = float(ramp_s)
    ramp_on = float(ramp_on)
    if not (0.0 <= ramp_s <= 600.0):
        raise ValueError(f"sea_ramp_s must be in [0, 600] s, got {ramp_s!r}")
    if not math.isfinite(ramp_on):
        raise ValueError(f"the ramp start must be finite, got {ramp_on!r}")
    return view._replace(ramp_on=ramp_on, ramp_s=ramp_s)
