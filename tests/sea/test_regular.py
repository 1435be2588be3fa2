"""Regular sea against the paper's "Sinusoidal Sea" eqs 1-10, coded directly.

Eq 8-10 geometry: the height sensor is the craft reference point, at the earth origin at t = 0 and
moving at U on course 0 (+x); foil i sits at body offsets (l_Xi forward, l_Yi starboard) from it and
at depth S_i below the mean surface, i.e. at NED (U t + l_Xi, l_Yi, S_i). U_EWi is read as the
orbital velocity component along the direction of wave travel (chi = pi - psi), W_EWi as the upward
component (the kernel returns NED, so W = -v_down).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hydrofoil_env.constants import KNOT, G
from hydrofoil_env.sea import MODE_COMPONENTS, RegularSea, components_point, encounter_frequency, sea_at

U40 = 40.0 * KNOT  # 20.5778 m/s
H, LAM = 1.524, 22.86  # the paper's 5 ft / 75 ft turning wave
FOILS = [(0.0, 0.0, 0.0), (-12.0, 0.0, 1.9), (6.5, -4.2, 1.9), (6.5, 4.2, 2.3), (-15.3, 3.1, 0.7), (3.0, -2.0, 5.0)]
TIMES = [0.0, 0.137, 1.0, 4.71, 17.3, 42.0]
HEADINGS_DEG = [0, 30, 60, 90, 120, 150, 180, 225, -45]


def paper_field(t, l_x, l_y, s, *, speed, heading, wave_height=H, wave_length=LAM):
    """Eqs 2, 3, 5, 6-10 exactly as printed: (Z_EW, U_EW, W_EW)."""
    c = math.sqrt(G * wave_length / (2.0 * math.pi))  # eq 2
    omega = 2.0 * math.pi * c / wave_length
    u_o = omega * wave_height / 2.0  # eq 3
    v_e = speed * math.cos(heading)  # eq 7
    theta = (2.0 * math.pi / wave_length) * ((c + v_e) * t + l_x * math.cos(heading) - l_y * math.sin(heading))
    decay = math.exp(-2.0 * math.pi * s / wave_length)  # eq 5
    return (
        (wave_height / 2.0) * math.sin(theta),  # eq 8 (eq 6 at the sensor)
        u_o * math.sin(theta) * decay,  # eq 9
        u_o * math.cos(theta) * decay,  # eq 10
    )


def core_field(view, t, x, y, z):
    """The craft core's path: sea_at on the SeaView (craft 0)."""
    return sea_at(*view, 0, t, x, y, z, 0.0, 0.0)


@pytest.mark.parametrize("heading_deg", HEADINGS_DEG)
@pytest.mark.parametrize("speed", [0.0, 5.0, U40])
def test_field_matches_eqs_6_to_10(heading_deg, speed):
    psi = math.radians(heading_deg)
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=psi)
    view = sea.core_view()
    chi = math.pi - psi
    scale_z, scale_v = sea.amplitude, sea.orbital_velocity
    for t in TIMES:
        for l_x, l_y, s in FOILS:
            x, y = speed * t + l_x, l_y
            z_ref, u_ref, w_ref = paper_field(t, l_x, l_y, s, speed=speed, heading=psi)
            zeta = core_field(view, t, x, y, 0.0)[0]
            _, vn, ve, vd = core_field(view, t, x, y, s)
            u_along = vn * math.cos(chi) + ve * math.sin(chi)
            u_cross = -vn * math.sin(chi) + ve * math.cos(chi)
            np.testing.assert_allclose(zeta, z_ref, rtol=1e-12, atol=1e-12 * scale_z)
            np.testing.assert_allclose(u_along, u_ref, rtol=1e-12, atol=1e-12 * scale_v)
            np.testing.assert_allclose(-vd, w_ref, rtol=1e-12, atol=1e-12 * scale_v)
            assert abs(u_cross) <= 1e-12 * scale_v


def test_eq1_at_the_sensor_and_eqs_3_4_at_a_fixed_point():
    """Fixed point (U = 0) at the origin: h = (H/2) sin(omega t), w = dh/dt = u_o cos, u = u_o sin."""
    sea = RegularSea(wave_height=2.0, wave_length=60.0, heading=0.3)
    omega, u_o = sea.omega, sea.orbital_velocity
    view = sea.core_view()
    for t in np.linspace(0.0, 3.0 * sea.period, 37):
        zeta, vn, ve, vd = core_field(view, t, 0.0, 0.0, 0.0)
        chi = sea.direction
        np.testing.assert_allclose(zeta, 1.0 * math.sin(omega * t), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(-vd, u_o * math.cos(omega * t), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(vn * math.cos(chi) + ve * math.sin(chi), u_o * math.sin(omega * t),
                                   rtol=1e-12, atol=1e-12)
        # eq 3: w is the time derivative of the elevation (central difference)
        e = 1e-5
        dz = (core_field(view, t + e, 0.0, 0.0, 0.0)[0] - core_field(view, t - e, 0.0, 0.0, 0.0)[0]) / (2 * e)
        assert dz == pytest.approx(-vd, abs=1e-8)


@pytest.mark.parametrize("lam", [10.0, 22.86, 75.0, 300.0])
def test_celerity_frequency_steepness(lam):
    h = lam / 20.0
    sea = RegularSea(wave_height=h, wave_length=lam, heading=0.0)
    assert sea.celerity == pytest.approx(math.sqrt(G * lam / (2.0 * math.pi)), rel=1e-15)  # eq 2
    assert sea.omega == pytest.approx(2.0 * math.pi * sea.celerity / lam, rel=1e-15)
    assert sea.omega**2 / G == pytest.approx(sea.wavenumber, rel=1e-14)  # deep-water dispersion
    assert sea.period == pytest.approx(lam / sea.celerity, rel=1e-14)
    assert sea.steepness == pytest.approx(1.0 / 20.0, rel=1e-15)
    assert sea.amplitude == 0.5 * h
    assert sea.orbital_velocity == pytest.approx(sea.omega * h / 2.0, rel=1e-15)


def test_paper_turning_wave_numbers():
    """physics.md 0: 5 ft / 75 ft wave: omega 1.642 rad/s, T 3.83 s, c 5.97 m/s; f_e at 40 kn."""
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=0.0)
    assert sea.omega == pytest.approx(1.642, abs=5e-4)
    assert sea.period == pytest.approx(3.83, abs=5e-3)
    assert sea.celerity == pytest.approx(5.97, abs=5e-3)
    fe = {d: abs(dataclasses.replace(sea, heading=math.radians(d)).encounter_frequency(U40)) / (2 * math.pi)
          for d in (0, 90, 180)}
    assert fe[0] == pytest.approx(1.16, abs=0.005)
    assert fe[90] == pytest.approx(0.26, abs=0.005)
    assert fe[180] == pytest.approx(0.64, abs=0.005)


@pytest.mark.parametrize("heading_deg", HEADINGS_DEG)
@pytest.mark.parametrize("speed", [0.0, 7.0, U40])
def test_encounter_frequency_eq6(heading_deg, speed):
    psi = math.radians(heading_deg)
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=psi)
    expected = (2.0 * math.pi / LAM) * (sea.celerity + speed * math.cos(psi))
    assert sea.encounter_frequency(speed) == pytest.approx(expected, rel=1e-14, abs=1e-14)
    # the same signed frequency as the encounter module's omega + omega^2 U cos(psi) / g
    ref = float(encounter_frequency(np.array([sea.omega]), speed, psi)[0])
    assert sea.encounter_frequency(speed) == pytest.approx(ref, rel=1e-13, abs=1e-13)


def test_encounter_frequency_sign_overtaking():
    follow = RegularSea(wave_height=H, wave_length=LAM, heading=math.pi)
    assert follow.encounter_frequency(U40) < 0.0  # U > C = 5.97 m/s: the craft overtakes the waves
    assert follow.encounter_frequency(1.0) > 0.0


@pytest.mark.parametrize("depth", [0.0, 0.5, 1.9, 5.0, 20.0])
def test_orbital_velocity_decay_eq5(depth):
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=0.7)
    assert sea.decay(depth) == pytest.approx(math.exp(-2.0 * math.pi * depth / LAM), rel=1e-15)
    view = sea.core_view()
    for t in (0.0, 0.4, 1.3, 2.2):
        _, n0, e0, d0 = core_field(view, t, 3.0, -1.0, 0.0)
        _, n1, e1, d1 = core_field(view, t, 3.0, -1.0, depth)
        speed_surface = math.sqrt(n0**2 + e0**2 + d0**2)
        speed_depth = math.sqrt(n1**2 + e1**2 + d1**2)
        assert speed_surface == pytest.approx(sea.orbital_velocity, rel=1e-14)  # circular orbit
        assert speed_depth / speed_surface == pytest.approx(sea.decay(depth), rel=1e-13)


def test_points_above_mean_surface_use_surface_kinematics():
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=0.0)
    view = sea.core_view()
    assert core_field(view, 1.1, 2.0, 0.0, -0.5) == core_field(view, 1.1, 2.0, 0.0, 0.0)


def test_heading_directions():
    """chi = pi - psi: head sea toward -x, psi = 90 deg toward +y (from port), following toward +x."""
    for psi_deg, kx_sign, ky_sign in ((0, -1, 0), (90, 0, 1), (180, 1, 0), (-90, 0, -1)):
        sea = RegularSea(wave_height=H, wave_length=LAM, heading=math.radians(psi_deg))
        _, _, kx, ky, _ = sea.component_arrays()
        k = sea.wavenumber
        assert kx[0, 0] == pytest.approx(kx_sign * k, abs=1e-12)
        assert ky[0, 0] == pytest.approx(ky_sign * k, abs=1e-12)
    beam = RegularSea(wave_height=H, wave_length=LAM, heading=0.5 * math.pi)
    # a starboard foil (l_Y > 0) meets the crest later (eq 8's - l_Y sin psi): same as the paper
    z_port = paper_field(0.3, 0.0, -3.0, 0.0, speed=0.0, heading=0.5 * math.pi)[0]
    assert core_field(beam.core_view(), 0.3, 0.0, -3.0, 0.0)[0] == pytest.approx(z_port, abs=1e-13)


def test_phase_parameter():
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=0.0, phase=0.8)
    we = sea.encounter_frequency(U40)
    tr = sea.track(5.0, 0.01, speed=U40, depth=0.0)
    np.testing.assert_allclose(tr["elevation"], sea.amplitude * np.sin(we * tr["t"] + 0.8), atol=1e-12)


@pytest.mark.parametrize("heading_deg", [0, 60, 180])
def test_track_is_eq6_and_eqs_9_10_at_the_sensor(heading_deg):
    psi = math.radians(heading_deg)
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=psi)
    depth = 1.9
    tr = sea.track(30.0, 0.01, speed=U40, depth=depth)
    assert tr["t"].shape == (3000,) and tr["t"][0] == 0.0 and tr["t"][1] == pytest.approx(0.01)
    we = sea.encounter_frequency(U40)
    u_d = sea.orbital_velocity * sea.decay(depth)
    np.testing.assert_allclose(tr["x"], U40 * tr["t"], rtol=1e-15)
    np.testing.assert_allclose(tr["elevation"], sea.amplitude * np.sin(we * tr["t"]), atol=1e-11)
    np.testing.assert_allclose(tr["u"], u_d * np.sin(we * tr["t"]), atol=1e-11)
    np.testing.assert_allclose(tr["w"], u_d * np.cos(we * tr["t"]), atol=1e-11)


def test_core_view_shape_and_mode():
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=0.4, n=3)
    view = sea.core_view()
    assert view.mode == MODE_COMPONENTS
    for arr in (view.amp, view.omega, view.kx, view.ky, view.phase):
        assert arr.shape == (3, 1) and arr.dtype == np.float64
    assert np.all(view.amp == sea.amplitude)
    # the contract kernel and the dispatch kernel agree
    a = components_point(view.amp[2], view.omega[2], view.kx[2], view.ky[2], view.phase[2], 1.2, 3.0, 4.0, 1.0)
    assert a == sea_at(*view, 2, 1.2, 3.0, 4.0, 1.0, 0.0, 0.0)
    zeta, vel = sea.sample(1.2, np.array([[3.0, 4.0, 1.0]]))
    assert zeta.shape == (3, 1) and vel.shape == (3, 1, 3)
    assert zeta[2, 0] == a[0] and tuple(vel[2, 0]) == a[1:]


def test_frozen():
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=0.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sea.wave_height = 2.0  # type: ignore[misc]
    assert sea.kind == "regular"


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"wave_height": 0.0}, "wave_height"),
        ({"wave_height": -1.0}, "wave_height"),
        ({"wave_height": math.nan}, "wave_height"),
        ({"wave_height": math.inf}, "wave_height"),
        ({"wave_length": 0.0}, "wave_length"),
        ({"wave_length": -5.0}, "wave_length"),
        ({"wave_length": math.nan}, "wave_length"),
        ({"wave_height": 4.0, "wave_length": 22.86}, "wave_height / wave_length"),
        ({"heading": math.nan}, "heading"),
        ({"heading": "head"}, "heading"),
        ({"n": 0}, "n"),
        ({"n": 1.5}, "n"),
        ({"n": True}, "n"),
        ({"phase": math.inf}, "phase"),
    ],
)
def test_bad_inputs(kwargs, name):
    args = {"wave_height": H, "wave_length": LAM, "heading": 0.0} | kwargs
    with pytest.raises(ValueError, match=name):
        RegularSea(**args)


def test_breaking_limit_is_inclusive():
    RegularSea(wave_height=1.0, wave_length=7.0, heading=0.0)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"speed": -1.0}, "speed"),
        ({"depth": -0.1}, "depth"),
        ({"depth": math.nan}, "depth"),
        ({"duration": 0.0}, "duration"),
        ({"dt": 0.0}, "dt"),
        ({"dt": math.inf}, "dt"),
    ],
)
def test_track_bad_inputs(kwargs, name):
    sea = RegularSea(wave_height=H, wave_length=LAM, heading=0.0)
    args = {"duration": 10.0, "dt": 0.1, "speed": U40, "depth": 1.0} | kwargs
    duration, dt = args.pop("duration"), args.pop("dt")
    with pytest.raises(ValueError, match=name):
        sea.track(duration, dt, **args)
    with pytest.raises(ValueError, match="depth"):
        sea.decay(-1.0)
    with pytest.raises(ValueError, match="speed"):
        sea.encounter_frequency(math.nan)
