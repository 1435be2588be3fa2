"""Spectra (physics.md 3.1-3.3), sea-state presets (3.4) and the encounter transform (3.5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from hydrofoil_env.constants import KNOT, G
from hydrofoil_env.sea.encounter import (
    band_holding,
    encounter_frequency,
    encounter_psd_hz,
    encounter_roots,
    encounter_spectrum,
)
from hydrofoil_env.sea.sea_states import (
    SEA_STATE_TABLE,
    neumann_wind_kn,
    resolve_spectrum,
    sea_state_hs_tp,
    sea_state_names,
)
from hydrofoil_env.sea.spectra import (
    NEUMANN_C1,
    PM_ALPHA,
    PM_BETA,
    WaveSpectrum,
    cumulative_energy,
    make_spectrum,
    neumann_m0,
    neumann_peak_omega,
    neumann_wind_for_hs,
)

HEADINGS_DEG = list(range(0, 181, 15))
SPEEDS = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0]


def quad_m0(spec: WaveSpectrum) -> float:
    """m0 by adaptive quadrature over (0, inf), split at the peak [m^2]."""

    def f(w: float) -> float:
        return float(spec.density(np.array([w]))[0])

    wp = spec.omega_peak
    lo = integrate.quad(f, 0.0, wp, limit=400, epsabs=0.0, epsrel=1e-11)[0]
    hi = integrate.quad(f, wp, np.inf, limit=400, epsabs=0.0, epsrel=1e-11)[0]
    return lo + hi


def peak_of(spec: WaveSpectrum) -> float:
    w = np.linspace(0.2 * spec.omega_peak, 3.0 * spec.omega_peak, 400001)
    return float(w[np.argmax(spec.density(w))])


# ---------------------------------------------------------------- Neumann closed forms (3.1, 3.2)


@pytest.mark.parametrize("wind", [5.0, 10.4698, 15.0, 25.0])
def test_neumann_m0_and_peak_closed_forms(wind):
    spec = make_spectrum("neumann", wind_speed=wind)
    m0 = quad_m0(spec)
    assert m0 == pytest.approx(neumann_m0(wind), rel=1e-8)
    # physics.md 3.2 quotes 3.103e-6 U^5; C1 = 51.6 ft^2/s^5 exactly gives 3.1051e-6 (0.07 % apart)
    assert m0 == pytest.approx(3.103e-6 * wind**5, rel=1e-3)
    assert spec.m0_closed_form == pytest.approx(m0, rel=1e-8)
    assert spec.hs == pytest.approx(4.0 * math.sqrt(m0), rel=1e-8)
    assert peak_of(spec) == pytest.approx(math.sqrt(2.0 / 3.0) * G / wind, rel=1e-5)
    assert neumann_peak_omega(wind) == pytest.approx(math.sqrt(2.0 / 3.0) * G / wind, rel=1e-14)


def test_neumann_density_is_half_the_paper_eq11():
    """S = [H]^2 / 2 with [H]^2 = C1 omega^-6 exp(-2 (g / (U omega))^2), C1 = 51.6 ft^2/s^5 (3.1)."""
    wind = 20.35 * KNOT
    spec = make_spectrum("neumann", wind_speed=wind)
    w = np.linspace(0.3, 4.0, 50)
    c1 = 51.6 * 0.3048**2
    assert NEUMANN_C1 == pytest.approx(c1, rel=1e-15)
    h2 = c1 / w**6 * np.exp(-2.0 * (G / (wind * w)) ** 2)
    np.testing.assert_allclose(spec.density(w), 0.5 * h2, rtol=1e-13)


def test_neumann_table_row_20_35_kn():
    """physics.md 3.2 table: 20.35 kn -> H1/3 = 2.50 m [8.20 ft], E = 8.39 ft^2, T_p = 8.21 s."""
    spec = make_spectrum("neumann", wind_speed=20.35 * KNOT)
    assert spec.hs == pytest.approx(2.50, abs=0.005)
    assert spec.hs / 0.3048 == pytest.approx(8.20, abs=0.01)
    # the table's E column is rounded: its own E = 2.409e-6 U_kn^5 gives 8.41 ft^2 at 20.35 kn
    assert 2.0 * quad_m0(spec) / 0.3048**2 == pytest.approx(8.39, abs=0.02)
    assert spec.tp == pytest.approx(8.21, abs=0.01)
    assert 2.0 * math.pi / spec.tp == pytest.approx(0.765, abs=0.001)


# ---------------------------------------------------------------- PM, ITTC, JONSWAP (3.3)


@pytest.mark.parametrize("hs", [0.3, 1.25, 2.5, 6.0, 14.0])
def test_pierson_moskowitz_hs_from_quadrature_and_wind_form(hs):
    spec = make_spectrum("pierson_moskowitz", hs=hs)
    assert 4.0 * math.sqrt(quad_m0(spec)) == pytest.approx(hs, rel=0.01)
    # alpha g^2 omega^-5 exp(-beta (g / (U omega))^4) with U at 19.5 m (physics.md 3.3)
    u = spec.wind_speed
    w = np.linspace(0.2, 5.0, 60)
    ref = PM_ALPHA * G**2 * w**-5 * np.exp(-PM_BETA * (G / (u * w)) ** 4)
    np.testing.assert_allclose(spec.density(w), ref, rtol=1e-10)
    assert hs == pytest.approx(0.209 * u**2 / G, rel=2e-3)
    assert spec.omega_peak == pytest.approx(0.877 * G / u, rel=1e-3)


@pytest.mark.parametrize("hs, tp", [(0.5, 4.0), (2.5, 8.8), (5.0, 12.4), (11.5, 16.4)])
def test_ittc_hs_from_quadrature_and_modal_form(hs, tp):
    spec = make_spectrum("ittc", hs=hs, tp=tp)
    assert 4.0 * math.sqrt(quad_m0(spec)) == pytest.approx(hs, rel=0.01)
    assert peak_of(spec) == pytest.approx(2.0 * math.pi / tp, rel=1e-4)
    # MSS modal form A = 487 Hs^2 / T0^4, B = 1949 / T0^4 (rounded constants)
    w = np.linspace(0.5, 3.0, 40) * spec.omega_peak
    ref = 487.0 * hs**2 / tp**4 * w**-5 * np.exp(-1949.0 / tp**4 * w**-4)
    np.testing.assert_allclose(spec.density(w), ref, rtol=0.01)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
@pytest.mark.parametrize("hs, tp", [(1.0, 5.0), (2.5, 8.8), (6.0, 13.0)])
def test_jonswap_hs_from_quadrature(hs, tp, gamma):
    spec = make_spectrum("jonswap", hs=hs, tp=tp, gamma=gamma)
    assert 4.0 * math.sqrt(quad_m0(spec)) == pytest.approx(hs, rel=0.01)
    assert peak_of(spec) == pytest.approx(2.0 * math.pi / tp, rel=1e-4)
    assert spec.m0_closed_form == pytest.approx(quad_m0(spec), rel=1e-4)


@pytest.mark.parametrize("hs", [0.88, 2.5, 7.5])
def test_jonswap_gamma_one_is_pierson_moskowitz(hs):
    pm = make_spectrum("pm", hs=hs)
    js = make_spectrum("jonswap", hs=hs, tp=pm.tp, gamma=1.0)
    w = np.linspace(0.05, 6.0, 500)
    np.testing.assert_allclose(js.density(w), pm.density(w), rtol=1e-13, atol=0.0)


def test_density_zero_at_and_below_zero_frequency_and_calm():
    spec = make_spectrum("neumann", hs=2.5)
    np.testing.assert_array_equal(spec.density(np.array([0.0, -1.0])), [0.0, 0.0])
    calm = make_spectrum("jonswap", hs=0.0, tp=8.0)
    np.testing.assert_array_equal(calm.density(np.linspace(0.1, 3.0, 5)), 0.0)


def test_omega_range_holds_the_energy():
    spec = resolve_spectrum("neumann", sea_state="upper-4")
    lo, hi = spec.omega_range(0.999)
    grid = spec.omega_grid()
    cum = cumulative_energy(spec, grid)
    inside = np.interp(hi, grid, cum) - np.interp(lo, grid, cum)
    assert inside / cum[-1] == pytest.approx(0.999, abs=1e-6)
    assert 0.3 < lo < 0.45 and 3.5 < hi < 5.0  # physics.md 3.6: about [0.35, 4] rad/s


# ---------------------------------------------------------------- sea-state presets (3.4)


def test_preset_names():
    names = sea_state_names()
    assert names[:9] == [str(k) for k in range(9)]
    assert names[9:] == [f"upper-{k}" for k in range(1, 9)]


@pytest.mark.parametrize("name", sea_state_names())
@pytest.mark.parametrize("kind", ["neumann", "pierson_moskowitz", "ittc", "jonswap"])
def test_presets_resolve(name, kind):
    hs_table, tp_table = sea_state_hs_tp(name)
    spec = resolve_spectrum(kind, sea_state=name)
    assert spec.kind == kind
    assert spec.hs == pytest.approx(hs_table, rel=1e-12, abs=1e-12)
    if kind in ("ittc", "jonswap") and tp_table is not None:
        assert spec.tp == tp_table
    # by Hs: the same sea
    by_hs = resolve_spectrum(kind, hs=hs_table, tp=spec.tp if kind in ("ittc", "jonswap") else None)
    assert by_hs == spec
    # by wind: the Neumann wind of that Hs selects the same sea
    wind = neumann_wind_for_hs(hs_table)
    by_wind = resolve_spectrum(kind, wind_speed=wind, tp=spec.tp if kind in ("ittc", "jonswap") else None)
    assert by_wind.hs == pytest.approx(spec.hs, rel=1e-12, abs=1e-12)
    assert by_wind.tp == pytest.approx(spec.tp, rel=1e-12)
    if kind == "neumann":
        assert by_wind.wind_speed == pytest.approx(spec.wind_speed, rel=1e-12, abs=1e-12)


def test_upper_4_is_the_paper_sea():
    spec = resolve_spectrum("neumann", sea_state="upper-4")
    assert spec.hs == 2.5
    assert spec.wind_speed / KNOT == pytest.approx(20.35, abs=0.01)
    assert neumann_wind_kn(2.5) == pytest.approx(20.35, abs=0.01)
    assert spec.tp == pytest.approx(8.21, abs=0.01)
    assert sea_state_hs_tp(4) == (SEA_STATE_TABLE[4][2], 8.8)
    assert sea_state_hs_tp("upper-4") == (2.5, 8.8)


# ---------------------------------------------------------------- encounter transform (3.5, eqs 13-14)


def _edges_for(speed: float, heading: float) -> np.ndarray:
    """Encounter bins [rad/s] covering everything, with an edge on the fold if there is one."""
    edges = np.concatenate(([0.0], np.geomspace(1e-4, 400.0, 3000)))
    c = speed * math.cos(heading) / G
    if c < -1e-12:
        edges = np.unique(np.concatenate((edges, [1.0 / (4.0 * -c)])))
    return edges


@pytest.mark.parametrize("speed", SPEEDS)
def test_encounter_spectrum_conserves_m0(speed):
    spec = resolve_spectrum("neumann", sea_state="upper-4")
    grid = spec.omega_grid()
    m0_grid = cumulative_energy(spec, grid)[-1]
    assert m0_grid == pytest.approx(spec.m0_closed_form, rel=1e-4)
    for heading_deg in HEADINGS_DEG:
        h = math.radians(heading_deg)
        edges = _edges_for(speed, h)
        se = encounter_spectrum(spec, edges, speed, h)
        assert np.all(np.isfinite(se)) and np.all(se >= 0.0)
        assert np.sum(se * np.diff(edges)) == pytest.approx(m0_grid, rel=1e-9), heading_deg


@pytest.mark.parametrize("speed", [5.0, 10.0, 20.5778, 25.0])
@pytest.mark.parametrize("heading_deg", [105, 135, 150, 165, 180])
def test_encounter_fold_and_overtaking_branch_finite(speed, heading_deg):
    """Bins straddling and touching the fold, and bins fed only by the overtaking branch."""
    h = math.radians(heading_deg)
    spec = make_spectrum("jonswap", hs=2.0, tp=20.0)  # long swell: energy near the fold
    we_max = G / (4.0 * speed * abs(math.cos(h)))
    edges = np.array([0.0, 0.5 * we_max, we_max * (1 - 1e-9), we_max, we_max * (1 + 1e-9), 2 * we_max, 50.0])
    se = encounter_spectrum(spec, edges, speed, h)
    assert np.all(np.isfinite(se))
    psd = encounter_psd_hz(spec, np.linspace(0.0, 3.0, 3001), speed, h)
    assert np.all(np.isfinite(psd)) and np.all(psd >= 0.0)
    f = np.linspace(0.0, 3.0, 3001)
    assert np.sum(psd) * (f[1] - f[0]) == pytest.approx(spec.m0_closed_form, rel=0.02)


def test_encounter_frequency_paper_convention():
    w = np.array([0.5, 1.0, 1.642])
    np.testing.assert_allclose(encounter_frequency(w, 20.5778, 0.0), w + w**2 * 20.5778 / G, rtol=1e-15)
    np.testing.assert_allclose(encounter_frequency(w, 20.5778, math.pi), w - w**2 * 20.5778 / G, rtol=1e-14)
    np.testing.assert_allclose(encounter_frequency(w, 20.5778, 0.5 * math.pi), w, rtol=1e-14)


@pytest.mark.parametrize("speed", [0.0, 3.0, 10.0, 20.5778, 25.0])
@pytest.mark.parametrize("heading_deg", HEADINGS_DEG)
def test_encounter_roots_map_back(speed, heading_deg):
    h = math.radians(heading_deg)
    c = speed * math.cos(h) / G
    w_scan = np.linspace(1e-6, 400.0, 400_001)
    we_scan = np.abs(encounter_frequency(w_scan, speed, h))
    for we in (1e-3, 0.05, 0.2, 0.7, 1.5, 4.0):
        roots = encounter_roots(we, speed, h)
        assert roots, (we, speed, heading_deg)
        for w, jac, sign in roots:
            assert w > 0.0
            signed = float(encounter_frequency(np.array([w]), speed, h)[0])
            assert abs(signed) == pytest.approx(we, rel=1e-9)
            assert sign == (1 if signed > 0 else -1)
            assert jac == pytest.approx(abs(1.0 + 2.0 * c * w), rel=1e-12, abs=1e-15)
        # completeness against a brute-force scan of |omega_e(omega)| = we
        d = we_scan - we
        n_cross = int(np.sum(np.sign(d[1:]) != np.sign(d[:-1])))
        assert len(roots) == n_cross, (we, speed, heading_deg)
        if c < -1e-12 and we < 1.0 / (4.0 * -c):
            assert len(roots) == 3


def test_band_holding():
    f = np.linspace(0.0, 2.0, 2001)
    dens = np.exp(-0.5 * ((f - 1.0) / 0.1) ** 2)
    lo, hi = band_holding(f, dens, 0.9)
    assert lo == pytest.approx(1.0 - 1.6449 * 0.1, abs=2e-3)
    assert hi == pytest.approx(1.0 + 1.6449 * 0.1, abs=2e-3)


# ---------------------------------------------------------------- bad inputs


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"spectrum": "neumann", "hs": -1.0}, "hs"),
        ({"spectrum": "neumann", "hs": math.nan}, "hs"),
        ({"spectrum": "jonswap", "hs": math.inf, "tp": 8.0}, "hs"),
        ({"spectrum": "tsunami", "hs": 1.0}, "spectrum"),
        ({"spectrum": "neumann", "hs": 2.5, "tp": 8.0}, "tp"),
        ({"spectrum": "pierson_moskowitz", "hs": 2.5, "tp": 8.0}, "tp"),
        ({"spectrum": "jonswap", "hs": 2.5, "tp": -8.0}, "tp"),
        ({"spectrum": "jonswap", "hs": 2.5, "tp": 8.0, "gamma": 0.5}, "gamma"),
        ({"spectrum": "neumann", "wind_speed": -3.0}, "wind_speed"),
        ({"spectrum": "neumann", "wind_speed": math.nan}, "wind_speed"),
        ({"spectrum": "neumann", "hs": 1.0, "wind_speed": 3.0}, "hs"),
        ({"spectrum": "neumann"}, "hs"),
    ],
)
def test_make_spectrum_bad_inputs(kwargs, name):
    with pytest.raises(ValueError, match=name):
        make_spectrum(**kwargs)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"sea_state": "9"}, "sea_state"),
        ({"sea_state": "upper-0"}, "sea_state"),
        ({"sea_state": "rough"}, "sea_state"),
        ({"sea_state": 4, "hs": 2.0}, "sea_state"),
        ({"hs": -0.1}, "hs"),
    ],
)
def test_resolve_spectrum_bad_inputs(kwargs, name):
    with pytest.raises(ValueError, match=name):
        resolve_spectrum("neumann", **kwargs)


def test_resolve_spectrum_tp_for_one_parameter_spectrum():
    with pytest.raises(ValueError, match="tp"):
        resolve_spectrum("neumann", sea_state="upper-4", tp=8.0)


def test_wave_spectrum_validation():
    with pytest.raises(ValueError, match="spectrum"):
        WaveSpectrum(kind="foo", hs=1.0, tp=8.0)
    with pytest.raises(ValueError, match="hs"):
        WaveSpectrum(kind="ittc", hs=-1.0, tp=8.0)
    with pytest.raises(ValueError, match="tp"):
        WaveSpectrum(kind="ittc", hs=1.0, tp=math.nan)
    with pytest.raises(ValueError, match="omega_e_edges"):
        encounter_spectrum(make_spectrum("neumann", hs=1.0), np.array([1.0, 0.5]), 10.0, 0.0)
