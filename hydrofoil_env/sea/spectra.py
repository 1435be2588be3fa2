"""Wave spectra: Neumann (paper eq 11), Pierson-Moskowitz, ITTC/Bretschneider, JONSWAP.

Convention (physics.md 3.1): every ``density`` here is the one-sided *variance* spectrum
S(omega) [m^2 s/rad], so that m0 = integral S d(omega) = Hs^2 / 16 and a component of width
d(omega) has amplitude a = sqrt(2 S d(omega)).

The paper's eq 11 gives the Pierson-Neumann-James *amplitude-squared* spectrum
[H(omega)]^2 = C1 omega^-6 exp(-2 (g / (U_w omega))^2), C1 = 51.6 ft^2/s^5, whose integral is
E = 2 m0 (H1/3 = 2.832 sqrt(E) in PNJ, = 4.004 sqrt(m0) by Rayleigh). We therefore use
S = [H]^2 / 2. Treating [H]^2 as a variance spectrum would overstate Hs by sqrt(2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import FOOT, G
from ..validation import check_choice, check_positive, check_range

NEUMANN_C1 = 51.6 * FOOT**2
"""Paper eq 11 constant C1 = 51.6 ft^2/s^5 in SI [m^2/s^5] (amplitude-squared convention)."""
PM_ALPHA = 0.0081
"""Phillips constant of the Pierson-Moskowitz spectrum [-]."""
PM_BETA = 0.74
"""Pierson-Moskowitz shape constant (wind at 19.5 m) [-]."""

SPECTRA = ("neumann", "pierson_moskowitz", "ittc", "jonswap")
"""Names accepted by :func:`make_spectrum` (``pm`` and ``bretschneider`` are aliases)."""
_ALIASES = {"pm": "pierson_moskowitz", "bretschneider": "ittc", "ittc_bretschneider": "ittc"}

# Neumann closed forms (physics.md 3.2): m0 = (3 sqrt(pi) / 16) C1 (U^2 / (2 g^2))^(5/2).
_NEUMANN_M0_PER_U5 = (3.0 * math.sqrt(math.pi) / 16.0) * NEUMANN_C1 * (1.0 / (2.0 * G**2)) ** 2.5

NEUMANN_WIND_MAX = ((30.0 / 4.0) ** 2 / _NEUMANN_M0_PER_U5) ** 0.2
"""Largest Neumann wind speed accepted [m/s]: its sea has Hs = 30 m (about 55 kn)."""


def neumann_m0(wind_speed: float) -> float:
    """Closed-form zeroth moment of the Neumann variance spectrum [m^2] for wind speed [m/s]."""
    return _NEUMANN_M0_PER_U5 * wind_speed**5


def neumann_wind_for_hs(hs: float) -> float:
    """Neumann wind speed [m/s] whose sea has significant wave height ``hs`` = 4 sqrt(m0) [m]."""
    return ((hs / 4.0) ** 2 / _NEUMANN_M0_PER_U5) ** 0.2


def neumann_peak_omega(wind_speed: float) -> float:
    """Peak frequency of the Neumann spectrum, sqrt(2/3) g / U [rad/s]."""
    return math.sqrt(2.0 / 3.0) * G / wind_speed


def pm_wind_for_hs(hs: float) -> float:
    """Pierson-Moskowitz wind speed at 19.5 m [m/s] for ``hs`` [m]: Hs = 2 sqrt(alpha/beta) U^2 / g."""
    return math.sqrt(hs * G / (2.0 * math.sqrt(PM_ALPHA / PM_BETA)))


def pm_peak_omega_for_hs(hs: float) -> float:
    """Peak frequency of the fully developed Pierson-Moskowitz sea of height ``hs`` [rad/s]."""
    return (0.8 * PM_BETA) ** 0.25 * G / pm_wind_for_hs(hs)


@dataclass(frozen=True, slots=True, kw_only=True)
class WaveSpectrum:
    """A one-sided variance wave spectrum S(omega).

    Attributes:
        kind: One of ``SPECTRA``.
        hs: Significant wave height 4 sqrt(m0) [m] (0 means a calm sea).
        tp: Modal (peak) period [s].
        gamma: JONSWAP peak enhancement [-] (used only by ``jonswap``).
        wind_speed: Defining wind speed [m/s] for ``neumann`` (Neumann's wind) and
            ``pierson_moskowitz`` (wind at 19.5 m); NaN for the two-parameter spectra.
    """

    kind: str
    hs: float
    tp: float
    gamma: float = 3.3
    wind_speed: float = math.nan

    def __post_init__(self) -> None:
        check_choice("spectrum", self.kind, SPECTRA)
        check_range("hs", self.hs, 0.0, 30.0, unit="m")
        check_range("tp", self.tp, 0.1, 40.0, unit="s")
        check_range("gamma", self.gamma, 1.0, 10.0)
        if self.kind == "neumann" and self.hs > 0.0:
            # the Neumann density is defined by its wind: it must exist and agree with hs
            if not math.isfinite(self.wind_speed):
                object.__setattr__(self, "wind_speed", neumann_wind_for_hs(self.hs))
            u = check_range("wind_speed", self.wind_speed, 0.0, 80.0, lo_open=True, unit="m/s")
            hs_wind = 4.0 * math.sqrt(neumann_m0(u))
            if abs(hs_wind - self.hs) > 1e-6 * self.hs:
                raise ValueError(f"hs = {self.hs:g} m disagrees with the Neumann sea of wind_speed = {u:g} m/s "
                                 f"(Hs {hs_wind:g} m); give one of them")

    @property
    def key(self) -> tuple:
        """Hashable identity for caches: (kind, hs, tp, gamma, repr(wind_speed)); NaN winds compare equal."""
        return (self.kind, self.hs, self.tp, self.gamma, repr(self.wind_speed))

    @property
    def omega_peak(self) -> float:
        """Peak frequency 2 pi / tp [rad/s]."""
        return 2.0 * math.pi / self.tp

    @property
    def m0_closed_form(self) -> float:
        """Zeroth moment from the defining formula [m^2] (Neumann: closed form, others: Hs^2/16)."""
        if self.kind == "neumann":
            return neumann_m0(self.wind_speed)
        if self.kind == "jonswap":
            return _jonswap_m0(self.hs, self.omega_peak, self.gamma)
        return self.hs**2 / 16.0

    def density(self, omega: np.ndarray) -> np.ndarray:
        """Variance spectral density S(omega) [m^2 s/rad] at frequencies ``omega`` [rad/s] (>= 0)."""
        w = np.asarray(omega, dtype=float)
        out = np.zeros_like(w)
        if self.hs == 0.0:
            return out
        pos = w > 0.0
        x = w[pos]
        if self.kind == "neumann":
            u = self.wind_speed
            out[pos] = 0.5 * NEUMANN_C1 * x**-6 * np.exp(-2.0 * (G / (u * x)) ** 2)
        else:
            wp = self.omega_peak
            pm = (5.0 / 16.0) * self.hs**2 * wp**4 * x**-5 * np.exp(-1.25 * (wp / x) ** 4)
            if self.kind == "jonswap":
                sigma = np.where(x <= wp, 0.07, 0.09)
                r = np.exp(-((x - wp) ** 2) / (2.0 * sigma**2 * wp**2))
                pm = (1.0 - 0.287 * math.log(self.gamma)) * pm * self.gamma**r
            out[pos] = pm
        return out

    def omega_range(self, energy: float = 0.999) -> tuple[float, float]:
        """Frequency band [rad/s] holding ``energy`` of m0, split equally between the tails."""
        grid = self.omega_grid()
        cum = cumulative_energy(self, grid)
        tail = 0.5 * (1.0 - energy) * cum[-1]
        return float(np.interp(tail, cum, grid)), float(np.interp(cum[-1] - tail, cum, grid))

    def omega_grid(self, n: int = 20001) -> np.ndarray:
        """A dense frequency grid [rad/s] covering this spectrum to far in both tails."""
        wp = self.omega_peak
        return np.linspace(0.0, 12.0 * wp, n)


def cumulative_energy(spectrum: WaveSpectrum, omega: np.ndarray) -> np.ndarray:
    """Cumulative integral of S from 0 to each ``omega`` [m^2] (trapezoid on the given grid)."""
    s = spectrum.density(omega)
    steps = 0.5 * (s[1:] + s[:-1]) * np.diff(omega)
    return np.concatenate(([0.0], np.cumsum(steps)))


def _jonswap_m0(hs: float, omega_peak: float, gamma: float) -> float:
    """m0 of the (approximately normalised) JONSWAP spectrum by quadrature [m^2]."""
    spec = WaveSpectrum(kind="jonswap", hs=hs, tp=2.0 * math.pi / omega_peak, gamma=gamma)
    grid = spec.omega_grid(80001)
    return float(cumulative_energy(spec, grid)[-1])


def make_spectrum(
    spectrum: str = "neumann",
    *,
    hs: float | None = None,
    wind_speed: float | None = None,
    tp: float | None = None,
    gamma: float = 3.3,
) -> WaveSpectrum:
    """Build a spectrum from Hs or from a Neumann wind speed (SI inputs).

    One-parameter spectra (Neumann, Pierson-Moskowitz) take their period from Hs; ``tp`` is an error
    for them. Two-parameter spectra (ITTC, JONSWAP) use ``tp`` if given, else the Neumann peak period
    when a wind speed selects the sea, else the fully developed Pierson-Moskowitz period for Hs.

    Args:
        spectrum: Spectrum name (``SPECTRA`` or an alias).
        hs: Significant wave height [m].
        wind_speed: Neumann wind speed [m/s]; selects the Neumann sea of that wind and its Hs.
        tp: Modal period [s] for the two-parameter spectra.
        gamma: JONSWAP peak enhancement [-].
    """
    kind = _ALIASES.get(spectrum, spectrum)
    check_choice("spectrum", kind, SPECTRA + tuple(_ALIASES))
    if (hs is None) == (wind_speed is None):
        raise ValueError("give exactly one of hs or wind_speed")
    if wind_speed is not None:
        wind_speed = check_range("wind_speed", wind_speed, 0.0, NEUMANN_WIND_MAX, unit="m/s (Neumann Hs <= 30 m)")
        hs = 4.0 * math.sqrt(neumann_m0(wind_speed))
        tp_default = 2.0 * math.pi / neumann_peak_omega(wind_speed) if wind_speed > 0 else 1.0
    else:
        hs = check_range("hs", hs, 0.0, 30.0, unit="m")
        tp_default = 2.0 * math.pi / pm_peak_omega_for_hs(hs) if hs > 0 else 1.0
    if kind in ("neumann", "pierson_moskowitz") and tp is not None:
        raise ValueError(f"tp cannot be set for the one-parameter spectrum {kind!r}; use 'ittc' or 'jonswap'")
    if kind == "neumann":
        u = neumann_wind_for_hs(hs) if wind_speed is None else wind_speed
        period = 2.0 * math.pi / neumann_peak_omega(u) if u > 0 else 1.0
        return WaveSpectrum(kind=kind, hs=hs, tp=period, gamma=gamma, wind_speed=u)
    if kind == "pierson_moskowitz":
        period = 2.0 * math.pi / pm_peak_omega_for_hs(hs) if hs > 0 else 1.0
        return WaveSpectrum(kind=kind, hs=hs, tp=period, gamma=gamma, wind_speed=pm_wind_for_hs(hs))
    period = tp_default if tp is None else check_positive("tp", tp, unit="s")
    return WaveSpectrum(kind=kind, hs=hs, tp=period, gamma=gamma)
