"""Spectral analysis of time series (Welch, cross-spectra) and checks against target spectra.

Signal tools only: nothing here imports the simulator. Time series are sampled at ``dt`` [s];
scipy works in Hz (``fs = 1 / dt``), so one-sided PSDs come out per Hz. Target spectra in this
package are per rad/s; the conversion is P(f) [unit^2/Hz] = 2 pi S(omega = 2 pi f).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal


def _segment_samples(n: int, dt: float, segment_s: float | None) -> int:
    """Welch segment length [samples]: ``segment_s`` or 1/8 of the record, within [16, min(n, 2^16)]."""
    nper = n // 8 if segment_s is None else int(round(segment_s / dt))
    return int(max(16, min(nper, n, 1 << 16)))


def welch_psd(x: np.ndarray, dt: float, *, segment_s: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Welch PSD.

    Args:
        x: (T,) series.
        dt: Sample spacing [s].
        segment_s: Segment length [s] (default: 1/8 of the record, at most 2^16 samples).

    Returns:
        f_hz (F,) [Hz] and psd (F,) [unit^2/Hz] (Hann window, 50 % overlap, linear detrend).
    """
    x = np.asarray(x, dtype=float)
    nper = _segment_samples(x.size, dt, segment_s)
    f, p = signal.welch(x, fs=1.0 / dt, window="hann", nperseg=nper, detrend="linear")
    return f, p


def cross_spectrum(x: np.ndarray, y: np.ndarray, dt: float, *, segment_s: float | None = None):
    """Welch cross-spectral density P_xy(f) [unit_x unit_y / Hz] (complex; phase = arg P_xy).

    ``angle(P_xy) > 0`` means y leads x (scipy convention: P_xy = conj(X) Y).
    """
    x = np.asarray(x, dtype=float)
    nper = _segment_samples(x.size, dt, segment_s)
    return signal.csd(x, y, fs=1.0 / dt, window="hann", nperseg=nper, detrend="linear")


def log_bins(lo: float, hi: float, n_bins: int) -> np.ndarray:
    """``n_bins + 1`` log-spaced bin edges spanning [lo, hi]."""
    return np.geomspace(lo, hi, n_bins + 1)


def band_db_errors(
    f_hz: np.ndarray, psd: np.ndarray, target: np.ndarray, band_hz: tuple[float, float], n_bins: int = 12
) -> tuple[np.ndarray, np.ndarray]:
    """Bin-averaged PSD error in dB over a band.

    The band is split into ``n_bins`` log-spaced bins; in each, the mean of the estimate and of the
    target over the Welch frequencies inside it are compared: 10 log10(mean psd / mean target).
    Averaging over a bin is what a spectrum analyser's bandwidth does and keeps the statistical
    scatter of single Welch bins out of the comparison.

    Args:
        f_hz: (F,) Welch frequencies [Hz].
        psd: (F,) estimate [unit^2/Hz].
        target: (F,) target at the same frequencies [unit^2/Hz].
        band_hz: (lo, hi) [Hz].
        n_bins: Number of bins.

    Returns:
        centres_hz (B,) and error_db (B,) for the bins that hold at least one frequency.
    """
    edges = log_bins(band_hz[0], band_hz[1], n_bins)
    centres, errs = [], []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        sel = (f_hz >= lo) & (f_hz < hi)
        if not np.any(sel):
            continue
        t = float(np.mean(target[sel]))
        e = float(np.mean(psd[sel]))
        if t <= 0.0:
            continue
        centres.append(math.sqrt(lo * hi))
        errs.append(10.0 * math.log10(max(e, 1e-300) / t))
    return np.asarray(centres), np.asarray(errs)


def band_phase_deg(
    f_hz: np.ndarray, pxy: np.ndarray, band_hz: tuple[float, float], n_bins: int = 12
) -> tuple[np.ndarray, np.ndarray]:
    """Phase [deg] of the bin-summed cross-spectrum in log-spaced bins over a band (y relative to x)."""
    edges = log_bins(band_hz[0], band_hz[1], n_bins)
    centres, phases = [], []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        sel = (f_hz >= lo) & (f_hz < hi)
        if not np.any(sel):
            continue
        centres.append(math.sqrt(lo * hi))
        phases.append(math.degrees(np.angle(np.sum(pxy[sel]))))
    return np.asarray(centres), np.asarray(phases)


def rms(x: np.ndarray) -> float:
    """Root mean square about the mean."""
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))
