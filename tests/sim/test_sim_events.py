"""Broaching (emerged strips lift nothing, event recorded) and hull contact (force, speed loss, event)."""

import numpy as np

from hydrofoil_env.constants import DEG as DEG_
from hydrofoil_env.craft.layout import A_BROACH_COUNT, A_BROACH_NOW, A_HULL_COUNT, A_HULL_NOW, D_STRIP_H
from hydrofoil_env.sea.core_view import calm_view
from hydrofoil_env.sim import CoreState, advance, evaluate, simulate


def test_emerged_strips_lose_lift_and_broach_is_recorded(model, trimmed):
    ns = model.strip.shape[0]
    x = trimmed.state.x.copy()
    x[0, 2] = -5.9  # foils 0.3 m deep ...
    x[0, 3] = 0.12  # ... rolled starboard down: the port tip rises out of the water
    st = CoreState(x, trimmed.state.aux)
    _, d = evaluate(model, st, trimmed.command, calm_view(1))
    h = d[0, D_STRIP_H:D_STRIP_H + ns]
    cl = d[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns]
    out = h < 0
    assert out.any() and not out.all()
    assert (model.foil_of_strip[out] == 0).all()  # only port strips emerged
    assert np.all(cl[out] == 0.0)
    assert np.all(cl[~out] > 0.0)
    # wetted-strip lift on the starboard half exceeds the port half: roll moment to port (K < 0)
    _, d_sym = evaluate(model, CoreState(np.where(np.arange(x.shape[1]) == 3, 0.0, x), st.aux), trimmed.command,
                        calm_view(1))
    assert d[0, 3] < d_sym[0, 3] - 1e4
    new = advance(model, st, trimmed.command, calm_view(1), 0.0, 0.01, 1).state
    assert new.aux[0, A_BROACH_NOW] == 1.0 and new.aux[0, A_BROACH_COUNT] == 1.0
    assert new.aux[0, A_BROACH_NOW + 1] == 0.0 and new.aux[0, A_BROACH_NOW + 2] == 0.0


def test_broach_in_simulation_is_counted_and_finite(model, trimmed):
    x = trimmed.state.x.copy()
    x[0, 2] = -6.4  # all foils 0.2 m above the calm surface: they fall back in
    traj = simulate(model, calm_view(1), trimmed.command, 2.0, 0.01, initial=CoreState(x, trimmed.state.aux))
    assert traj.broached[0, 0].all()
    assert (traj.broach_events[0] >= 1).all()
    assert not traj.broached[0, -1].any()  # wetted again
    assert traj.strip_vent_events[0].sum() >= 1  # and ventilated on the way
    assert np.isfinite(traj.x).all()


def test_hull_contact_force_and_event(model, trimmed):
    x = trimmed.state.x.copy()
    x[0, 2] = -1.2  # keel 0.8 m under the calm surface
    st = CoreState(x, trimmed.state.aux)
    _, d = evaluate(model, st, trimmed.command, calm_view(1))
    from hydrofoil_env.craft.layout import D_KEEL_CLEAR, D_TAU_HULL
    tau = d[0, D_TAU_HULL:D_TAU_HULL + 6]
    assert d[0, D_KEEL_CLEAR] < -0.7
    assert tau[2] < -1e5  # upward (body -z) support, > 100 kN
    assert tau[0] < -1e3  # drag: speed loss
    new = advance(model, st, trimmed.command, calm_view(1), 0.0, 0.01, 1).state
    assert new.aux[0, A_HULL_NOW] == 1.0 and new.aux[0, A_HULL_COUNT] == 1.0
    traj = simulate(model, calm_view(1), trimmed.command, 3.0, 0.01, initial=st)
    assert traj.hull_contact[0, 0]
    assert traj.x[0, -1, 6] < traj.x[0, 0, 6] - 0.5  # speed loss
    assert np.isfinite(traj.x).all()
    # at trim height nothing touches
    _, d0 = evaluate(model, trimmed.state, trimmed.command, calm_view(1))
    assert np.all(d0[0, D_TAU_HULL:D_TAU_HULL + 6] == 0.0)


def test_strut_ventilation_hysteresis(model, trimmed):
    from hydrofoil_env.craft.layout import A_STRUT_VENT, A_STRUT_VENT_COUNT, D_STRUT_Y

    x = trimmed.state.x.copy()
    x[0, 7] = 20.578 * np.tan(12 * DEG_)  # 12 deg sideslip > 8 deg inception
    st = CoreState(x, trimmed.state.aux)
    _, d_wet = evaluate(model, st, trimmed.command, calm_view(1))
    new = advance(model, st, trimmed.command, calm_view(1), 0.0, 0.001, 1).state
    assert (new.aux[0, A_STRUT_VENT:A_STRUT_VENT + 3] == 1.0).all()
    assert (new.aux[0, A_STRUT_VENT_COUNT:A_STRUT_VENT_COUNT + 3] == 1.0).all()
    _, d_vent = evaluate(model, CoreState(x, new.aux), trimmed.command, calm_view(1))
    ratio = d_vent[0, D_STRUT_Y:D_STRUT_Y + 3] / d_wet[0, D_STRUT_Y:D_STRUT_Y + 3]
    assert np.all((ratio > 0.25) & (ratio < 0.35))  # side force collapses to ~30 %
    # hysteresis: at 6 deg (below inception, above re-wetting at 4 deg) it stays ventilated ...
    x6 = x.copy()
    x6[0, 7] = 20.578 * np.tan(6 * DEG_)
    s6 = advance(model, CoreState(x6, new.aux), trimmed.command, calm_view(1), 0.0, 0.001, 1).state
    assert (s6.aux[0, A_STRUT_VENT:A_STRUT_VENT + 3] == 1.0).all()
    # ... and re-wets at 2 deg
    x2 = x.copy()
    x2[0, 7] = 20.578 * np.tan(2 * DEG_)
    s2 = advance(model, CoreState(x2, new.aux), trimmed.command, calm_view(1), 0.0, 0.001, 1).state
    assert (s2.aux[0, A_STRUT_VENT:A_STRUT_VENT + 3] == 0.0).all()


def test_ventilated_strips_lift_like_a_supercavitating_plate(model, trimmed):
    from hydrofoil_env.craft.layout import A_STRIP_VENT

    ns = model.strip.shape[0]
    aux = trimmed.state.aux.copy()
    aux[0, A_STRIP_VENT:A_STRIP_VENT + ns] = 1.0
    _, dv = evaluate(model, CoreState(trimmed.state.x, aux), trimmed.command, calm_view(1))
    _, dw = evaluate(model, trimmed.state, trimmed.command, calm_view(1))
    clv = dv[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns]
    clw = dw[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns]
    # wetted: K_fs * F * C_La alpha; ventilated: 0.25 C_La alpha (Tulin pi/2 alpha vs 2 pi alpha)
    assert np.all(clv < 0.35 * clw) and np.all(clv > 0.2 * clw)
