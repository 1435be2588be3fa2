"""Heave/pitch control allocation: symmetric forward flaps and aft flap from acceleration commands.

The flap-power matrix ``P`` maps flap deflections to rigid-body accelerations at the design trim:

    [heave acceleration up [m/s^2], pitch acceleration [rad/s^2]] = P @ [delta_sym, delta_aft] [rad]

where ``delta_sym`` moves both forward flaps together. ``FLAP_POWER_REF70`` holds the values of
``sim.trim.linearise`` for REF-70 at 40 kn, 1.9 m (columns of its A matrix for the actuator
states; a test pins the constant to a fresh linearisation within 2 %). They agree with the
quasi-steady estimates of ``reference/physics.md`` 1.4 (L_delta,f = 3.6 MN/rad against
m * 31.9 = 2.3 MN/rad here with the added mass and finite-Froude depth factor included).
"""

from __future__ import annotations

import numpy as np

__all__ = ["FLAP_POWER_REF70", "allocation_matrix", "flap_power_from_linearisation"]

FLAP_POWER_REF70 = ((31.937, 21.978), (6.258, -6.750))
"""REF-70 flap power [[up-accel/delta_sym, up-accel/delta_aft], [pitch-accel/delta_sym, pitch-accel/delta_aft]]
[m/s^2/rad, rad/s^2/rad] (from ``sim.trim.linearise`` at 40 kn, 1.9 m submergence)."""


def allocation_matrix(power: tuple[tuple[float, float], tuple[float, float]] | np.ndarray) -> np.ndarray:
    """Inverse of the flap-power matrix: [delta_sym, delta_aft] = alloc @ [a_up, alpha].

    Args:
        power: (2, 2) flap-power matrix (see module docstring).

    Returns:
        (2, 2) allocation matrix [rad/(m/s^2), rad/(rad/s^2)].

    Raises:
        ValueError: if the matrix is singular (the flaps cannot separate heave from pitch).
    """
    pm = np.asarray(power, dtype=float)
    if pm.shape != (2, 2) or not np.isfinite(pm).all():
        raise ValueError(f"power must be a finite 2 x 2 matrix, got {power!r}")
    if abs(np.linalg.det(pm)) < 1e-9 * np.abs(pm).max() ** 2:
        raise ValueError("power matrix is singular: heave and pitch cannot be allocated separately")
    return np.linalg.inv(pm)


def flap_power_from_linearisation(a_mat: np.ndarray, *, i_w: int = 8, i_q: int = 10, i_delta: int = 12) -> np.ndarray:
    """Flap-power matrix from the A matrix of ``sim.trim.linearise`` (actuator-state columns).

    Args:
        a_mat: (NX, NX) Jacobian of the core's derivative.
        i_w: Row of w (body heave velocity, + down).
        i_q: Row of q (pitch rate).
        i_delta: First actuator-state column (port, starboard, single flap).

    Returns:
        (2, 2) flap-power matrix.
    """
    a = np.asarray(a_mat, dtype=float)
    sym = a[:, i_delta] + a[:, i_delta + 1]
    aft = a[:, i_delta + 2]
    return np.array([[-sym[i_w], -aft[i_w]], [sym[i_q], aft[i_q]]])
