"""Unsteady foil hydrodynamics: Sears and Theodorsen lift filters, the downwash delay, the wave inertia force.

Option ``"sears"``: a 2-state rational fit of the Sears function on the whole angle of attack;
``"theodorsen_sears"``: the Sears fit on the orbital gust, a Theodorsen fit on the motion.

The strip's circulation responds to its effective angle of attack alpha_qs (the quasi-steady angle
of :func:`~hydrofoil_env.craft.foils.strip_coefficients_at`: flow angle from body motion and orbital
velocity, incidence, flap, downwash) through, in reduced time s = 2 U t / c (U = the strip's speed
through the water, c = chord; s counts semichords travelled),

    alpha_f(p) / alpha_qs(p) = 1 - A1 p / (p + B1) - A2 p / (p + B2)    (p = d/ds; steady gain 1),

realised with two lagged angles per strip, ``dz_j/dt = (2 U / c) B_j (alpha_qs - z_j)`` and
``alpha_f = alpha_qs + A1 (z1 - alpha_qs) + A2 (z2 - alpha_qs)`` (so alpha_f = alpha_qs exactly when
the states sit at alpha_qs: trim and every steady state are those of the quasi-steady model). The
nonlinear strip model (depth and Froude factors, ventilation blend, emergence ramp, cl_max cap) is
then evaluated at alpha_f (:func:`~hydrofoil_env.craft.foils.strip_coefficients_at`): the filter acts
on the linear circulation, the limits on the instantaneous lift, so a ventilated or emerging strip
still loses its lift at once.

The coefficients are a minimax fit (magnitude in dB and phase / 5 deg) of the Sears function
referred to the quarter-chord point, S(k) exp(-i k / 2), where the model samples the sea (the gust
at the quarter chord leads the mid-chord gust of Sears' reference by k/2), over the reduced
frequency k = omega c / (2 U) = 0.015-1.1: within 0.87 dB and 3.0 deg for k = 0.02-1
(``tests/craft/test_unsteady_lift.py`` checks the flying kernel against the exact function). The
high-frequency gain is 1 - A1 - A2 = 0.39 (Sears -> 0 as k -> inf: beyond k = 1 the fit overstates it).

Estimate and limits: the one filter is applied to every change of alpha_qs, the orbital gust as
well as heave, pitch, flap and downwash changes. For a travelling gust that is Sears' result; for
rigid motion the circulatory lift follows Theodorsen's C(k) instead, which is close to Sears at low k
(k = 0.1: |C| = 0.85, |S| = 0.84, the fit 0.79) but levels off at 0.5 where Sears keeps falling
(k = 1: |C| = 0.55, |S| = 0.39, the fit 0.42), so motion at high k is under-lifted by up to ~2.4 dB.
The non-circulatory (added-mass) forces of the craft's own motion are in the mass matrix, not here.

Option ``"theodorsen_sears"`` removes that limitation: each strip's quasi-steady angle is split into
its gust part alpha_g (the change of the flow angle atan2(vz, |vx|) made by the orbital velocity) and
its motion part alpha_m (everything else: the flow angle of the body's own velocity, incidence, flap,
downwash). alpha_g goes through the Sears fit above, alpha_m through R. T. Jones' (1940) 2-state
approximation of Theodorsen's function, C(p) = 1 - 0.165 p / (p + 0.0455) - 0.335 p / (p + 0.3)
(within 0.2 dB and 1.4 deg of the exact C(k) for k = 0.02-1, ``tests/craft/test_unsteady_lift.py``),
and alpha_f = alpha_m,f + alpha_g,f: 4 states per strip. The motion input is the quarter-chord flow
angle (Theodorsen's 3/4-chord pitch-rate term q c / (2 U) and the flap's own lift distribution are
left out: the strip model has one lift slope and one flap effectiveness).

Wave inertia (``HydroParams.wave_inertia``): the added mass m_a = rho pi c^2 / 4 per unit span of a
strip (the one in the mass matrix) in the orbital flow's acceleration normal to the strip, seen along
the strip's path: Z_k = m_a,k dw_n/dt (body z, w_n = the body-z orbital velocity at the quarter-chord
point), the wave part of the relative-motion added-mass force -d/dt[m_a (w_body - w_n)] whose body
part is already in the mass matrix. dw_n/dt = R^T a + (w_n's change from the body's rotation), with a
the rate of the NED orbital velocity along the point's path, sampled by a forward difference
(:func:`~hydrofoil_env.craft.sampling.sample_strip_rates`: the sea at t + ``WAVE_INERTIA_DELTA`` with
the point displaced along its velocity by the same time, less the sample at t), so it needs no
state, holds at any step and every sea (components, shaped-noise table, ramp-in) gives it the way it
gives the velocity; its response is (exp(i omega delta) - 1) / delta (``wave_inertia_response``): the
rate 1 ms late, 0.47 deg of phase at 1.3 Hz, magnitude exact to 0.0003 dB.
It scales with the strip's emergence ramp (nothing on a strip out of the water). Cost: the strip rows
are sampled twice instead of once.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["DELAY_A", "N_DELAY", "SEARS_A1", "SEARS_A2", "SEARS_B1", "SEARS_B2", "THEO_A1", "THEO_A2",
           "THEO_B1", "THEO_B2", "UNSTEADY_LIFT_MODELS", "WAVE_INERTIA_DELTA", "delay_response", "delayed_downwash",
           "sears_fit_response", "theodorsen_fit_response", "wave_inertia_response"]

SEARS_A1 = 0.1527
"""Weight of the slow lag state [-]."""
SEARS_A2 = 0.4595
"""Weight of the fast lag state [-]."""
SEARS_B1 = 0.0094
"""Pole of the slow state in reduced time [1/semichord]."""
SEARS_B2 = 0.2056
"""Pole of the fast state in reduced time [1/semichord]."""

THEO_A1 = 0.165
"""Weight of the slow state of R. T. Jones' Theodorsen approximation [-]."""
THEO_A2 = 0.335
"""Weight of the fast state of R. T. Jones' Theodorsen approximation [-]."""
THEO_B1 = 0.0455
"""Pole of the slow state in reduced time [1/semichord]."""
THEO_B2 = 0.3
"""Pole of the fast state in reduced time [1/semichord]."""

UNSTEADY_LIFT_MODELS = ("quasi_steady", "lag", "sears", "theodorsen_sears")
"""Choices of ``HydroParams.unsteady_lift``."""

WAVE_INERTIA_DELTA = 0.002
"""Step of the forward difference of the orbital velocity along a strip's path [s]."""


def sears_fit_response(k: np.ndarray | float) -> np.ndarray:
    """The filter's alpha_f / alpha_qs at reduced frequency k = omega c / (2 U) (time factor exp(i omega t))."""
    p = 1j * np.asarray(k, dtype=float)
    return 1.0 - SEARS_A1 * p / (p + SEARS_B1) - SEARS_A2 * p / (p + SEARS_B2)


def theodorsen_fit_response(k: np.ndarray | float) -> np.ndarray:
    """R. T. Jones' approximation of Theodorsen's C(k) at reduced frequency k (time factor exp(i omega t))."""
    p = 1j * np.asarray(k, dtype=float)
    return 1.0 - THEO_A1 * p / (p + THEO_B1) - THEO_A2 * p / (p + THEO_B2)


def wave_inertia_response(omega: np.ndarray | float) -> np.ndarray:
    """The forward difference's (dw_n/dt estimate) / w_n at omega [rad/s]; exact: i omega."""
    w = np.asarray(omega, dtype=float)
    return (np.exp(1j * w * WAVE_INERTIA_DELTA) - 1.0) / WAVE_INERTIA_DELTA


N_DELAY = 4
"""States of the downwash transport delay (``HydroParams.downwash_delay``), per craft."""
DELAY_A = (1680.0, 840.0, 180.0, 20.0)
"""Monic denominator a0..a3 of the (4, 4) Pade approximant of exp(-p) (p = s tau): D(p) = p^4 + 20 p^3 +
180 p^2 + 840 p + 1680, numerator D(-p).

Downwash transport delay: the rear strips see the front foils' downwash angle eps from tau = l / U
earlier (l = x-distance of the front and rear strip rows, U = surge speed, floored at 1 m/s), as
eps_d = D(-p) / D(p) eps, realised in controllable canonical form in sigma = t / tau:
``xi_1' = xi_2, xi_2' = xi_3, xi_3' = xi_4, xi_4' = eps - a0 xi_1 - a1 xi_2 - a2 xi_3 - a3 xi_4`` and
``eps_d = eps - 2 (a1 xi_2 + a3 xi_4)`` (D(-p) - D(p) = -2 (a1 p + a3 p^3)); at rest xi = (eps / a0, 0, 0, 0)
and eps_d = eps. All-pass (0 dB); phase within 0.8 deg of -omega tau up to omega tau = 4.4 (1 Hz at
40 kn on REF-70, tau = 0.70 s) and 5 deg up to omega tau = 5.6 (1.26 Hz)."""


@njit(inline="always")
def delayed_downwash(x, xdot, i0, eps, uu, length):
    """The downwash the rear strips see, eps from tau = length / U earlier (Pade (4, 4), ``DELAY_A``).

    Writes the derivatives of the 4 delay states x[i0:i0 + 4] into ``xdot``.
    """
    tau = length / (uu if uu > 1.0 else 1.0)
    it = 1.0 / tau
    x1, x2, x3, x4 = x[i0], x[i0 + 1], x[i0 + 2], x[i0 + 3]
    xdot[i0] = x2 * it
    xdot[i0 + 1] = x3 * it
    xdot[i0 + 2] = x4 * it
    xdot[i0 + 3] = (eps - DELAY_A[0] * x1 - DELAY_A[1] * x2 - DELAY_A[2] * x3 - DELAY_A[3] * x4) * it
    return eps - 2.0 * (DELAY_A[1] * x2 + DELAY_A[3] * x4)


def delay_response(wt: np.ndarray | float) -> np.ndarray:
    """eps_d / eps of the Pade delay at omega tau = ``wt`` (time factor exp(i omega t))."""
    p = 1j * np.asarray(wt, dtype=float)
    a0, a1, a2, a3 = DELAY_A
    d = p**4 + a3 * p**3 + a2 * p**2 + a1 * p + a0
    return (p**4 - a3 * p**3 + a2 * p**2 - a1 * p + a0) / d
