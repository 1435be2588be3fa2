"""Calm-water trim, the 60-s trim hold, open-loop eigenvalues, linear derivatives vs physics.md 1.4."""

import numpy as np
import pytest

from hydrofoil_env.constants import DEG, RHO_SEAWATER
from hydrofoil_env.craft import build_model, ref70, ref70_canard
from hydrofoil_env.craft.foils import depth_factor
from hydrofoil_env.craft.layout import D_TAU_FOIL, D_TAU_HULL, D_TAU_OTHER, D_TAU_STRUT, I_DELTA, IQ, IW
from hydrofoil_env.sea.core_view import calm_view
from hydrofoil_env.sim import CoreState, evaluate, linearise, simulate, trim


def test_trim_residual_vanishes(model, trimmed):
    assert trimmed.residual < 1e-8
    xd, _ = evaluate(model, trimmed.state, trimmed.command, calm_view(1))
    # every derivative except the along-track position vanishes
    assert xd[0, 0] == pytest.approx(trimmed.speed)
    assert np.abs(xd[0, 1:]).max() < 1e-8 * 9.81
    np.testing.assert_allclose(trimmed.foil_depths, 1.9, atol=1e-9)
    assert trimmed.keel_clearance == pytest.approx(2.3, abs=1e-9)
    assert 0.0 < trimmed.command[4] < 1.0
    assert np.abs(trimmed.command[:3]).max() < 3 * DEG


def test_trim_other_modes_and_canard(model):
    tp = trim(model, solve="pitch")
    assert tp.residual < 1e-8 and tp.command[0] == 0.0
    ts = trim(model, speed=18.0, depth=1.6)
    assert ts.residual < 1e-8
    np.testing.assert_allclose(ts.foil_depths.mean(), 1.6, atol=1e-3)
    tc = trim(build_model(ref70_canard()))
    assert tc.residual < 1e-8


def test_trim_hold_60s(model, trimmed):
    traj = simulate(model, calm_view(1), None, 60.0, 0.01, initial=trimmed)
    dz = np.abs(traj.x[0, :, 2] - traj.x[0, 0, 2]).max()
    dth = np.abs(traj.x[0, :, 4] - traj.x[0, 0, 4]).max()
    print(f"60-s hold: max |dz| = {dz:.3e} m, max |dtheta| = {np.degrees(dth):.3e} deg")
    assert dz < 0.05
    assert dth < 0.1 * DEG
    assert not traj.hull_contact.any() and not traj.broached.any()


def test_trim_hold_from_perturbed_longitudinal_state(model, trimmed):
    """Longitudinal modes alone are stable or only weakly unstable: a 1 cm / 0.01 deg nudge stays small."""
    x = trimmed.state.x.copy()
    x[0, 2] += 0.01
    x[0, 4] += 0.01 * DEG
    traj = simulate(model, calm_view(1), trimmed.command, 60.0, 0.01, initial=CoreState(x, trimmed.state.aux))
    dz = np.abs(traj.x[0, :, 2] - x[0, 2]).max()
    print(f"perturbed hold: max |dz| = {dz:.3e} m")
    assert dz < 0.5


def test_open_loop_eigenvalues(model, trimmed):
    _, _, eig = linearise(model, trimmed)
    eig = np.sort_complex(eig)
    print("open-loop eigenvalues at trim [1/s]:", np.round(eig, 4))
    a_mat, _, _ = linearise(model, trimmed)
    lon = [2, 4, 6, 8, 10]
    e_lon = np.linalg.eigvals(a_mat[np.ix_(lon, lon)])
    print("longitudinal:", np.round(np.sort_complex(e_lon), 4))
    # short-period pitch/heave modes well damped; the remaining longitudinal modes slow (|Re| < 0.15 1/s if unstable)
    assert (e_lon.real < 0.15).all()
    assert (e_lon.real < -1.0).sum() >= 2


def _total_force(model, state, cmd):
    _, d = evaluate(model, state, cmd, calm_view(1))
    d = d[0]
    return sum(d[o:o + 6] for o in (D_TAU_FOIL, D_TAU_STRUT, D_TAU_HULL, D_TAU_OTHER))


def _fd(model, tr, index, h):
    xp = tr.state.x.copy()
    xm = tr.state.x.copy()
    xp[0, index] += h
    xm[0, index] -= h
    fp = _total_force(model, CoreState(xp, tr.state.aux), tr.command)
    fm = _total_force(model, CoreState(xm, tr.state.aux), tr.command)
    return (fp - fm) / (2 * h)


def test_linear_derivatives_match_quasi_steady(model, trimmed):
    p = ref70()
    u = trimmed.speed
    q = 0.5 * RHO_SEAWATER * u * u
    g = 9.80665
    fwd = p.foils[0]
    aft = p.foils[2]
    # the model's effective lift slope: Helmbold x free-surface image factor x finite-Froude ratio
    k_f = depth_factor(1.9, fwd.chord, u * u, g, True)
    k_a = depth_factor(1.9, aft.chord, u * u, g, True)
    sa_f = 2 * fwd.area * fwd.lift_slope * k_f  # both halves
    sa_a = aft.area * aft.lift_slope * k_a
    dw = p.hydro.downwash
    # physics.md 1.4 quasi-steady formulas with the model's lift slopes, plus the model's
    # aft-foil downwash term (eps = dw * K_f * alpha_f acts on the aft foil)
    zw_an = -q * (sa_f + sa_a * (1 - dw * k_f)) / u
    mq_an = -q * (sa_f * fwd.x**2 + sa_a * aft.x * (aft.x - dw * k_f * fwd.x)) / u
    lf_an = q * fwd.flap_effectiveness * (sa_f - dw * k_f * sa_a)
    ma_an = q * sa_a * aft.flap_effectiveness * abs(aft.x)
    no_dw = {"Z_w": -q * (sa_f + sa_a) / u, "M_q": -q * (sa_f * fwd.x**2 + sa_a * aft.x**2) / u,
             "L_df": q * sa_f * fwd.flap_effectiveness, "M_da": ma_an}
    zw = _fd(model, trimmed, IW, 1e-4)[2]
    mq = _fd(model, trimmed, IQ, 1e-5)[4]
    lf = -(_fd(model, trimmed, I_DELTA, 1e-5)[2] + _fd(model, trimmed, I_DELTA + 1, 1e-5)[2])
    ma = -_fd(model, trimmed, I_DELTA + 2, 1e-5)[4]  # aft flap TE down lifts the stern: bow-down moment
    rows = [("Z_w", zw, zw_an, -4.6e5), ("M_q", mq, mq_an, -2.0e7), ("L_df", lf, lf_an, 3.6e6),
            ("M_da", ma, ma_an, 1.4e7)]
    for name, num, an, sheet in rows:
        print(f"{name}: core {num:.4g}, quasi-steady {an:.4g} ({100 * (num / an - 1):+.1f} %), "
              f"without downwash {no_dw[name]:.4g} ({100 * (num / no_dw[name] - 1):+.1f} %), "
              f"physics.md sheet {sheet:.3g} ({100 * (num / sheet - 1):+.1f} %)")
    for _, num, an, _ in rows:
        assert abs(num / an - 1) < 0.15
