"""Reference frames and the Euler-angle kinematics: the one place the frames are stated and the rotation is written.

Frames (Fossen 2021, ch. 2; SNAME): NED earth frame (x north, y east, z down) and the body frame
FRD about the CG (x forward, y starboard, z down). The attitude is the zyx Euler triple
(phi, theta, psi) = (roll, pitch, yaw) [rad]; the body-to-NED rotation is
R = Rz(psi) Ry(theta) Rx(phi) (Fossen's ``Rzyx``), so a body vector r has the NED image R r and
the NED position of a body point is p + R r.

Each function is plain arithmetic on its arguments, so one body serves two callers: NumPy code
calls it on floats or arrays (elementwise), and the numba kernels call its ``*_inline`` form
(``njit(inline="always")`` of the same function, inlined at numba-IR level). The operation order is
that of the kernels' former inline copies, so moving them here changed no bit (the renderer's own
copy rounded two elements differently, by at most one ulp; its frames came out identical). Numba
caches do not see edits to inline helpers: delete the ``*.nbi``/``*.nbc`` files after editing.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "euler_rates",
    "euler_rates_inline",
    "euler_trig",
    "euler_trig_inline",
    "point_depth",
    "point_depth_inline",
    "rzyx",
    "rzyx_terms",
    "rzyx_terms_inline",
]

COS_THETA_FLOOR = 1e-6
"""Smallest |cos(theta)| of the Euler-rate transform (the singularity at theta = +-90 deg)."""


def euler_trig(phi, theta, psi):
    """(cos phi, sin phi, cos theta, sin theta, cos psi, sin psi) of scalar angles [rad] (``math``)."""
    return math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)


def rzyx_terms(cf, sf, ct, st, cp, sp):
    """The nine elements of R = Rz(psi) Ry(theta) Rx(phi), row-major (R00, R01, ..., R22).

    Args:
        cf, sf, ct, st, cp, sp: cos/sin of phi, theta, psi (floats or arrays of one shape).
    """
    return (cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st,
            sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf,
            -st, ct * sf, ct * cf)


def point_depth(z, rx, ry, rz, cf, sf, ct, st):
    """NED z of the body point r = (rx, ry, rz) [m] for a CG at NED depth z [m]: z + (R r)_z.

    Written from the trigonometric terms, z - rx sin(theta) + ry cos(theta) sin(phi) +
    rz cos(theta) cos(phi) (the ACS and the bow-sensor reading); the force kernels form the same
    sum from the R elements (:func:`rzyx_terms`), which rounds differently.
    """
    return z - rx * st + ry * ct * sf + rz * ct * cf


def euler_rates(p, q, r, cf, sf, ct, st):
    """Euler-angle rates (phi_dot, theta_dot, psi_dot) [rad/s] of body rates (p, q, r) (Fossen's ``Tzyx``).

    |cos(theta)| is floored at :data:`COS_THETA_FLOOR` so the transform stays finite at
    theta = +-90 deg (scalars only).
    """
    ctg = ct
    if abs(ctg) < COS_THETA_FLOOR:
        ctg = COS_THETA_FLOOR if ctg >= 0.0 else -COS_THETA_FLOOR
    qs = q * sf + r * cf
    return p + qs * st / ctg, q * cf - r * sf, qs / ctg


def rzyx(phi, theta, psi) -> np.ndarray:
    """Body-to-NED rotation matrices (..., 3, 3) of Euler angles [rad] (floats or arrays of one shape)."""
    phi, theta, psi = np.broadcast_arrays(np.asarray(phi, dtype=float), np.asarray(theta, dtype=float),
                                          np.asarray(psi, dtype=float))
    terms = rzyx_terms(np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi))
    return np.stack(np.broadcast_arrays(*terms), axis=-1).reshape(*phi.shape, 3, 3)


euler_trig_inline = njit(inline="always")(euler_trig)
rzyx_terms_inline = njit(inline="always")(rzyx_terms)
point_depth_inline = njit(inline="always")(point_depth)
euler_rates_inline = njit(inline="always")(euler_rates)
