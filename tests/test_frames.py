"""The frames module: the zyx rotation, the body-point depth and the Euler rates, NumPy and kernel forms."""

import math

import numpy as np
from numba import njit

from hydrofoil_env.frames import (
    COS_THETA_FLOOR,
    euler_rates,
    euler_rates_inline,
    euler_trig,
    euler_trig_inline,
    point_depth,
    point_depth_inline,
    rzyx,
    rzyx_terms,
    rzyx_terms_inline,
)


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@njit
def _kernel_forms(phi, theta, psi, rx, ry, rz, z, p, q, r):
    cf, sf, ct, st, cp, sp = euler_trig_inline(phi, theta, psi)
    return (rzyx_terms_inline(cf, sf, ct, st, cp, sp), point_depth_inline(z, rx, ry, rz, cf, sf, ct, st),
            euler_rates_inline(p, q, r, cf, sf, ct, st))


def test_rzyx_is_rz_ry_rx_and_batched():
    rng = np.random.default_rng(0)
    ang = rng.uniform(-1.2, 1.2, (5, 3))
    R = rzyx(ang[:, 0], ang[:, 1], ang[:, 2])
    assert R.shape == (5, 3, 3)
    for k, (phi, theta, psi) in enumerate(ang):
        np.testing.assert_allclose(R[k], _rz(psi) @ _ry(theta) @ _rx(phi), rtol=0, atol=1e-15)
        np.testing.assert_allclose(R[k] @ R[k].T, np.eye(3), rtol=0, atol=1e-15)
    assert rzyx(0.1, 0.2, 0.3).shape == (3, 3)


def test_kernel_forms_equal_the_python_forms_bit_for_bit():
    rng = np.random.default_rng(1)
    for phi, theta, psi, rx, ry, rz, z, p, q, r in rng.uniform(-1.5, 1.5, (50, 10)):
        trig = euler_trig(phi, theta, psi)
        terms, depth, rates = _kernel_forms(phi, theta, psi, rx, ry, rz, z, p, q, r)
        assert terms == rzyx_terms(*trig)
        assert depth == point_depth(z, rx, ry, rz, *trig[:4])
        assert rates == euler_rates(p, q, r, *trig[:4])


def test_point_depth_is_the_ned_z_of_the_point():
    phi, theta, psi, z = 0.1, -0.2, 2.0, -1.3
    r = np.array([8.0, -1.5, 2.0])
    cf, sf, ct, st, _, _ = euler_trig(phi, theta, psi)
    assert math.isclose(point_depth(z, *r, cf, sf, ct, st), z + (rzyx(phi, theta, psi) @ r)[2], abs_tol=1e-14)


def test_euler_rates_invert_the_body_rates_and_stay_finite_at_90_deg():
    phi, theta = 0.3, 0.4
    rates = np.array([0.05, -0.02, 0.1])  # phi_dot, theta_dot, psi_dot
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    # body rates of given Euler rates (Fossen eq. 2.41 inverted)
    p = rates[0] - st * rates[2]
    q = cf * rates[1] + sf * ct * rates[2]
    r = -sf * rates[1] + cf * ct * rates[2]
    np.testing.assert_allclose(euler_rates(p, q, r, cf, sf, ct, st), rates, rtol=0, atol=1e-15)
    out = euler_rates(0.0, 0.1, 0.0, 1.0, 0.0, math.cos(math.pi / 2), 1.0)
    assert all(math.isfinite(v) for v in out) and abs(out[2]) <= 0.1 / COS_THETA_FLOOR
