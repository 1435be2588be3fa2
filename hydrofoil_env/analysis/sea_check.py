"""Check a generated sea series against its target encounter spectrum (the numbers ``hydrofoil-sea`` reports).

Lives in the analysis layer beside the signal tools it uses (:mod:`hydrofoil_env.analysis.spectral`); the sea layer
imports nothing from analysis (issue 19).
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import G
from ..sea.encounter import band_holding, encounter_frequency, encounter_psd_hz, encounter_spectrum
from ..sea.spectra import WaveSpectrum
from .spectral import band_db_errors, band_phase_deg, cross_spectrum, welch_psd

FINE_BAND_HZ = 0.03
"""Width of the linear bands of the fine PSD check [Hz] (issue 18: what a 30-min record resolves
after band averaging; log bins over the 90 % band are ~0.1-0.2 Hz wide and hide line-spectrum gaps)."""


def linear_band_db_errors(
    f_hz: np.ndarray, psd: np.ndarray, target: np.ndarray, band_hz: tuple[float, float], width_hz: float = FINE_BAND_HZ
) -> tuple[np.ndarray, np.ndarray]:
    """Band-averaged PSD error in dB in consecutive bands of ``width_hz`` from the band's lower edge.

    ``ceil((hi - lo) / width_hz)`` bands [lo + j w, lo + (j + 1) w): the last one may reach past hi by
    less than one width. In each, 10 log10(mean psd / mean target) over the Welch frequencies inside
    it (as :func:`~hydrofoil_env.analysis.spectral.band_db_errors`, linear instead of log bins).

    Returns:
        centres_hz (B,) and error_db (B,) for the bands that hold a frequency and a positive target.
    """
    lo, hi = band_hz
    if not (width_hz > 0.0 and hi > lo):
        raise ValueError(f"width_hz must be > 0 and the band non-empty, got {width_hz!r} and {band_hz!r}")
    count = int(math.ceil((hi - lo) / width_hz - 1e-9))
    centres, errs = [], []
    for j in range(count):
        a, b = lo + j * width_hz, lo + (j + 1) * width_hz
        sel = (f_hz >= a) & (f_hz < b)
        t = float(np.mean(target[sel])) if np.any(sel) else 0.0
        if t <= 0.0:
            continue
        centres.append(0.5 * (a + b))
        errs.append(10.0 * math.log10(max(float(np.mean(psd[sel])), 1e-300) / t))
    return np.asarray(centres), np.asarray(errs)


def line_band_db_errors(
    omega: np.ndarray,
    amp: np.ndarray,
    spectrum: WaveSpectrum,
    *,
    speed: float,
    heading: float,
    band_hz: tuple[float, float],
    width_hz: float = FINE_BAND_HZ,
) -> np.ndarray:
    """DB error of a component sea's exact line energies in consecutive ``width_hz`` bands over ``band_hz``.

    The energy a_i^2 / 2 of the components whose encounter frequency |omega_e| / (2 pi) falls in
    each band [lo + j w, lo + (j + 1) w) against the target encounter spectrum's energy there: what a
    long record's band-averaged PSD converges to, without Welch smoothing or scatter. A band with no
    component gives about -3000 dB.

    Args:
        omega: (N,) component frequencies [rad/s] (long-crested: all at ``heading``).
        amp: (N,) amplitudes [m].
        spectrum: Target earth-frame spectrum.
        speed: Speed of the observation point [m/s].
        heading: Wave heading [rad] (0 = head sea).
        band_hz: (lo, hi) [Hz].
        width_hz: Band width [Hz].
    """
    lo, hi = band_hz
    if not (width_hz > 0.0 and hi > lo):
        raise ValueError(f"width_hz must be > 0 and the band non-empty, got {width_hz!r} and {band_hz!r}")
    f_e = np.abs(encounter_frequency(np.asarray(omega, dtype=float), speed, heading)) / (2.0 * math.pi)
    count = int(math.ceil((hi - lo) / width_hz - 1e-9))
    edges = lo + width_hz * np.arange(count + 1)
    target = encounter_spectrum(spectrum, 2.0 * math.pi * edges, speed, heading) * np.diff(2.0 * math.pi * edges)
    got = np.histogram(f_e, edges, weights=0.5 * np.asarray(amp, dtype=float) ** 2)[0]
    return 10.0 * np.log10(np.maximum(got, 1e-300) / target)


def random_sea_check(
    series: dict[str, np.ndarray],
    spectrum: WaveSpectrum,
    *,
    speed: float,
    heading: float,
    dt: float,
    segment_s: float | None = None,
    n_bins: int = 12,
) -> dict:
    """Variance, PSD and phase checks of an elevation/orbital-velocity series against the target.

    Args:
        series: ``{"elevation", "u", "w"}`` arrays seen by the moving point [m, m/s].
        spectrum: Target earth-frame spectrum.
        speed: Point speed [m/s].
        heading: Wave heading [rad] (0 = head sea).
        dt: Sample step [s].
        segment_s: Welch segment length [s] (default: record / 8, at most 2^16 samples).
        n_bins: Log bins over the 90 % band for the dB and phase comparisons.

    Returns:
        A dict with m0_target_m2, m0_realised_m2, variance_error_pct, psd_max_error_db (log bins),
        psd_max_error_db_fine (consecutive :data:`FINE_BAND_HZ` bands over the 90 % band), band_hz,
        the per-bin and per-band errors and the w-vs-elevation and u-vs-w cross-spectral phases [deg].
    """
    zeta = np.asarray(series["elevation"], dtype=float)
    f, p = welch_psd(zeta, dt, segment_s=segment_s)
    target = encounter_psd_hz(spectrum, f, speed, heading)
    m0_target = float(np.sum(target) * (f[1] - f[0]))
    band = band_holding(f, target, 0.9)
    # log bins need a positive lower edge: start at the first resolved Welch frequency
    band = (max(band[0], float(f[1])), band[1])
    m0_real = float(np.var(zeta))
    out: dict = {
        "m0_target_m2": spectrum.m0_closed_form,
        "m0_encounter_grid_m2": m0_target,
        "m0_realised_m2": m0_real,
        "variance_error_pct": 100.0 * (m0_real / spectrum.m0_closed_form - 1.0) if spectrum.hs > 0 else 0.0,
        "band_hz": [band[0], band[1]],
    }
    if spectrum.hs == 0.0:
        out["band_hz"] = [0.0, 0.0]
        out.update(psd_max_error_db=0.0, psd_bin_errors_db=[], psd_max_error_db_fine=0.0, psd_fine_errors_db=[],
                   fine_band_hz=FINE_BAND_HZ, w_vs_elevation_phase_deg=[], u_vs_w_phase_deg=[])
        return out
    centres, err = band_db_errors(f, p, target, band, n_bins)
    out["psd_max_error_db"] = float(np.max(np.abs(err)))
    out["psd_bins_hz"] = centres.tolist()
    out["psd_bin_errors_db"] = err.tolist()
    fine_c, fine_err = linear_band_db_errors(f, p, target, band)
    out["fine_band_hz"] = FINE_BAND_HZ
    out["psd_max_error_db_fine"] = float(np.max(np.abs(fine_err))) if fine_err.size else math.nan
    out["psd_fine_bands_hz"] = fine_c.tolist()
    out["psd_fine_errors_db"] = fine_err.tolist()
    fw, pzw = cross_spectrum(zeta, series["w"], dt, segment_s=segment_s)
    _, ph_w = band_phase_deg(fw, pzw, band, n_bins)
    fu, pwu = cross_spectrum(series["w"], series["u"], dt, segment_s=segment_s)
    _, ph_u = band_phase_deg(fu, pwu, band, n_bins)
    out["w_vs_elevation_phase_deg"] = ph_w.tolist()
    out["u_vs_w_phase_deg"] = ph_u.tolist()
    out["welch"] = {"f_hz": f, "psd": p, "target": target}
    return out


def expected_w_phase_deg(spectrum: WaveSpectrum, speed: float, heading: float) -> float:
    """Expected phase of w relative to elevation at the energetic encounter frequencies [deg].

    +90 where components are met with their time sense kept, -90 on the overtaking branch
    (following seas faster than the dominant waves: omega > g / (U |cos psi|) at the peak).
    """
    c = speed * math.cos(heading)
    if c < 0.0 and spectrum.omega_peak > G / (-c):
        return -90.0
    return 90.0
