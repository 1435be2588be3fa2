"""Spectral sea: statistics at a point moving at 40 kn, phases, spreading, determinism, kernels."""

from __future__ import annotations

import dataclasses
import math
import pickle

import numpy as np
import pytest

from hydrofoil_env.analysis.spectral import band_db_errors, band_phase_deg, cross_spectrum, welch_psd
from hydrofoil_env.constants import KNOT, G
from hydrofoil_env.sea import (
    MODE_COMPONENTS,
    MODE_TABLE,
    SeaView,
    SpectralSea,
    components_craft,
    components_craft_batch,
    components_craft_batch_parallel,
    components_line_into,
    components_point,
    components_point_fast,
    components_point_fast_row,
    components_points,
    make_spectrum,
    resolve_spectrum,
    sea_at,
    sea_points_into,
)
from hydrofoil_env.sea.encounter import band_holding, encounter_psd_hz

U40 = 40.0 * KNOT  # 20.5778 m/s
DT = 0.05  # [s]
DURATION = 2.0 * 3600.0  # [s]
DEPTH = 1.9  # [m]
SEEDS = {"head": 20260, "following": 20261}
HEADING = {"head": 0.0, "following": math.pi}


@pytest.fixture(scope="module")
def upper4():
    return resolve_spectrum("neumann", sea_state="upper-4")


@pytest.fixture(scope="module", params=["head", "following"])
def run(request, upper4):
    """A 2 h record at dt 0.05 s seen by a point moving at 40 kn, with its spectral estimates."""
    case = request.param
    sea = SpectralSea(upper4, heading=HEADING[case], rng=np.random.default_rng(SEEDS[case]))
    tr = sea.track(DURATION, DT, speed=U40, depth=DEPTH)
    f, p = welch_psd(tr["elevation"], DT)
    target = encounter_psd_hz(upper4, f, U40, HEADING[case])
    band = band_holding(f, target, 0.9)
    return {"case": case, "sea": sea, "track": tr, "f": f, "psd": p, "target": target, "band": band}


# ---------------------------------------------------------------- statistics (the paper's validation sea)


def test_variance_within_5_percent(run, upper4):
    var = float(np.var(run["track"]["elevation"]))
    assert var == pytest.approx(upper4.m0_closed_form, rel=0.05)
    assert run["sea"].m0_realised[0] == pytest.approx(upper4.m0_closed_form, rel=0.05)


def test_welch_psd_within_1_db_of_encounter_spectrum(run):
    centres, err = band_db_errors(run["f"], run["psd"], run["target"], run["band"], n_bins=12)
    assert centres.size >= 10
    assert np.max(np.abs(err)) <= 1.0, dict(zip(np.round(centres, 3), np.round(err, 2), strict=True))


def test_band_is_where_expected(run):
    lo, hi = run["band"]
    if run["case"] == "head":
        assert 0.15 < lo < 0.25 and 1.0 < hi < 1.5  # physics.md 0: peak f_e about 0.29 Hz
    else:
        assert lo < 0.05 and 0.5 < hi < 1.0  # overtaking branch, down to omega_e = 0


def test_cross_spectral_phases(run):
    tr, band = run["track"], run["band"]
    f, p_zw = cross_spectrum(tr["elevation"], tr["w"], DT)
    _, ph_w = band_phase_deg(f, p_zw, band, 12)
    f, p_wu = cross_spectrum(tr["w"], tr["u"], DT)
    _, ph_u = band_phase_deg(f, p_wu, band, 12)
    if run["case"] == "head":
        expected_w, expected_u = 90.0, -90.0  # w leads zeta, u lags w (paper eqs 3-4, 12)
    else:
        expected_w, expected_u = -90.0, 90.0  # overtaking branch: time sense reversed
    assert np.max(np.abs(ph_w - expected_w)) <= 10.0, ph_w
    assert np.max(np.abs(ph_u - expected_u)) <= 10.0, ph_u


def test_orbital_velocity_variance_at_depth(run, upper4):
    """Var(w) = sum a^2 omega^2 e^{-2kd} / 2 (eq 12 with the eq 5 decay), realised sea."""
    sea = run["sea"]
    k = sea.omega[0] ** 2 / G
    expected = 0.5 * np.sum((sea.amp[0] * sea.omega[0]) ** 2 * np.exp(-2.0 * k * DEPTH))
    assert float(np.var(run["track"]["w"])) == pytest.approx(expected, rel=0.05)
    assert float(np.var(run["track"]["u"])) == pytest.approx(expected, rel=0.05)


# ---------------------------------------------------------------- realisation


def test_frequencies_jittered_inside_the_band(upper4):
    sea = SpectralSea(upper4, heading=0.0, rng=np.random.default_rng(1), n=2)
    lo, hi = upper4.omega_range(0.999)
    assert sea.band == pytest.approx((lo, hi))
    w = sea.omega
    assert w.shape == (2, 200)
    assert np.all((w >= lo) & (w <= hi)) and np.all(np.diff(w, axis=1) > 0)
    assert not np.allclose(np.diff(w[0]), np.diff(w[0]).mean(), rtol=0.05)  # not a regular grid
    assert not np.array_equal(w[0], w[1])  # rows independent
    np.testing.assert_allclose(sea.kx**2 + sea.ky**2, (w**2 / G) ** 2, rtol=1e-13)
    np.testing.assert_allclose(sea.kx, -(w**2) / G, rtol=1e-13)  # head sea: toward -x
    assert np.all((sea.phase >= 0.0) & (sea.phase < 2 * math.pi))


@pytest.mark.parametrize("binning", ["equal_energy", "equal_width"])
def test_amplitudes_follow_the_density(upper4, binning):
    sea = SpectralSea(upper4, heading=0.0, rng=np.random.default_rng(2), binning=binning, n_components=150)
    w = sea.omega[0]
    edges_lo, edges_hi = sea.band
    assert edges_lo <= w[0] and w[-1] <= edges_hi
    np.testing.assert_array_less(0.0, sea.amp)
    m0 = sea.m0_realised[0]
    assert m0 == pytest.approx(upper4.m0_closed_form, rel=0.05)


def test_equal_energy_bins_have_equal_energy(upper4):
    sea = SpectralSea(upper4, heading=0.0, rng=np.random.default_rng(3), n_components=100, binning="equal_energy")
    e = 0.5 * sea.amp[0] ** 2
    # one draw per bin: a_i^2 / 2 = S(omega_i) d omega_i scatters around m0 * 0.999 / N
    assert np.median(e) == pytest.approx(0.999 * upper4.m0_closed_form / 100, rel=0.1)


def test_determinism(upper4):
    def make(seed, **kw):
        return SpectralSea(upper4, heading=0.3, rng=np.random.default_rng(seed), n=3, spreading_s=4.0, **kw)

    a, b, c = make(7), make(7), make(8)
    for name in ("amp", "omega", "kx", "ky", "phase", "direction"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        if name != "amp":  # encounter bins: a^2 / 2 is the bin's energy, the same for every seed
            assert not np.array_equal(getattr(a, name), getattr(c, name)), name
    np.testing.assert_array_equal(a.amp, c.amp)
    old_a, old_c = make(7, binning="equal_energy"), make(8, binning="equal_energy")
    assert not np.array_equal(old_a.amp, old_c.amp)  # the earlier bins: a from S at the drawn frequency
    ta = a.track(60.0, 0.1, speed=U40, depth=1.0, craft=2)
    tb = b.track(60.0, 0.1, speed=U40, depth=1.0, craft=2)
    for key in ta:
        np.testing.assert_array_equal(ta[key], tb[key])
    assert not np.array_equal(ta["elevation"], a.track(60.0, 0.1, speed=U40, depth=1.0, craft=1)["elevation"])


def test_rng_is_the_only_randomness(upper4):
    rng = np.random.default_rng(11)
    SpectralSea(upper4, heading=0.0, rng=rng)
    after = rng.random()
    rng2 = np.random.default_rng(11)
    SpectralSea(upper4, heading=0.0, rng=rng2)
    assert rng2.random() == after  # the draws consume the caller's generator, deterministically


def test_pickle_round_trip(upper4):
    sea = SpectralSea(upper4, heading=0.2, rng=np.random.default_rng(13), n=2, spreading_s=3.0)
    back = pickle.loads(pickle.dumps(sea))
    assert repr(back) == repr(sea)
    for name in ("amp", "omega", "kx", "ky", "phase", "direction"):
        np.testing.assert_array_equal(getattr(back, name), getattr(sea, name))
        assert not getattr(back, name).flags.writeable


def test_calm_sea_all_zero():
    calm = make_spectrum("neumann", hs=0.0)
    sea = SpectralSea(calm, heading=0.0, rng=np.random.default_rng(0), n=2, n_components=40)
    assert np.all(sea.amp == 0.0) and np.all(np.isfinite(sea.omega)) and np.all(sea.omega > 0)
    tr = sea.track(20.0, 0.1, speed=U40, depth=1.0)
    for key in ("elevation", "u", "w"):
        assert np.all(tr[key] == 0.0)
    assert np.all(sea.m0_realised == 0.0)


# ---------------------------------------------------------------- short-crested spreading


@pytest.mark.parametrize("s", [1.0, 5.5, 20.0])
def test_spreading_conserves_m0_and_has_the_cos2s_spread(upper4, s):
    long = SpectralSea(upper4, heading=0.4, rng=np.random.default_rng(5), n=8)
    short = SpectralSea(upper4, heading=0.4, rng=np.random.default_rng(5), n=8, spreading_s=s)
    np.testing.assert_array_equal(short.amp, long.amp)  # same draws, directions only added
    np.testing.assert_array_equal(short.omega, long.omega)
    np.testing.assert_array_equal(short.phase, long.phase)
    np.testing.assert_allclose(short.m0_realised, long.m0_realised, rtol=1e-15)
    np.testing.assert_allclose(np.hypot(short.kx, short.ky), np.hypot(long.kx, long.ky), rtol=1e-14)
    dev = short.direction - short.mean_direction
    assert np.all(np.abs(dev) <= math.pi)
    # cos-2s: E[cos(theta - chi)] = s / (s + 1); 1600 draws -> standard error < 0.02
    assert np.mean(np.cos(dev)) == pytest.approx(s / (s + 1.0), abs=0.03)
    assert abs(np.mean(np.sin(dev))) < 0.04
    # a fixed point sees the same variance (the point spectrum is unchanged)
    tr = short.track(3600.0, 0.1, speed=0.0, depth=0.0)
    assert float(np.var(tr["elevation"])) == pytest.approx(upper4.m0_closed_form, rel=0.05)


# ---------------------------------------------------------------- kernels


def _random_points(rng, n, p, spread):
    pts = np.empty((n, p, 3))
    pts[..., 0] = rng.uniform(-spread, spread, (n, p))
    pts[..., 1] = rng.uniform(-spread, spread, (n, p))
    pts[..., 2] = rng.uniform(-1.0, 8.0, (n, p))  # some above the mean surface
    return pts


def test_batch_kernels_are_two_distinctly_cached_functions():
    """One body (spectral_kernels._craft_batch), two functions: own qualname (so own cache files) and flags."""
    s, p = components_craft_batch, components_craft_batch_parallel
    assert s.py_func is not p.py_func
    assert (s.py_func.__qualname__, p.py_func.__qualname__) == ("components_craft_batch",
                                                                 "components_craft_batch_parallel")
    assert p.targetoptions.get("parallel") and not s.targetoptions.get("parallel")
    assert s.py_func.__closure__[0].cell_contents is range


@pytest.mark.parametrize("spread, t", [(30.0, 3.7), (2000.0, 600.0)])
def test_fast_kernel_matches_contract_kernel(upper4, spread, t):
    rng = np.random.default_rng(4)
    sea = SpectralSea(upper4, heading=1.1, rng=rng, n=4, spreading_s=3.0)
    pts = _random_points(rng, 4, 25, spread)
    tt = np.full(4, t)
    z_ref, v_ref = components_points(sea.amp, sea.omega, sea.kx, sea.ky, sea.phase, tt, pts)
    z_b, v_b = components_craft_batch(sea.amp, sea.omega, sea.kx, sea.ky, sea.phase, tt, pts)
    z_p, v_p = components_craft_batch_parallel(sea.amp, sea.omega, sea.kx, sea.ky, sea.phase, tt, pts)
    # the phase argument carries ~1e-16 |k x| rounding in both kernels
    atol = 1e-13 * (1.0 + np.max(sea.omega**2 / G) * spread + np.max(sea.omega) * t)
    np.testing.assert_allclose(z_b, z_ref, rtol=0.0, atol=atol)
    np.testing.assert_allclose(v_b, v_ref, rtol=0.0, atol=atol)
    # same kernel, possibly inlined with another summation order: equal to rounding
    np.testing.assert_allclose(z_p, z_b, rtol=0.0, atol=1e-14)
    np.testing.assert_allclose(v_p, v_b, rtol=0.0, atol=1e-14)
    z1, v1 = components_craft(sea.amp[1], sea.omega[1], sea.kx[1], sea.ky[1], sea.phase[1], t, pts[1])
    np.testing.assert_allclose(z1, z_b[1], rtol=0.0, atol=1e-14)
    np.testing.assert_allclose(v1, v_b[1], rtol=0.0, atol=1e-14)


@pytest.mark.parametrize("spread, t", [(30.0, 3.7), (2000.0, 600.0)])
def test_point_fast_is_a_drop_in_for_the_contract_kernel(upper4, spread, t):
    rng = np.random.default_rng(16)
    sea = SpectralSea(upper4, heading=-0.6, rng=rng, n=3, spreading_s=2.0)
    arrays = [np.array(a) for a in (sea.amp, sea.omega, sea.kx, sea.ky, sea.phase)]
    pts = _random_points(rng, 3, 20, spread)
    atol = 1e-13 * (1.0 + np.max(sea.omega**2 / G) * spread + np.max(sea.omega) * t)
    for i in range(3):
        for p in range(20):
            x, y, z = pts[i, p]
            ref = components_point(*(a[i] for a in arrays), t, x, y, z)
            fast = components_point_fast(*(a[i] for a in arrays), t, x, y, z)
            row = components_point_fast_row(*arrays, i, t, x, y, z)
            np.testing.assert_allclose(fast, ref, rtol=0.0, atol=atol)
            np.testing.assert_allclose(row, fast, rtol=0.0, atol=1e-14)
    # omega = 0 components (amp 0) contribute nothing instead of NaN
    zero = np.zeros(3)
    assert components_point_fast(zero, zero, zero, zero, zero, 1.0, 2.0, 3.0, 1.0) == (0.0, 0.0, 0.0, 0.0)


def test_fast_kernel_depth_factor_exact(upper4):
    """exp(-k d) by scaling and squaring: relative error <= 1e-13 for k d <= 64, clamped beyond."""
    sea = SpectralSea(upper4, heading=0.0, rng=np.random.default_rng(6), n_components=60)
    depths = np.array([0.0, 0.3, 1.9, 5.0, 12.0, 40.0, 400.0])
    pts = np.zeros((depths.size, 3))
    pts[:, 2] = depths
    a, w = sea.amp[0], sea.omega[0]
    k = w**2 / G
    one = np.ones(1)
    for j in range(w.size):
        args = (a[j : j + 1], w[j : j + 1], sea.kx[0, j : j + 1], sea.ky[0, j : j + 1], 0 * one)
        _, vel = components_craft(*args, 0.0, pts)
        surface = a[j] * w[j]
        np.testing.assert_allclose(-vel[:, 2] / surface, 0.0, atol=1e-15)  # sin(0) = 0
        ratio = np.abs(vel[:, 0]) / surface
        exact = np.exp(-k[j] * depths)
        ok = k[j] * depths <= 64.0
        np.testing.assert_allclose(ratio[ok], exact[ok], rtol=1e-13)
        assert np.all(ratio[~ok] <= math.exp(-64.0) * (1 + 1e-12))


@pytest.mark.parametrize(
    "p0, step, count",
    [
        ((480.0, -3.0, 2.2), (0.0, 1.0, 0.0), 7),  # a foil's strips
        ((480.0, -5.0, 2.2), (0.05, 0.77, 0.04), 14),  # dihedral, sloping down
        ((480.0, -5.0, 2.9), (0.05, 0.77, -0.2), 14),  # sloping up, stays submerged
        ((480.0, -5.0, 0.6), (0.05, 0.77, -0.2), 14),  # crosses the mean surface: fallback
        ((10.0, 0.0, 0.0), (1.5, 0.0, 0.0), 9),  # along the surface
        ((10.0, 0.0, 1.0), (0.0, 0.0, 30.0), 3),  # k |step_z| > 64: fallback
        ((10.0, 0.0, 1.0), (0.3, 0.3, 0.3), 1),
    ],
)
def test_line_kernel_matches_contract_kernel(upper4, p0, step, count):
    sea = SpectralSea(upper4, heading=0.7, rng=np.random.default_rng(12), spreading_s=4.0)
    p0, step = np.array(p0), np.array(step)
    pts = p0 + np.arange(count)[:, None] * step
    t = 95.3
    z_ref, v_ref = components_points(sea.amp, sea.omega, sea.kx, sea.ky, sea.phase, np.array([t]), pts[None])
    zeta, vel = np.empty(count), np.empty((count, 3))
    components_line_into(sea.amp[0], sea.omega[0], sea.kx[0], sea.ky[0], sea.phase[0], t, p0, step, zeta, vel)
    np.testing.assert_allclose(zeta, z_ref[0], rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(vel, v_ref[0], rtol=0.0, atol=1e-12)


@pytest.mark.parametrize("dz", [-0.35, 0.35], ids=["sloping_up", "sloping_down"])
def test_line_kernel_in_a_short_sea_with_clamped_deep_end(dz):
    """Sea state 1 (k up to ~18 rad/m here): a row whose deep end has k d > 64 still equals the contract kernel.

    Walked from the deep end, exp(-64) (the clamp) grew by exp(k |step_z|) per point (issue 16)."""
    sea = SpectralSea(resolve_spectrum("neumann", sea_state=1), heading=-2.9, rng=np.random.default_rng(3),
                      n_components=100)
    assert (sea.omega**2 / G).max() * 4.0 > 64.0
    p0 = np.array([40.0, -3.0, 4.0 if dz < 0 else 0.85])
    step = np.array([0.0, 0.6, dz])
    pts = p0 + np.arange(10)[:, None] * step
    z_ref, v_ref = components_points(sea.amp, sea.omega, sea.kx, sea.ky, sea.phase, np.array([3.6]), pts[None])
    zeta, vel = np.empty(10), np.empty((10, 3))
    components_line_into(sea.amp[0], sea.omega[0], sea.kx[0], sea.ky[0], sea.phase[0], 3.6, p0, step, zeta, vel)
    np.testing.assert_allclose(zeta, z_ref[0], rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(vel, v_ref[0], rtol=0.0, atol=1e-12)


def test_sea_points_into_matches_sea_at(upper4):
    sea = SpectralSea(upper4, heading=0.4, rng=np.random.default_rng(14), n=2, n_components=64)
    rng = np.random.default_rng(15)
    pts = _random_points(rng, 1, 9, 40.0)[0]
    offsets = rng.uniform(-10.0, 10.0, (9, 2))
    one = np.ones(2)
    table_view = SeaView(MODE_TABLE, *(np.zeros((2, 0)),) * 5, rng.normal(size=(2, 400, 3)), 0 * one, 0.1,
                         0.5 * one, 0.01 * one, -0.02 * one, 0.6 * one, 0.8 * one, 0.05 * one, 1.0 * one)
    for view in (sea.core_view(), table_view):
        zeta, vel = np.empty(9), np.empty((9, 3))
        sea_points_into(*view, 1, 12.34, pts, offsets, zeta, vel)
        for p in range(9):
            ref = sea_at(*view, 1, 12.34, pts[p, 0], pts[p, 1], pts[p, 2], offsets[p, 0], offsets[p, 1])
            np.testing.assert_allclose((zeta[p], *vel[p]), ref, rtol=0.0, atol=1e-13)


def test_core_view(upper4):
    sea = SpectralSea(upper4, heading=0.2, rng=np.random.default_rng(9), n=3, n_components=50)
    view = sea.core_view()
    assert view.mode == MODE_COMPONENTS
    for name in ("amp", "omega", "kx", "ky", "phase"):
        arr = getattr(view, name)
        assert arr.shape == (3, 50) and arr.flags.c_contiguous and arr.flags.writeable
        np.testing.assert_array_equal(arr, getattr(sea, name))
        assert not getattr(sea, name).flags.writeable  # the realisation itself is read-only
    pts = np.array([[5.0, -2.0, 1.5]])
    zeta, vel = sea.sample(2.5, pts)
    got = sea_at(*view, 1, 2.5, 5.0, -2.0, 1.5, 0.0, 0.0)
    assert got == (zeta[1, 0], *vel[1, 0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        sea.heading = 1.0  # type: ignore[misc]
    assert sea.kind == "spectral"


@pytest.mark.parametrize("rate", [0.0, 0.05, -0.2])
def test_track_turning_point_is_exact(upper4, rate):
    sea = SpectralSea(upper4, heading=0.5, rng=np.random.default_rng(10), n_components=80, spreading_s=2.0)
    tr = sea.track(2.0 * math.pi / 0.05, 0.5, speed=U40, depth=1.2, heading_rate=rate)
    t = tr["t"]
    if rate == 0.0:
        np.testing.assert_allclose(tr["x"], U40 * t, rtol=1e-15)
        np.testing.assert_array_equal(tr["y"], 0.0)
    else:
        # constant speed, course = rate t
        np.testing.assert_allclose(np.gradient(tr["x"], t)[1:-1], U40 * np.cos(rate * t[1:-1]), atol=0.05 * U40)
        np.testing.assert_allclose(np.gradient(tr["y"], t)[1:-1], U40 * np.sin(rate * t[1:-1]), atol=0.05 * U40)
        np.testing.assert_allclose(tr["course"], rate * t)
    idx = np.arange(0, t.size, 37)
    chi = sea.mean_direction
    for i in idx:
        pts = np.array([[tr["x"][i], tr["y"][i], 0.0], [tr["x"][i], tr["y"][i], 1.2]])
        zeta, vel = sea.sample(t[i], pts)
        assert tr["elevation"][i] == pytest.approx(zeta[0, 0], abs=1e-11)
        assert tr["u"][i] == pytest.approx(vel[0, 1, 0] * math.cos(chi) + vel[0, 1, 1] * math.sin(chi), abs=1e-11)
        assert tr["w"][i] == pytest.approx(-vel[0, 1, 2], abs=1e-11)


# ---------------------------------------------------------------- bad inputs


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"heading": math.nan}, "heading"),
        ({"rng": 42}, "rng"),
        ({"rng": None}, "rng"),
        ({"n": 0}, "n"),
        ({"n": 2.5}, "n"),
        ({"n_components": 0}, "n_components"),
        ({"n_components": 10.0}, "n_components"),
        ({"spreading_s": 0.0}, "spreading_s"),
        ({"spreading_s": -2.0}, "spreading_s"),
        ({"spreading_s": math.nan}, "spreading_s"),
        ({"binning": "log"}, "binning"),
        ({"energy": 1.0}, "energy"),
    ],
)
def test_bad_inputs(upper4, kwargs, name):
    args = {"heading": 0.0, "rng": np.random.default_rng(0)} | kwargs
    with pytest.raises(ValueError, match=name):
        SpectralSea(upper4, **args)


def test_bad_spectrum():
    with pytest.raises(ValueError, match="spectrum"):
        SpectralSea("neumann", heading=0.0, rng=np.random.default_rng(0))  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"speed": -1.0}, "speed"),
        ({"speed": math.nan}, "speed"),
        ({"depth": -0.5}, "depth"),
        ({"heading_rate": math.inf}, "heading_rate"),
        ({"heading_rate": 5.0}, "heading_rate"),
        ({"craft": 1}, "craft"),
        ({"craft": -1}, "craft"),
        ({"duration": -1.0}, "duration"),
        ({"dt": 0.0}, "dt"),
        ({"dt": 100.0}, "duration / dt"),
    ],
)
def test_track_bad_inputs(upper4, kwargs, name):
    sea = SpectralSea(upper4, heading=0.0, rng=np.random.default_rng(0), n_components=20)
    args = {"duration": 10.0, "dt": 0.1, "speed": U40, "depth": 1.0} | kwargs
    duration, dt = args.pop("duration"), args.pop("dt")
    with pytest.raises(ValueError, match=name):
        sea.track(duration, dt, **args)
