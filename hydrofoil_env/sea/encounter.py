"""Encounter frequency and the encounter-domain spectrum (paper eqs 13-14, physics.md 3.5).

Heading convention (paper): psi is the wave direction relative to the craft course, 0 = head sea,
180 deg = following sea. MSS/Fossen use beta = pi - psi (beta = 180 deg head sea).

Signed encounter frequency omega_e,s = omega + omega^2 U cos(psi) / g. In following and quartering
seas (cos psi < 0) omega_e,s rises to the fold omega_e,max = g / (4 U |cos psi|) at
omega* = g / (2 U |cos psi|), falls back through zero at omega = g / (U |cos psi|) and is negative
beyond: there the craft overtakes the waves (the overtaking branch), and a component is met at
|omega_e,s| with its time sense reversed, so the vertical orbital velocity *lags* the elevation by
90 deg instead of leading it. Each |omega_e| can have up to three roots omega_i.

The density transform S_e(omega_e) = sum_i S(omega_i) / |d omega_e / d omega|_i (eq 13) has an
integrable singularity at the fold. We therefore compute bin averages from the cumulative energy of
S over the omega-interval of each branch that maps into the bin: no division by zero, no NaN, and
m0 is conserved to the accuracy of the cumulative-energy quadrature.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import G
from .spectra import WaveSpectrum, cumulative_energy


def encounter_frequency(omega: np.ndarray, speed: float, heading: float) -> np.ndarray:
    """Signed encounter frequency omega + omega^2 U cos(psi) / g [rad/s] (paper convention).

    Args:
        omega: Wave frequencies [rad/s].
        speed: Craft speed U [m/s].
        heading: Wave heading psi [rad] relative to course, 0 = head sea.
    """
    w = np.asarray(omega, dtype=float)
    return w + w**2 * speed * math.cos(heading) / G


def _branches(speed: float, heading: float, omega_max: float) -> list[tuple[float, float]]:
    """Monotone omega-intervals [rad/s] of the map omega -> |omega_e| up to ``omega_max``."""
    c = speed * math.cos(heading) / G
    if c >= -1e-12:
        return [(0.0, omega_max)]
    b = -c
    w_fold, w_zero = 1.0 / (2.0 * b), 1.0 / b
    edges = [0.0] + [w for w in (w_fold, w_zero) if w < omega_max] + [omega_max]
    return list(zip(edges[:-1], edges[1:], strict=False))


def encounter_spectrum(
    spectrum: WaveSpectrum,
    omega_e_edges: np.ndarray,
    speed: float,
    heading: float,
    omega: np.ndarray | None = None,
) -> np.ndarray:
    """Bin-averaged encounter spectrum S_e [m^2 s/rad] on bins with edges ``omega_e_edges`` [rad/s].

    The energy of S over every omega that maps (through |omega_e,s|) into a bin, divided by the bin
    width (eq 13 integrated over the bin, all roots summed). ``sum(S_e * diff(edges))`` equals m0
    when the bins cover the encountered band.

    Args:
        spectrum: The wave spectrum in the earth frame.
        omega_e_edges: Increasing bin edges of encounter frequency [rad/s], >= 0.
        speed: Craft speed [m/s].
        heading: Wave heading [rad], 0 = head sea.
        omega: Optional dense omega grid [rad/s] for the cumulative energy (default: spectrum's).
    """
    edges = np.asarray(omega_e_edges, dtype=float)
    if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0) or edges[0] < 0:
        raise ValueError("omega_e_edges must be a 1-D increasing array of >= 2 non-negative values")
    grid = spectrum.omega_grid() if omega is None else np.asarray(omega, dtype=float)
    cum = cumulative_energy(spectrum, grid)
    energy = np.zeros(edges.size - 1)
    for lo, hi in _branches(speed, heading, grid[-1]):
        sub = np.linspace(lo, hi, 4001)
        we = np.abs(encounter_frequency(sub, speed, heading))
        order = np.argsort(we, kind="stable")
        we_sorted, w_sorted = we[order], sub[order]
        # Within one branch |omega_e| is monotone in omega: invert it by interpolation.
        w_at_edges = np.interp(edges, we_sorted, w_sorted)
        c_at_edges = np.interp(w_at_edges, grid, cum)
        energy += np.abs(np.diff(c_at_edges))
    return energy / np.diff(edges)


def encounter_roots(omega_e: float, speed: float, heading: float) -> list[tuple[float, float, int]]:
    """All wave frequencies met at encounter frequency ``omega_e`` >= 0.

    Returns:
        A list of (omega [rad/s], |d omega_e / d omega| [-], sign) with sign = +1 where the
        component is met with its time sense kept (w leads elevation by 90 deg) and -1 on the
        overtaking branch (w lags by 90 deg). Roots at the fold have a Jacobian near 0.
    """
    c = speed * math.cos(heading) / G
    we = float(omega_e)
    if abs(c) < 1e-12:
        return [(we, 1.0, 1)]
    roots: list[tuple[float, int]] = []
    for target, sign in ((we, 1), (-we, -1)):
        disc = 1.0 + 4.0 * c * target
        if disc < 0.0:
            continue
        sq = math.sqrt(disc)
        for w in ((-1.0 + sq) / (2.0 * c), (-1.0 - sq) / (2.0 * c)):
            if w > 0.0 and (sign == 1 or we > 0.0):
                roots.append((w, sign))
    out = []
    seen: set[float] = set()
    for w, sign in roots:
        key = round(w, 12)
        if key not in seen:
            seen.add(key)
            out.append((w, abs(1.0 + 2.0 * c * w), sign))
    return out


def band_holding(
    omega_e_centres: np.ndarray, density: np.ndarray, fraction: float = 0.9
) -> tuple[float, float]:
    """Frequency band [same unit as the centres] holding ``fraction`` of the energy, equal tails."""
    d = np.diff(omega_e_centres)
    widths = np.concatenate((d[:1], 0.5 * (d[1:] + d[:-1]), d[-1:]))
    cum = np.cumsum(density * widths)
    tail = 0.5 * (1.0 - fraction) * cum[-1]
    lo = float(np.interp(tail, cum, omega_e_centres))
    hi = float(np.interp(cum[-1] - tail, cum, omega_e_centres))
    return lo, hi


def encounter_psd_hz(spectrum: WaveSpectrum, f_hz: np.ndarray, speed: float, heading: float) -> np.ndarray:
    """Encounter elevation PSD per Hz, 2 pi S_e(2 pi f) [m^2/Hz], at increasing frequencies ``f_hz`` [Hz].

    Each value is the bin average over a bin centred on the frequency (midpoint edges), so the
    result is finite at the following-sea fold and comparable with a Welch estimate.
    """
    f = np.asarray(f_hz, dtype=float)
    if f.size < 2:
        raise ValueError("f_hz needs at least two frequencies")
    mid = 0.5 * (f[1:] + f[:-1])
    edges = np.concatenate(([max(0.0, f[0] - (mid[0] - f[0]))], mid, [f[-1] + (f[-1] - mid[-1])]))
    return 2.0 * math.pi * encounter_spectrum(spectrum, 2.0 * math.pi * edges, speed, heading)
