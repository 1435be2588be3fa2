"""Ride-quality and response statistics of time series: RMS, significant amplitude, peaks, MSI.

Signal tools only (nothing here imports the simulator). Series are sampled at ``dt`` [s]; all
values in SI unless a name says otherwise (``_hz``, ``_pct``, ``_g``). Frequencies are those of the
series itself, so a series recorded on a moving craft gives encounter frequencies.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import ndtr

from ..constants import G
from .spectral import rms, welch_psd

__all__ = [
    "ResponseStats",
    "mean_frequency_hz",
    "msi_pct",
    "peak_frequency_hz",
    "response_stats",
    "rms",
    "significant_amplitude",
]


def significant_amplitude(x: np.ndarray) -> float:
    """Significant single amplitude 2 sigma [unit of x].

    The mean of the highest third of the amplitudes of a narrow-band Gaussian process.
    """
    return 2.0 * rms(x)


def peak_frequency_hz(x: np.ndarray, dt: float, *, segment_s: float | None = 60.0,
                      band_hz: tuple[float, float] = (0.02, 5.0)) -> float:
    """Frequency of the largest Welch PSD value inside ``band_hz`` [Hz].

    Args:
        x: (T,) series.
        dt: Sample spacing [s].
        segment_s: Welch segment length [s] (frequency resolution 1/segment_s); ``None`` = T/8.
        band_hz: Search band [Hz] (excludes the mean/drift bin).

    Returns:
        Peak frequency [Hz] (NaN for a constant series).
    """
    seg = None if segment_s is None else min(segment_s, 0.5 * np.size(x) * dt)
    f, p = welch_psd(x, dt, segment_s=seg)
    sel = (f >= band_hz[0]) & (f <= band_hz[1])
    if not sel.any() or not np.any(p[sel] > 0.0):
        return math.nan
    return float(f[sel][np.argmax(p[sel])])


def mean_frequency_hz(x: np.ndarray, dt: float, *, segment_s: float | None = 60.0,
                      band_hz: tuple[float, float] = (0.02, 5.0)) -> float:
    """Spectral centroid m1 / m0 of the Welch PSD inside ``band_hz`` [Hz] (NaN for a constant series)."""
    seg = None if segment_s is None else min(segment_s, 0.5 * np.size(x) * dt)
    f, p = welch_psd(x, dt, segment_s=seg)
    sel = (f >= band_hz[0]) & (f <= band_hz[1])
    m0 = float(p[sel].sum())
    if m0 <= 0.0:
        return math.nan
    return float((f[sel] * p[sel]).sum() / m0)


def msi_pct(accel_rms: float, f_hz: float, *, hours: float = 2.0) -> float:
    """Motion-sickness incidence (O'Hanlon & McCauley 1974; physics.md section 4) [%].

    ``MSI = 100 Phi((log10(a_bar / g) - mu) / 0.4)``, ``mu = -0.819 + 2.32 (log10 omega_e)^2``,
    with the mean absolute vertical acceleration ``a_bar = 0.798 sigma_a`` (Gaussian) and omega_e
    the dominant encounter frequency [rad/s]. The formula is the 2-hour incidence; ``hours`` other
    than 2 scales it with the usual sqrt(t / 2) exposure rule (an approximation).

    Args:
        accel_rms: RMS vertical acceleration sigma_a [m/s^2].
        f_hz: Dominant frequency [Hz].
        hours: Exposure [h].

    Returns:
        MSI [%] (0 for no motion or a non-positive frequency).
    """
    if not (accel_rms > 0.0 and f_hz > 0.0 and math.isfinite(accel_rms) and math.isfinite(f_hz)):
        return 0.0
    a_bar = 0.798 * accel_rms
    mu = -0.819 + 2.32 * math.log10(2.0 * math.pi * f_hz) ** 2
    msi = 100.0 * float(ndtr((math.log10(a_bar / G) - mu) / 0.4))
    if hours != 2.0:
        msi = min(100.0, msi * math.sqrt(max(hours, 0.0) / 2.0))
    return msi


class ResponseStats(dict):
    """Plain dict of statistics (JSON-able) returned by :func:`response_stats`."""


def response_stats(x: np.ndarray, dt: float, *, segment_s: float | None = 60.0) -> ResponseStats:
    """RMS, significant amplitude (2 sigma), max |x - mean|, Welch peak and mean frequency of a series.

    Args:
        x: (T,) series.
        dt: Sample spacing [s].
        segment_s: Welch segment length [s].

    Returns:
        dict with ``rms``, ``sig``, ``max``, ``peak_hz``, ``mean_hz``.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 16:
        raise ValueError(f"x must be a 1-D series of at least 16 samples, got shape {x.shape}")
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be > 0 s, got {dt!r}")
    r = rms(x)
    out = ResponseStats(rms=r, sig=2.0 * r, max=float(np.abs(x - x.mean()).max()))
    out["peak_hz"] = peak_frequency_hz(x, dt, segment_s=segment_s) if r > 0 else math.nan
    out["mean_hz"] = mean_frequency_hz(x, dt, segment_s=segment_s) if r > 0 else math.nan
    return out
