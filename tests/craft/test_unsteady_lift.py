"""Unsteady lift option ``"sears"``: the flying kernel's gust response against the exact Sears function;
``"theodorsen_sears"``: its motion response against Theodorsen's C(k) and its gust response against Sears;
the downwash transport delay (``downwash_delay``) against exp(-i omega l / U); the wave inertia force
(``wave_inertia``) against the added mass times the exact orbital acceleration.

Phase reference: the model samples the sea at each strip's quarter-chord point, so its input is the
gust there, which leads Sears' mid-chord gust by k/2; the target is S(k) exp(-i k / 2), time factor
exp(i omega t), k = omega c / (2 U). In the kernel the orbital velocity enters only through the
strip's velocity through the water, ``vz = w + ... - (R02 vn + R12 ve + R22 vd)``: a uniform
vertical gust at the strip point and a body heave velocity w are the same input, so the gust is
applied as a harmonic w with everything else held at trim (the craft's own response is not
integrated). Front-foil strips are checked (the rear ones also see the front's lift through the
downwash).
"""

import dataclasses

import numpy as np
import pytest
from scipy.special import hankel2, j0, j1

from hydrofoil_env.craft import build_model, ref70
from hydrofoil_env.craft.layout import D_STRIP_H, D_TAU_FOIL, I_DELTA, I_LIFT, IQ, IW
from hydrofoil_env.craft.model import P_DW_LENGTH, S_CHORD, S_FRONT, S_MA, S_REAR
from hydrofoil_env.craft.params import HydroParams
from hydrofoil_env.craft.unsteady import (
    WAVE_INERTIA_DELTA,
    delay_response,
    sears_fit_response,
    theodorsen_fit_response,
    wave_inertia_response,
)
from hydrofoil_env.sea.core_view import MODE_TABLE, SeaView, calm_view
from hydrofoil_env.sim import CoreState, evaluate, trim
from hydrofoil_env.sim.state import layout
from hydrofoil_env.sim.trim import _with_lift, jacobians

K = np.geomspace(0.02, 1.0, 40)


def theodorsen(k: np.ndarray) -> np.ndarray:
    """Exact Theodorsen function C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind)."""
    return hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))


def sears(k: np.ndarray) -> np.ndarray:
    """Exact Sears function, mid-chord reference: S = [J0(k) - i J1(k)] C(k) + i J1(k), C = Theodorsen."""
    return (j0(k) - 1j * j1(k)) * theodorsen(k) + 1j * j1(k)


def _err(h: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    """(max |magnitude error| [dB], max |phase error| [deg])."""
    return (float(np.abs(20 * np.log10(np.abs(h) / np.abs(target))).max()),
            float(np.abs(np.degrees(np.angle(h / target))).max()))


QS = {"downwash_delay": False, "wave_inertia": False}
"""The quasi-steady foil model each option is checked against (the delay and the inertia are on by default)."""


def _qs_params(**kw):
    """REF-70 with the quasi-steady foil model plus the options ``kw``."""
    return dataclasses.replace(ref70(), hydro=HydroParams(**{**QS, **kw}))


def _qs_model(**kw):
    return build_model(_qs_params(**kw))


def _hydro_model(**kw):
    m = _qs_model(**kw)
    return m, trim(m)


def _assert_trim_at_rest(m, tr, trq, states: slice, atol: float = 1e-12) -> None:
    """Trim of ``m`` has the quasi-steady trim's commands and its option states ``states`` at rest."""
    np.testing.assert_allclose(tr.command, trq.command, atol=atol)
    xd, _ = evaluate(m, tr.state, tr.command, calm_view(1))
    assert np.abs(xd[0, states]).max() < atol


@pytest.fixture(scope="module")
def craft():
    m = _qs_model(unsteady_lift="sears")
    mq = _qs_model()
    return m, trim(m), mq, trim(mq)


def test_option_validation():
    assert HydroParams().lift_model == "quasi_steady"
    assert HydroParams(lift_lag_chords=2.0).lift_model == "lag"
    assert HydroParams(unsteady_lift="lag", lift_lag_chords=2.0).lift_model == "lag"
    assert HydroParams(unsteady_lift="sears").lift_model == "sears"
    with pytest.raises(ValueError, match="HydroParams.unsteady_lift must be one of"):
        HydroParams(unsteady_lift="wagner")
    with pytest.raises(ValueError, match="lift_lag_chords > 0"):
        HydroParams(unsteady_lift="lag")
    with pytest.raises(ValueError, match="lift_lag_chords"):
        HydroParams(unsteady_lift="sears", lift_lag_chords=2.0)


def test_fit_coefficients_match_sears_at_the_quarter_chord():
    mag, ph = _err(sears_fit_response(K), sears(K) * np.exp(-0.5j * K))
    assert mag < 0.88 and ph < 3.0


def test_kernel_gust_response_matches_sears(craft):
    """Small-signal: the kernel's own Jacobians (lift states, w -> strip C_L) give the transfer function."""
    m, tr, mq, trq = craft
    ns = m.strip.shape[0]
    lift = layout(m).lift
    assert lift == slice(I_LIFT, I_LIFT + 2 * ns)
    a, _, gx, _ = jacobians(m, tr)
    _, _, gq, _ = jacobians(mq, trq)
    u = tr.speed
    front = np.flatnonzero(m.strip[:, S_FRONT] > 0.5)
    for j in front:
        row = D_STRIP_H + ns + j
        w = 2 * u * K / m.strip[j, S_CHORD]
        h = np.array([gx[row, IW] + gx[row, lift] @ np.linalg.solve(1j * wk * np.eye(2 * ns) - a[lift, lift],
                                                                    a[lift, IW]) for wk in w]) / gq[row, IW]
        mag, ph = _err(h, sears(K) * np.exp(-0.5j * K))
        assert mag < 1.0 and ph < 5.0, (j, mag, ph)
        assert abs(h[0] - sears_fit_response(K[0])) < 1e-5  # the kernel realises the fit


def test_time_domain_gust_response_at_k_0_3(craft):
    """Nonlinear kernel, RK4 on the lift states, a 0.5-deg harmonic gust at k = 0.3: the same 1 dB / 5 deg."""
    m, tr, mq, _ = craft
    ns = m.strip.shape[0]
    j = int(np.flatnonzero(m.strip[:, S_FRONT] > 0.5)[ns // 4])
    u = tr.speed
    k = 0.3
    c = m.strip[j, S_CHORD]
    omega = 2 * u * k / c
    amp = u * np.tan(0.5 * np.pi / 180)
    period = 2 * np.pi / omega
    n_per = 48
    dt = period / n_per
    n_steps = int(np.ceil(500.0 * c / (2 * u) / period)) * n_per + n_per  # 500 semichords of transient + 1 period
    sea = calm_view(1)
    lift = layout(m).lift
    x0 = tr.state.x.copy()

    def f(t: float, z: np.ndarray, model=m) -> tuple[np.ndarray, float]:
        x = x0.copy()
        x[0, lift] = z
        x[0, IW] = amp * np.sin(omega * t)
        xd, d = evaluate(model, CoreState(x, tr.state.aux), tr.command, sea)
        return xd[0, lift], d[0, D_STRIP_H + ns + j]

    z = x0[0, lift].copy()
    cls, clq, ts = [], [], []
    for s in range(n_steps):
        t = s * dt
        k1, cl = f(t, z)
        if s >= n_steps - n_per:
            cls.append(cl)
            ts.append(t)
            xq = x0[:, :layout(mq).n_state].copy()
            xq[0, IW] = amp * np.sin(omega * t)
            clq.append(evaluate(mq, CoreState(xq, tr.state.aux), tr.command, sea)[1][0, D_STRIP_H + ns + j])
        k2, _ = f(t + dt / 2, z + dt / 2 * k1)
        k3, _ = f(t + dt / 2, z + dt / 2 * k2)
        k4, _ = f(t + dt, z + dt * k3)
        z = z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    e = np.exp(-1j * omega * np.array(ts))
    h = np.sum(np.array(cls) * e) / np.sum(np.array(clq) * e)
    mag, ph = _err(np.array([h]), sears(np.array([k])) * np.exp(-0.5j * k))
    assert mag < 1.0 and ph < 5.0, (mag, ph)


def test_steady_angle_gives_the_quasi_steady_lift(craft):
    """Filter states at rest at a non-trim state (heave and pitch rate, flap offset): C_L and forces as quasi-steady."""
    m, tr, mq, _ = craft
    ns = m.strip.shape[0]
    x = tr.state.x.copy()
    x[0, IW] += 0.4
    x[0, IQ] += 0.02
    x[0, I_DELTA:I_DELTA + 3] += 0.03
    sea = calm_view(1)
    st = _with_lift(m, CoreState(x, tr.state.aux), tr.command, sea)
    xd, d = evaluate(m, st, tr.command, sea)
    xdq, dq = evaluate(mq, CoreState(x[:, :layout(mq).n_state], tr.state.aux), tr.command, sea)
    assert np.abs(xd[0, layout(m).lift]).max() < 1e-12
    np.testing.assert_allclose(d[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns], dq[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns],
                               rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(xd[0, 6:12], xdq[0, 6:12], rtol=1e-12, atol=1e-12)


def test_trim_is_unchanged(craft):
    m, tr, _, trq = craft
    _assert_trim_at_rest(m, tr, trq, layout(m).lift)
    assert tr.pitch == trq.pitch and tr.residual < 1e-12
    tp = trim(m, solve="pitch")
    tpq = trim(_qs_model(), solve="pitch")
    assert abs(tp.pitch - tpq.pitch) < 1e-12


def test_limits_still_cap_the_lift(craft):
    """Far-off filter states: every strip's |C_L| stays within cl_max, and a strip out of the water lifts nothing."""
    m, tr, _, _ = craft
    ns = m.strip.shape[0]
    x = tr.state.x.copy()
    x[0, layout(m).lift] = 0.6  # rad
    _, d = evaluate(m, CoreState(x, tr.state.aux), tr.command, calm_view(1))
    assert np.abs(d[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns]).max() <= HydroParams().cl_max
    x[0, 2] -= 5.0  # craft 5 m higher: foils out of the water
    _, d = evaluate(m, CoreState(x, tr.state.aux), tr.command, calm_view(1))
    h = d[0, D_STRIP_H:D_STRIP_H + ns]
    assert (h <= 0).all() and (d[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns] == 0.0).all()


def test_craft_file_key():
    from hydrofoil_env.craft import craft_file as cf

    base = cf.shipped_craft_path("ref70").read_text(encoding="utf-8")
    line = next(s for s in base.splitlines() if s.startswith("unsteady_lift = "))
    assert cf.parse_craft(base.replace(line, 'unsteady_lift = "sears"')).hydro.lift_model == "sears"
    assert cf.parse_craft(base.replace(line + "\n", "")).hydro.unsteady_lift == "quasi_steady"  # older files
    sears = dataclasses.replace(ref70(), hydro=HydroParams(unsteady_lift="sears", downwash_delay=True))
    assert cf.parse_craft(cf.dump_craft(sears)) == sears
    assert not cf.parse_craft(base.replace("downwash_delay = true", "downwash_delay = false")).hydro.downwash_delay
    assert cf.parse_craft(base.replace("downwash_delay = true", "#")).hydro.downwash_delay  # older files: the default
    with pytest.raises(cf.CraftFileError, match=r"\[hydro\] downwash_delay must be true or false, got 1"):
        cf.parse_craft(base.replace("downwash_delay = true", "downwash_delay = 1"))
    full = dataclasses.replace(ref70(), hydro=HydroParams(unsteady_lift="theodorsen_sears", downwash_delay=True,
                                                          wave_inertia=True))
    assert cf.parse_craft(cf.dump_craft(full)) == full
    assert not cf.parse_craft(base.replace("wave_inertia = true", "wave_inertia = false")).hydro.wave_inertia
    assert cf.parse_craft(base.replace("wave_inertia = true", "#")).hydro.wave_inertia  # older files: the default
    with pytest.raises(cf.CraftFileError, match=r"\[hydro\] wave_inertia must be true or false, got 'yes'"):
        cf.parse_craft(base.replace("wave_inertia = true", 'wave_inertia = "yes"'))
    cases = [('unsteady_lift = "wagner"', "[hydro] unsteady_lift must be one of 'quasi_steady', 'lag', 'sears', "
                                          "'theodorsen_sears', got 'wagner'"),
             ('unsteady_lift = "theodorsen_sears"\nlift_lag_chords = 2.0',
              "[hydro] unsteady_lift = 'theodorsen_sears' replaces the lag: lift_lag_chords must be 0 chords, got 2.0"),
             ('unsteady_lift = "lag"', "[hydro] unsteady_lift = 'lag' needs lift_lag_chords > 0 chords"),
             ('unsteady_lift = "sears"\nlift_lag_chords = 2.0', "[hydro] unsteady_lift = 'sears' replaces the lag: "
                                                                "lift_lag_chords must be 0 chords, got 2.0")]
    for new, msg in cases:
        text = base.replace(line, new)
        if "lift_lag_chords = 2.0" in new:
            text = text.replace("lift_lag_chords = 0.0", "#", 1)
        with pytest.raises(cf.CraftFileError) as info:
            cf.parse_craft(text, "bad.toml")
        assert msg in str(info.value), str(info.value)


# ---- downwash transport delay (HydroParams.downwash_delay) --------------------------------------------------


@pytest.fixture(scope="module")
def delayed():
    m = _qs_model(downwash_delay=True)
    return m, trim(m)


def test_delay_fit_is_a_delay():
    wt = np.linspace(0.01, 5.5, 200)
    h = delay_response(wt)
    assert np.abs(np.abs(h) - 1.0).max() < 1e-12
    assert np.abs(np.degrees(np.angle(h * np.exp(1j * wt)))).max() < 5.0


def test_kernel_downwash_delay_matches_transport_time(delayed):
    """Rear-strip C_L per symmetric front-flap motion (front lift -> downwash) against exp(-i omega l / U)."""
    m, tr = delayed
    mq = _qs_model()
    trq = trim(mq)
    ns = m.strip.shape[0]
    lay = layout(m)
    assert lay.delay == slice(I_LIFT + ns, I_LIFT + ns + 4) and lay.n_state == I_LIFT + ns + 4
    a, _, gx, _ = jacobians(m, tr)
    _, _, gq, _ = jacobians(mq, trq)
    tau = m.scal[P_DW_LENGTH] / tr.speed
    assert 0.6 < tau < 0.8  # 14.5 m at 40 kn
    flap = [I_DELTA, I_DELTA + 1]
    dl = lay.delay
    wt = np.linspace(0.02, 5.5, 120)
    for j in np.flatnonzero(m.strip[:, S_REAR] > 0.5):
        row = D_STRIP_H + ns + j
        qs = gq[row, flap].sum()
        assert abs(qs) > 1e-3  # the rear strip feels the front flap through the downwash
        h = np.array([gx[row, flap].sum() + gx[row, dl] @ np.linalg.solve(1j * w / tau * np.eye(4) - a[dl, dl],
                                                                          a[dl, flap].sum(axis=1)) for w in wt]) / qs
        mag, ph = _err(h, np.exp(-1j * wt))
        assert mag < 0.01 and ph < 5.0, (j, mag, ph)


def test_delay_trim_is_unchanged(delayed):
    m, tr = delayed
    trq = trim(_qs_model())
    _assert_trim_at_rest(m, tr, trq, layout(m).delay)
    _assert_trim_at_rest(*_hydro_model(downwash_delay=True, unsteady_lift="sears"), trq, slice(I_LIFT, None))
    _assert_trim_at_rest(*_hydro_model(downwash_delay=True, lift_lag_chords=2.0), trq, slice(I_LIFT, None), 1e-9)


# ---- Sears on the gust, Theodorsen on the motion (unsteady_lift="theodorsen_sears") ----------------------------


@pytest.fixture(scope="module")
def split():
    return _hydro_model(unsteady_lift="theodorsen_sears")


def gust_sea(omega: float, amp: float, t_end: float) -> SeaView:
    """A uniform vertical gust w = amp sin(omega t) [m/s] (up) at every point (a mode-1 table, no delays)."""
    dt = 2 * np.pi / omega / 400
    t = np.arange(int(t_end / dt) + 2) * dt
    table = np.zeros((1, t.size, 3))
    table[0, :, 2] = amp * np.sin(omega * t)
    z, e = np.zeros(1), np.zeros((1, 0))
    return SeaView(MODE_TABLE, e, e, e, e, e, table, z, dt, z, z, z, z + 1.0, z, z, z)


def harmonic_ratio(m, tr, mq, states: slice, channel: int, omega: float, dt: float, settle_s: float,
                   amp: float = 0.2) -> complex:
    """Fundamental of ``channel`` (diag) of ``m`` over its quasi-steady twin ``mq`` in the uniform gust.

    RK4 (step about ``dt``, shortened to a whole number per period) on ``states`` only, every other state
    held at trim; the samples of the last period after ``settle_s`` seconds. Returns the complex ratio
    (time factor exp(i omega t)).
    """
    period = 2 * np.pi / omega
    n_per = int(np.ceil(period / dt))
    dt = period / n_per
    n_steps = int(np.ceil(settle_s / period)) * n_per + n_per
    sea = gust_sea(omega, amp, n_steps * dt + 1.0)
    x0 = tr.state.x.copy()
    xq = x0[:, :layout(mq).n_state].copy()

    def f(t, z):
        x = x0.copy()
        x[0, states] = z
        xd, d = evaluate(m, CoreState(x, tr.state.aux), tr.command, sea, t)
        return xd[0, states], d[0, channel]

    z = x0[0, states].copy()
    out, ref, ts = [], [], []
    for s in range(n_steps):
        t = s * dt
        k1, y = f(t, z)
        if s >= n_steps - n_per:
            out.append(y)
            ref.append(evaluate(mq, CoreState(xq, tr.state.aux), tr.command, sea, t)[1][0, channel])
            ts.append(t)
        k2, _ = f(t + dt / 2, z + dt / 2 * k1)
        k3, _ = f(t + dt / 2, z + dt / 2 * k2)
        k4, _ = f(t + dt, z + dt * k3)
        z = z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    e = np.exp(-1j * omega * np.array(ts))
    return complex(np.sum(np.array(out) * e) / np.sum(np.array(ref) * e))


def test_theodorsen_fit_matches_the_exact_function():
    mag, ph = _err(theodorsen_fit_response(K), theodorsen(K))
    assert mag < 0.2 and ph < 1.4, (mag, ph)


def test_split_motion_response_matches_theodorsen(split):
    """Small-signal plunge (body w -> strip C_L, the kernel's Jacobians): Theodorsen's C(k), not Sears."""
    m, tr = split
    mq = _qs_model()
    ns = m.strip.shape[0]
    lift = layout(m).lift
    assert lift == slice(I_LIFT, I_LIFT + 4 * ns)
    a, _, gx, _ = jacobians(m, tr)
    _, _, gq, _ = jacobians(mq, trim(mq))
    for j in np.flatnonzero(m.strip[:, S_FRONT] > 0.5):
        row = D_STRIP_H + ns + j
        w = 2 * tr.speed * K / m.strip[j, S_CHORD]
        h = np.array([gx[row, IW] + gx[row, lift] @ np.linalg.solve(1j * wk * np.eye(4 * ns) - a[lift, lift],
                                                                    a[lift, IW]) for wk in w]) / gq[row, IW]
        mag, ph = _err(h, theodorsen(K))
        assert mag < 1.0 and ph < 5.0, (j, mag, ph)
        assert _err(h, sears(K))[0] > 2.0  # the motion is not filtered as a gust (2.4 dB apart at k = 1)


@pytest.mark.parametrize("k", [0.05, 0.3, 1.0])
def test_split_gust_response_matches_sears(split, k):
    """Nonlinear kernel in a uniform harmonic orbital gust (0.2 m/s), RK4 on the lift states: Sears' function."""
    m, tr = split
    mq = _qs_model()
    ns = m.strip.shape[0]
    j = int(np.flatnonzero(m.strip[:, S_FRONT] > 0.5)[ns // 4])
    c = m.strip[j, S_CHORD]
    omega = 2 * tr.speed * k / c
    h = harmonic_ratio(m, tr, mq, layout(m).lift, D_STRIP_H + ns + j, omega, dt=min(0.01, np.pi / omega / 24),
                       settle_s=500 * c / (2 * tr.speed))
    mag, ph = _err(np.array([h]), sears(np.array([k])) * np.exp(-0.5j * k))
    assert mag < 1.0 and ph < 5.0, (k, mag, ph)


def test_split_trim_and_steady_state_are_quasi_steady(split):
    m, tr = split
    _assert_trim_at_rest(m, tr, trim(_qs_model()), slice(I_LIFT, None))
    x = tr.state.x.copy()  # a steady non-trim state: the filters at rest give the quasi-steady forces
    x[0, IW] += 0.4
    x[0, I_DELTA:I_DELTA + 3] += 0.03
    sea = calm_view(1)
    st = _with_lift(m, CoreState(x, tr.state.aux), tr.command, sea)
    xd, d = evaluate(m, st, tr.command, sea)
    mq = _qs_model()
    xdq, dq = evaluate(mq, CoreState(x[:, :layout(mq).n_state], tr.state.aux), tr.command, sea)
    assert np.abs(xd[0, layout(m).lift]).max() < 1e-12
    np.testing.assert_allclose(xd[0, 6:12], xdq[0, 6:12], rtol=1e-12, atol=1e-12)


# ---- wave inertia (HydroParams.wave_inertia) --------------------------------------------------------------------


@pytest.fixture(scope="module")
def inertia():
    return _hydro_model(wave_inertia=True)


def test_inertia_difference_design():
    f = np.linspace(0.02, 1.3, 100) * 2 * np.pi
    mag, ph = _err(wave_inertia_response(f), 1j * f)
    assert mag < 0.001 and ph < 0.5


@pytest.mark.parametrize("f_hz", [0.1, 0.4, 1.0, 1.3])
def test_inertia_force_is_added_mass_times_gust_acceleration(inertia, f_hz):
    """Foil Z force with the option over without, in a uniform gust w = a sin(omega t) (shaped-noise table
    mode, sampled point by point): 1 + sum(m_a) d(w_n)/dt / Z_qs (w_n = -w at level trim), to 0.05 dB / 0.5 deg."""
    m, tr = inertia
    mq = _qs_model()
    omega = 2 * np.pi * f_hz
    assert layout(m).n_state == layout(mq).n_state  # no state
    r = harmonic_ratio(m, tr, mq, slice(0, 0), D_TAU_FOIL + 2, omega, 0.01, settle_s=0.0)
    _, _, gq, _ = jacobians(mq, trim(mq))
    zq = gq[D_TAU_FOIL + 2, IW]  # Z per unit gust w (up) = Z per body w (down): both are flow from below
    expected = 1.0 + m.strip[:, S_MA].sum() * -1j * omega / zq
    mag, ph = _err(np.array([r]), np.array([expected]))
    assert mag < 0.05 and ph < 0.5, (f_hz, mag, ph)


def test_inertia_force_in_a_regular_wave_follows_the_strips(inertia):
    """A regular bow-quartering wave sampled by rows (the component sea): the force the option adds equals
    sum(m_a dvd/dt) with dvd/dt the exact rate along each strip's path at the craft's speed (encounter)."""
    from hydrofoil_env.sea import components_view

    m, tr = inertia
    mq = _qs_model()
    omega, a, chi = 1.1, 0.5, np.radians(160.0)  # wave travelling towards 160 deg (a bow sea for a craft at 0)
    k = omega**2 / 9.80665
    n = 12  # >= 8 equal components: the row sampler (1/12 of the amplitude each, same wave)
    view = components_view(np.full((1, n), a / n), np.full((1, n), omega), np.full((1, n), k * np.cos(chi)),
                           np.full((1, n), k * np.sin(chi)), np.full((1, n), 0.3))
    u = tr.state.x[0, 6]

    def vd(t, dx):  # NED vertical orbital velocity at the strips displaced by dx north [m/s]
        px, py, pz = (tr.state.x[0, j] + m.strip[:, j] + (dx if j == 0 else 0.0) for j in range(3))
        theta = k * np.cos(chi) * px + k * np.sin(chi) * py - omega * t + 0.3
        return -a * omega * np.exp(-k * pz) * np.sin(theta), theta, pz

    for t in (0.0, 0.37, 1.9):
        sq = CoreState(tr.state.x[:, :layout(mq).n_state], tr.state.aux)
        dz = (evaluate(m, tr.state, tr.command, view, t)[1][0, D_TAU_FOIL + 2]
              - evaluate(mq, sq, tr.command, view, t)[1][0, D_TAU_FOIL + 2])
        v0, theta, pz = vd(t, 0.0)
        rate = k * np.cos(chi) * u - omega  # d theta / dt along a strip moving north at u
        vd_dot = -a * omega * np.exp(-k * pz) * np.cos(theta) * rate
        scheme = (vd(t + WAVE_INERTIA_DELTA, u * WAVE_INERTIA_DELTA)[0] - v0) / WAVE_INERTIA_DELTA
        np.testing.assert_allclose(dz, np.sum(m.strip[:, S_MA] * scheme), rtol=1e-6)  # the points moved along u
        scale = np.sum(m.strip[:, S_MA] * a * omega * np.exp(-k * pz) * abs(rate))
        assert abs(dz - np.sum(m.strip[:, S_MA] * vd_dot)) < 0.005 * scale  # the exact rate to 0.5 % of its amplitude


def test_inertia_is_inert_in_calm_water(inertia):
    from hydrofoil_env.sim import simulate

    m, tr = inertia
    a = simulate(m, calm_view(1), tr.command, 2.0, 0.025, initial=tr)
    b = simulate(_qs_model(), calm_view(1), tr.command, 2.0, 0.025)
    np.testing.assert_array_equal(a.x, b.x)


@pytest.mark.parametrize("sampling", ["step", "call"])
def test_inertia_with_the_sea_held(inertia, sampling):
    """The held sea (once per step or per call, at the midpoint) carries the strips' rates too: the heave and pitch
    rate the option adds over 0.05 s match those of the sea sampled at every stage within 3 %."""
    from hydrofoil_env.sea import components_view
    from hydrofoil_env.sim.core import advance

    m, tr = inertia
    mq = _qs_model()
    omega, a, n = 1.3, 0.6, 12
    k = omega**2 / 9.80665
    view = components_view(np.full((1, n), a / n), np.full((1, n), omega), np.full((1, n), -k),
                           np.zeros((1, n)), np.full((1, n), 0.7))
    sq = CoreState(tr.state.x[:, :layout(mq).n_state], tr.state.aux)

    def added(mode):
        on = advance(m, tr.state, tr.command, view, 2.0, 0.025, 2, sea_sampling=mode).state.x[0]
        off = advance(mq, sq, tr.command, view, 2.0, 0.025, 2, sea_sampling=mode).state.x[0]
        return (on - off)[[IW, IQ]]

    exact, held = added("stage"), added(sampling)
    assert np.abs(exact).min() > 1e-4  # the option moves the craft
    np.testing.assert_allclose(held, exact, rtol=0.03)
