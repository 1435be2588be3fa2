"""Unsteady lift option ``"sears"``: the flying kernel's gust response against the exact Sears function;
the downwash transport delay (``downwash_delay``) against exp(-i omega l / U).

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
from hydrofoil_env.craft.layout import D_STRIP_H, I_DELTA, I_LIFT, IQ, IW
from hydrofoil_env.craft.model import P_DW_LENGTH, S_CHORD, S_FRONT, S_REAR
from hydrofoil_env.craft.params import HydroParams
from hydrofoil_env.craft.unsteady import delay_response, sears_fit_response
from hydrofoil_env.sea.core_view import calm_view
from hydrofoil_env.sim import CoreState, evaluate, trim
from hydrofoil_env.sim.state import layout
from hydrofoil_env.sim.trim import _with_lift, jacobians

K = np.geomspace(0.02, 1.0, 40)


def sears(k: np.ndarray) -> np.ndarray:
    """Exact Sears function, mid-chord reference: S = [J0(k) - i J1(k)] C(k) + i J1(k), C = Theodorsen."""
    c = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    return (j0(k) - 1j * j1(k)) * c + 1j * j1(k)


def _err(h: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    """(max |magnitude error| [dB], max |phase error| [deg])."""
    return (float(np.abs(20 * np.log10(np.abs(h) / np.abs(target))).max()),
            float(np.abs(np.degrees(np.angle(h / target))).max()))


@pytest.fixture(scope="module")
def craft():
    m = build_model(dataclasses.replace(ref70(), hydro=HydroParams(unsteady_lift="sears")))
    mq = build_model(ref70())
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
    np.testing.assert_allclose(tr.command, trq.command, atol=1e-12)
    assert tr.pitch == trq.pitch and tr.residual < 1e-12
    xd, _ = evaluate(m, tr.state, tr.command, calm_view(1))
    assert np.abs(xd[0, layout(m).lift]).max() < 1e-12
    tp = trim(m, solve="pitch")
    tpq = trim(build_model(ref70()), solve="pitch")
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
    assert cf.parse_craft(base.replace("downwash_delay = false", "downwash_delay = true")).hydro.downwash_delay
    with pytest.raises(cf.CraftFileError, match=r"\[hydro\] downwash_delay must be true or false, got 1"):
        cf.parse_craft(base.replace("downwash_delay = false", "downwash_delay = 1"))
    cases = [('unsteady_lift = "wagner"', "[hydro] unsteady_lift must be one of 'quasi_steady', 'lag', 'sears', "
                                          "got 'wagner'"),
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
    m = build_model(dataclasses.replace(ref70(), hydro=HydroParams(downwash_delay=True)))
    return m, trim(m)


def test_delay_fit_is_a_delay():
    wt = np.linspace(0.01, 5.5, 200)
    h = delay_response(wt)
    assert np.abs(np.abs(h) - 1.0).max() < 1e-12
    assert np.abs(np.degrees(np.angle(h * np.exp(1j * wt)))).max() < 5.0


def test_kernel_downwash_delay_matches_transport_time(delayed):
    """Rear-strip C_L per symmetric front-flap motion (front lift -> downwash) against exp(-i omega l / U)."""
    m, tr = delayed
    mq = build_model(ref70())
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
    trq = trim(build_model(ref70()))
    np.testing.assert_allclose(tr.command, trq.command, atol=1e-12)
    xd, _ = evaluate(m, tr.state, tr.command, calm_view(1))
    assert np.abs(xd[0, layout(m).delay]).max() < 1e-12
    both = build_model(dataclasses.replace(ref70(), hydro=HydroParams(downwash_delay=True, unsteady_lift="sears")))
    trb = trim(both)
    np.testing.assert_allclose(trb.command, trq.command, atol=1e-12)
    xd, _ = evaluate(both, trb.state, trb.command, calm_view(1))
    assert np.abs(xd[0, I_LIFT:]).max() < 1e-12
    lag = build_model(dataclasses.replace(ref70(), hydro=HydroParams(downwash_delay=True, lift_lag_chords=2.0)))
    trl = trim(lag)
    np.testing.assert_allclose(trl.command, trq.command, atol=1e-9)
    xd, _ = evaluate(lag, trl.state, trl.command, calm_view(1))
    assert np.abs(xd[0, I_LIFT:]).max() < 1e-9
