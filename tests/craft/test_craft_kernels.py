"""Kernels: the inlined sea sampler equals sea_at; sign conventions; thrust, servos, sensors."""

import numpy as np
import pytest
from numba import njit

from hydrofoil_env.constants import DEG, KNOT
from hydrofoil_env.craft import build_model, ref70
from hydrofoil_env.craft.actuators import servo_rate, servo_saturated
from hydrofoil_env.craft.dynamics import sea_point, sea_sample
from hydrofoil_env.craft.foils import depth_factor, froude_ratio
from hydrofoil_env.craft.layout import D_SENS, D_TAU_FOIL, D_TAU_STRUT, I_DELTA, IP, IQ, IR, ITHETA
from hydrofoil_env.craft.propulsion import thrust
from hydrofoil_env.craft.sensors import SensorFilter, sensor_index
from hydrofoil_env.sea.core_view import MODE_TABLE, SeaView, calm_view, components_view
from hydrofoil_env.sim import CoreState, evaluate, trim


@njit(cache=True)
def _both(sea, pts, t):
    out = np.empty((pts.shape[0], 2, 4))
    for k in range(pts.shape[0]):
        i = int(pts[k, 5])
        a = sea_sample(sea, i, t, pts[k, 0], pts[k, 1], pts[k, 2], pts[k, 3], pts[k, 4])
        b = sea_point(sea, i, t, pts[k, 0], pts[k, 1], pts[k, 2], pts[k, 3], pts[k, 4])
        for j in range(4):
            out[k, 0, j] = a[j]
            out[k, 1, j] = b[j]
    return out


def _points(rng, n):
    p = np.column_stack([rng.uniform(-50, 50, 40), rng.uniform(-20, 20, 40), rng.uniform(-2, 8, 40),
                         rng.uniform(-10, 10, 40), rng.uniform(-3, 3, 40), rng.integers(0, n, 40)])
    return p.astype(float)


def test_inlined_sea_sampler_equals_sea_at_bitwise():
    rng = np.random.default_rng(3)
    n = 3
    for nc in (1, 5, 25, 200):
        w = rng.uniform(0.4, 3.0, (n, nc))
        k = w**2 / 9.80665
        chi = rng.uniform(0, 2 * np.pi, (n, nc))
        amp = rng.uniform(0.0, 0.3, (n, nc))
        amp[0, 0] = 0.0
        comp = components_view(amp, w, k * np.cos(chi), k * np.sin(chi), rng.uniform(0, 6, (n, nc)))
        for t in (0.0, 3.7, 123.4):
            out = _both(comp, _points(rng, n), t)
            if nc < 8:  # the exact loop: bit for bit
                assert np.array_equal(out[:, 0], out[:, 1])
            else:  # the sea package's vectorised row kernel: to rounding
                scale = np.abs(out[:, 1]).max() + 1e-300
                assert np.abs(out[:, 0] - out[:, 1]).max() < 1e-12 * scale * np.sqrt(nc)
    # table mode
    L = 500
    z1 = np.zeros(n)
    tab = SeaView(MODE_TABLE, np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0)),
                  np.zeros((n, 0)), rng.standard_normal((n, L, 3)), z1 - 1.0, 0.02, rng.uniform(0, 0.5, n),
                  rng.uniform(0, 0.05, n), rng.uniform(-0.01, 0.01, n), np.cos(z1 + 3.0), np.sin(z1 + 3.0),
                  rng.uniform(0.05, 0.3, n), z1 + 1.9)
    for t in (-5.0, 0.0, 2.345, 8.0, 50.0):
        out = _both(tab, _points(rng, n), t)
        assert np.array_equal(out[:, 0], out[:, 1])
    out = _both(calm_view(2), _points(rng, 2), 1.0)
    assert np.all(out == 0.0)


@pytest.fixture(scope="module")
def setup():
    m = build_model(ref70())
    return m, trim(m)


def _forces(m, tr, dx=None, cmd=None):
    x = tr.state.x.copy()
    for j, v in (dx or {}).items():
        x[0, j] += v
    _, d = evaluate(m, CoreState(x, tr.state.aux), tr.command if cmd is None else cmd, calm_view(1))
    return d[0]


def test_sign_conventions(setup):
    m, tr = setup
    base = _forces(m, tr)
    # flap + = trailing edge down = more lift (more negative body Z) on each foil
    for a in range(3):
        d = _forces(m, tr, {I_DELTA + a: 1 * DEG})
        assert d[D_TAU_FOIL + 2] < base[D_TAU_FOIL + 2] - 1e4
    # port flap down lifts the port side: roll to starboard (K > 0)
    assert _forces(m, tr, {I_DELTA: 1 * DEG})[D_TAU_FOIL + 3] > 1e4
    # theta + = bow up increases the angle of attack: more lift
    assert _forces(m, tr, {ITHETA: 0.5 * DEG, 8: 20.578 * np.sin(0.5 * DEG)})[D_TAU_FOIL + 2] < base[D_TAU_FOIL + 2]
    # rudder + = positive (bow-to-starboard) yaw moment from the aft strut, side force to port
    d = _forces(m, tr, {I_DELTA + 3: 2 * DEG})
    assert d[D_TAU_STRUT + 5] > 1e4 and d[D_TAU_STRUT + 1] < 0
    # sensors at trim: gyros zero, accelerometers zero, bow sensor 4.3 m above the water, speed log U
    s = base[D_SENS:D_SENS + 11]
    np.testing.assert_allclose(s[:9], 0.0, atol=1e-8)
    assert s[sensor_index("bow_height")] == pytest.approx(4.3)
    assert s[sensor_index("speed")] == pytest.approx(tr.speed)


def test_accelerometers_see_rotation(setup):
    m, tr = setup
    # pitch rate q with u: centripetal/transport terms; a pure pitch acceleration shows at the stations
    x = tr.state.x.copy()
    x[0, IQ] = 0.1
    xd, d = evaluate(m, CoreState(x, tr.state.aux), tr.command, calm_view(1))
    qdot = xd[0, 10]
    fwd, aft = d[0, D_SENS + 7], d[0, D_SENS + 8]
    # difference between the +9 m and -9 m stations = 18 m * qdot (vertical, + up)
    assert fwd - aft == pytest.approx(18.0 * qdot, rel=1e-9)
    assert np.isfinite(d[0, D_SENS + IP - 9:D_SENS + IR - 9 + 1]).all()


def test_free_surface_factor():
    assert depth_factor(1.0, 1.0, 1e6, 9.80665, False) == pytest.approx(17 / 18)
    assert depth_factor(1e-3, 1.0, 1e6, 9.80665, False) == pytest.approx(0.5, abs=1e-3)
    assert depth_factor(4.0, 1.0, 1e6, 9.80665, False) == pytest.approx(0.996, abs=1e-3)
    # Hough & Moran fit within 0.02 of the table at and above Fn = 2
    for fn, k in ((2.0, 0.62), (2.5, 0.65), (4.0, 0.76), (6.0, 0.85), (8.0, 0.90), (10.0, 0.91), (25.0, 0.92)):
        assert froude_ratio(fn) * 17 / 18 == pytest.approx(k, abs=0.02)
    assert froude_ratio(0.0) == 1.0


def test_thrust_curves():
    ud = 40 * KNOT
    assert thrust(1.0, ud, 62e3, ud, 0.4, False) == pytest.approx(62e3)
    assert thrust(0.5, ud, 62e3, ud, 0.4, False) == pytest.approx(31e3)
    assert thrust(1.0, 0.0, 62e3, ud, 0.4, False) == pytest.approx(62e3 * 1.4)
    assert thrust(1.0, ud, 62e3, ud, 0.4, True) == pytest.approx(62e3)
    over = 100 / 70 * ud
    assert thrust(1.0, over, 62e3, ud, 0.4, True) / thrust(1.0, over, 62e3, ud, 0.4, False) == pytest.approx(
        1.15, abs=0.005)
    assert thrust(2.0, ud, 62e3, ud, 0.4, False) == thrust(1.0, ud, 62e3, ud, 0.4, False)


def test_servo_limits():
    lim, rate, tau = 15 * DEG, 40 * DEG, 0.04
    assert servo_rate(1 * DEG, 0.0, tau, rate, lim) == pytest.approx(1 * DEG / tau)
    assert servo_rate(1.0, 0.0, tau, rate, lim) == pytest.approx(rate)
    assert servo_rate(1.0, lim, tau, rate, lim) == 0.0
    assert servo_saturated(1.0, 0.0, tau, rate, lim) == 1.0
    assert servo_saturated(0.1 * DEG, 0.0, tau, rate, lim) == 0.0


def test_sensor_noise_is_seeded_and_lagged():
    import dataclasses

    p = ref70()
    p = dataclasses.replace(p, sensors=dataclasses.replace(p.sensors, height_noise=0.03, lag=0.1))
    m = build_model(p)
    clean = np.zeros((2, 11))
    keys = np.array([3, 4], dtype=np.uint64)
    a = SensorFilter(m, keys, 0.01)
    b = SensorFilter(m, keys, 0.01)
    ya = np.array([a(clean + 1.0)[:, 9] for _ in range(200)])
    yb = np.array([b(clean + 1.0)[:, 9] for _ in range(200)])
    assert np.array_equal(ya, yb)
    assert ya.std() > 0.01
    assert not np.array_equal(ya[:, 0], ya[:, 1])  # rows have their own keys
    c = SensorFilter(m, None, 0.01)
    c(clean)
    y = c(clean + 1.0)
    assert y[0, 0] == pytest.approx(1 - np.exp(-0.1), rel=1e-9)
