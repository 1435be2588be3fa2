"""Spectral sea, encounter-frequency bins (issue 18): moments, 0.03 Hz band energies, the following-sea fold,
determinism and input checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydrofoil_env.analysis.sea_check import line_band_db_errors, linear_band_db_errors, random_sea_check
from hydrofoil_env.analysis.spectral import welch_psd
from hydrofoil_env.constants import DEG, KNOT, G
from hydrofoil_env.sea import SpectralSea, make_spectrum, resolve_spectrum
from hydrofoil_env.sea.encounter import band_holding, encounter_frequency, encounter_psd_hz, encounter_spectrum
from hydrofoil_env.sea.factory import make_sea
from hydrofoil_env.sea.spectral import encounter_bins

U40 = 40.0 * KNOT  # [m/s]
WIDTH = 0.03  # [Hz]


@pytest.fixture(scope="module")
def upper4():
    return resolve_spectrum("neumann", sea_state="upper-4")


def _target_moments(spectrum, speed, heading, band_e):
    """m0 and m4 of the encounter spectrum over band_e [rad/s], from encounter.py's bin averages (independent)."""
    edges = np.linspace(band_e[0], band_e[1], 20001)
    energy = encounter_spectrum(spectrum, edges, speed, heading) * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    return float(np.sum(energy)), float(np.sum(mid**4 * energy))


def _line_band_db(sea, spectrum, speed, heading, band_hz):
    """dB error of the exact line energies in consecutive 0.03 Hz bands over band_hz against the target's."""
    return line_band_db_errors(sea.omega[0], sea.amp[0], spectrum, speed=speed, heading=heading, band_hz=band_hz)


def _m4(sea, speed, heading, band_e):
    w_e = np.abs(encounter_frequency(sea.omega[0], speed, heading))
    inside = (w_e >= band_e[0]) & (w_e <= band_e[1])
    return float(np.sum(w_e[inside] ** 4 * 0.5 * sea.amp[0, inside] ** 2))


# ---------------------------------------------------------------- moments


@pytest.mark.parametrize("heading_deg", [0.0, 45.0, 90.0, 135.0, 180.0])
def test_variance_and_m4_match_the_target(upper4, heading_deg):
    h = heading_deg * DEG
    bins = encounter_bins(upper4, speed=U40, heading=h, n_components=200)
    m0_t, m4_t = _target_moments(upper4, U40, h, bins.band_e)
    assert m0_t == pytest.approx(0.999 * upper4.m0_closed_form, rel=2e-3)  # the band holds 99.9 % of m0
    assert bins.m0_band == pytest.approx(m0_t, rel=2e-3)
    assert bins.m4_band == pytest.approx(m4_t, rel=1e-2)
    assert float(np.sum(bins.energy)) == pytest.approx(m0_t, rel=3e-3)  # every bin's energy, exactly
    for seed in range(1, 6):
        sea = SpectralSea(upper4, heading=h, speed=U40, rng=np.random.default_rng(seed))
        assert sea.m0_realised[0] == pytest.approx(upper4.m0_closed_form, rel=5e-3)
        assert _m4(sea, U40, h, bins.band_e) == pytest.approx(m4_t, rel=0.05)


def test_earlier_bins_miss_m4_and_leave_empty_bands(upper4):
    """Why the default changed: equal-energy bins put few components in the omega_e^4-weighted tail."""
    bins = encounter_bins(upper4, speed=U40, heading=0.0, n_components=200)
    m4_err = []
    for seed in range(1, 6):
        sea = SpectralSea(upper4, heading=0.0, speed=U40, rng=np.random.default_rng(seed), binning="equal_energy")
        m4_err.append(abs(_m4(sea, U40, 0.0, bins.band_e) / bins.m4_band - 1.0))
        band = tuple(x / (2.0 * math.pi) for x in bins.band90_e)
        assert np.min(_line_band_db(sea, upper4, U40, 0.0, band)) < -100.0  # a 0.03 Hz band with no line
    assert max(m4_err) > 0.05


# ---------------------------------------------------------------- band energies at 0.03 Hz


@pytest.mark.parametrize("heading_deg", [0.0, 180.0])
def test_line_energies_in_every_003_hz_band(upper4, heading_deg):
    """Exact line energies per 0.03 Hz band over the 90 % band (no Welch smoothing: a stricter measure).

    About five lines share a band; one line drawn across a band edge moves it by ~1 dB, so single
    bands reach ~2.5 dB (seeds 1-10: worst band 0.9-2.5 dB) while the RMS over the bands stays
    at 0.4-0.8 dB. The earlier equal-energy bins leave whole bands empty (about -3000 dB here).
    A record's Welch PSD smooths this over its resolution: the 1.5 dB target is checked below.
    """
    h = heading_deg * DEG
    bins = encounter_bins(upper4, speed=U40, heading=h, n_components=200)
    band = tuple(x / (2.0 * math.pi) for x in bins.band90_e)
    for seed in range(1, 11):
        sea = SpectralSea(upper4, heading=h, speed=U40, rng=np.random.default_rng(seed))
        err = _line_band_db(sea, upper4, U40, h, band)
        assert err.size >= 24
        assert np.max(np.abs(err)) <= 3.0, (seed, np.round(err, 2))
        assert float(np.sqrt(np.mean(err**2))) <= 0.9, seed


@pytest.mark.parametrize("heading_deg", [0.0, 180.0])
def test_welch_psd_within_1_5_db_in_003_hz_bands_over_30_min(upper4, heading_deg):
    """The issue's target: hydrofoil-eval's sea (200 components, its seeds), 30-min record at 40 kn."""
    h = heading_deg * DEG
    dt = 0.1
    for seed in (1, 2, 3):
        rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(2)[0])
        sea = make_sea("spectral", rng=rng, speed=U40, heading=h, spectrum=upper4)
        tr = sea.track(1800.0, dt, speed=U40, depth=1.9)
        check = random_sea_check(tr, upper4, speed=U40, heading=h, dt=dt)
        assert len(check["psd_fine_errors_db"]) >= 24
        assert check["psd_max_error_db_fine"] <= 1.5, (seed, np.round(check["psd_fine_errors_db"], 2))
        assert check["variance_error_pct"] == pytest.approx(0.0, abs=5.0)


# ---------------------------------------------------------------- following seas: the fold


FOLD_AT_PEAK = G / (2.0 * 2.0 * math.pi / 8.215638767827766)  # speed [m/s] putting the fold at upper SS4's peak


@pytest.mark.parametrize("speed, heading_deg", [(FOLD_AT_PEAK, 180.0), (5.0, 180.0), (8.0, 150.0), (U40, 135.0)])
def test_following_sea_fold_is_finite_and_conserves_energy(upper4, speed, heading_deg):
    h = heading_deg * DEG
    bins = encounter_bins(upper4, speed=speed, heading=h, n_components=200)
    b = speed * -math.cos(h) / G
    w_fold, w_zero = 0.5 / b, 1.0 / b
    for name in ("omega_lo", "omega_hi", "energy", "cum_lo"):
        assert np.all(np.isfinite(getattr(bins, name))), name
    assert np.all(bins.energy >= 0.0) and np.all(bins.omega_hi > bins.omega_lo)
    # bins stay on their branch of omega -> omega_e
    lo_edge = np.choose(bins.branch, [0.0, w_fold, w_zero])
    hi_edge = np.choose(bins.branch, [w_fold, w_zero, np.inf])
    assert np.all(bins.omega_lo >= lo_edge * (1 - 1e-9)) and np.all(bins.omega_hi <= hi_edge * (1 + 1e-9))
    # energy: the bins hold the band's energy, ~99.9 % of m0; every energetic branch has its share of components
    m0_t, _ = _target_moments(upper4, speed, h, bins.band_e)
    assert float(np.sum(bins.energy)) == pytest.approx(m0_t, rel=5e-3)
    assert m0_t == pytest.approx(0.999 * upper4.m0_closed_form, rel=3e-3)
    for k in range(3):
        share = float(np.sum(bins.energy[bins.branch == k])) / m0_t
        if share > 0.01:
            assert np.sum(bins.branch == k) >= math.ceil(200 * share) - 1, (k, share)
    sea = SpectralSea(upper4, heading=h, speed=speed, rng=np.random.default_rng(5), n=2)
    for name in ("amp", "omega", "kx", "ky"):
        assert np.all(np.isfinite(getattr(sea, name))), name
    assert np.all((sea.omega >= bins.omega_lo) & (sea.omega <= bins.omega_hi))
    assert sea.m0_realised == pytest.approx(np.full(2, m0_t), rel=5e-3)
    tr = sea.track(120.0, 0.1, speed=speed, depth=1.9)
    assert all(np.all(np.isfinite(tr[k])) for k in ("elevation", "u", "w"))


def test_fold_at_the_peak_has_components_on_all_three_branches(upper4):
    bins = encounter_bins(upper4, speed=FOLD_AT_PEAK, heading=math.pi, n_components=200)
    counts = np.bincount(bins.branch, minlength=3)
    assert np.all(counts > 0), counts
    band = tuple(x / (2.0 * math.pi) for x in bins.band90_e)
    sea = SpectralSea(upper4, heading=math.pi, speed=FOLD_AT_PEAK, rng=np.random.default_rng(3))
    err = _line_band_db(sea, upper4, FOLD_AT_PEAK, math.pi, band)  # the bands include the fold's singular S_e
    assert np.max(np.abs(err)) <= 2.0, np.round(err, 2)


def test_zero_speed_and_beam_seas_are_earth_frame_bins(upper4):
    lo, hi = upper4.omega_range(0.999)
    for speed, h in ((0.0, 0.0), (U40, math.pi / 2)):
        bins = encounter_bins(upper4, speed=speed, heading=h, n_components=50)
        assert (bins.omega_lo[0], bins.omega_hi[-1]) == pytest.approx((lo, hi), rel=1e-6)
        assert np.all(bins.branch == 0)


# ---------------------------------------------------------------- determinism, no repetition


def test_deterministic_by_seed_with_no_common_grid(upper4):
    def make(seed):
        return SpectralSea(upper4, heading=math.pi, speed=U40, rng=np.random.default_rng(seed), n=2)

    a, b, c = make(4), make(4), make(5)
    for name in ("amp", "omega", "kx", "ky", "phase"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert np.all(a.omega != c.omega) and np.all(a.omega[0] != a.omega[1])  # every frequency jittered
    w_e = np.sort(np.abs(encounter_frequency(a.omega[0], U40, math.pi)))
    gaps = np.diff(w_e)
    assert np.std(gaps) > 0.2 * np.mean(gaps)  # not an equally spaced (periodic) set of lines
    np.testing.assert_array_equal(a.amp, np.broadcast_to(np.sqrt(2.0 * a.bins.energy), a.amp.shape))


def test_factory_passes_the_speed(upper4):
    sea = make_sea("spectral", rng=np.random.default_rng(0), speed=U40, heading=0.0, spectrum=upper4)
    assert sea.speed == U40 and sea.binning == "encounter"
    assert sea.band[1] == pytest.approx(upper4.omega_range(0.999)[1], rel=1e-6)  # head sea: same band


# ---------------------------------------------------------------- inputs


@pytest.mark.parametrize("speed", [-1.0, math.nan, 41.0, math.inf])
def test_bad_speed(upper4, speed):
    with pytest.raises(ValueError, match="speed"):
        SpectralSea(upper4, heading=0.0, speed=speed, rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match="speed"):
        encounter_bins(upper4, speed=speed, heading=0.0, n_components=10)


@pytest.mark.parametrize("weights", [(1.0, 0.0, -0.1, 0.0), (0.0, 0.0, 0.0, 0.0), (1.0, 0.0, math.nan, 0.0),
                                     (0.7, 0.15, 0.15)])
def test_bad_weights(upper4, weights):
    with pytest.raises(ValueError, match="weights"):
        encounter_bins(upper4, speed=U40, heading=0.0, n_components=10, weights=weights)


def test_encounter_bins_refuse_a_calm_sea_but_the_sea_is_calm():
    calm = make_spectrum("neumann", hs=0.0)
    with pytest.raises(ValueError, match="hs"):
        encounter_bins(calm, speed=U40, heading=0.0, n_components=10)
    sea = SpectralSea(calm, heading=0.0, speed=U40, rng=np.random.default_rng(0), n_components=10)
    assert np.all(sea.amp == 0.0) and sea.bins is None


# ---------------------------------------------------------------- the fine check of the sea report


def test_linear_band_db_errors():
    f = np.linspace(0.0, 2.0, 2001)
    target = np.exp(-f)
    lo, hi = 0.2, 0.95
    centres, err = linear_band_db_errors(f, 2.0 * target, target, (lo, hi))
    assert centres.size == math.ceil((hi - lo) / 0.03)
    np.testing.assert_allclose(np.diff(centres), 0.03)
    np.testing.assert_allclose(err, 10.0 * math.log10(2.0))
    with pytest.raises(ValueError, match="width_hz"):
        linear_band_db_errors(f, target, target, (lo, hi), width_hz=0.0)


def test_sea_check_reports_the_fine_bands(upper4):
    sea = SpectralSea(upper4, heading=0.0, speed=U40, rng=np.random.default_rng(2))
    tr = sea.track(600.0, 0.1, speed=U40, depth=1.9)
    check = random_sea_check(tr, upper4, speed=U40, heading=0.0, dt=0.1)
    f, p = welch_psd(tr["elevation"], 0.1)
    band = band_holding(f, encounter_psd_hz(upper4, f, U40, 0.0), 0.9)
    assert check["fine_band_hz"] == WIDTH
    assert len(check["psd_fine_errors_db"]) == math.ceil((band[1] - max(band[0], f[1])) / WIDTH - 1e-9)
    assert check["psd_max_error_db_fine"] == pytest.approx(np.max(np.abs(check["psd_fine_errors_db"])))
