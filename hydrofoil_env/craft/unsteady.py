"""Unsteady circulatory lift of a foil strip: a 2-state rational fit of the Sears function (option ``"sears"``).

The strip's circulation responds to its effective angle of attack alpha_qs (the quasi-steady angle
of :func:`~hydrofoil_env.craft.foils.strip_coefficients`: flow angle from body motion and orbital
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
The non-circulatory (added-mass) forces are in the mass matrix, not here.
"""

from __future__ import annotations

import numpy as np

__all__ = ["DELAY_A", "N_DELAY", "SEARS_A1", "SEARS_A2", "SEARS_B1", "SEARS_B2", "UNSTEADY_LIFT_MODELS",
           "delay_response", "sears_fit_response"]

SEARS_A1 = 0.1527
"""Weight of the slow lag state [-]."""
SEARS_A2 = 0.4595
"""Weight of the fast lag state [-]."""
SEARS_B1 = 0.0094
"""Pole of the slow state in reduced time [1/semichord]."""
SEARS_B2 = 0.2056
"""Pole of the fast state in reduced time [1/semichord]."""

UNSTEADY_LIFT_MODELS = ("quasi_steady", "lag", "sears")
"""Choices of ``HydroParams.unsteady_lift``."""


def sears_fit_response(k: np.ndarray | float) -> np.ndarray:
    """The filter's alpha_f / alpha_qs at reduced frequency k = omega c / (2 U) (time factor exp(i omega t))."""
    p = 1j * np.asarray(k, dtype=float)
    return 1.0 - SEARS_A1 * p / (p + SEARS_B1) - SEARS_A2 * p / (p + SEARS_B2)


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


def delay_response(wt: np.ndarray | float) -> np.ndarray:
    """eps_d / eps of the Pade delay at omega tau = ``wt`` (time factor exp(i omega t))."""
    p = 1j * np.asarray(wt, dtype=float)
    a0, a1, a2, a3 = DELAY_A
    d = p**4 + a3 * p**3 + a2 * p**2 + a1 * p + a0
    return (p**4 - a3 * p**3 + a2 * p**2 - a1 * p + a0) / d
