"""simulate(): trajectory fields, controller callbacks with seeded sensor noise, options (lift lag, nozzle)."""

import dataclasses

import numpy as np
import pytest
from conftest import regular_head_sea

from hydrofoil_env.constants import DEG
from hydrofoil_env.craft import build_model, ref70
from hydrofoil_env.craft.params import HydroParams, PropulsionParams
from hydrofoil_env.sea.core_view import calm_view
from hydrofoil_env.sim import CoreState, Trajectory, simulate, trim


def test_trajectory_fields_at_trim(model, trimmed):
    traj = simulate(model, calm_view(1), None, 1.0, 0.01, initial=trimmed)
    assert isinstance(traj, Trajectory)
    T = 101
    assert traj.t.shape == (T,) and traj.x.shape[:2] == (1, T)
    np.testing.assert_allclose(traj.foil_depth[0], 1.9, atol=1e-9)
    np.testing.assert_allclose(traj.keel_clearance[0], 2.3, atol=1e-9)
    np.testing.assert_allclose(traj.sensor("bow_height")[0], 4.3, atol=1e-9)
    np.testing.assert_allclose(traj.sensor("az_steering")[0], 0.0, atol=1e-8)
    # forces balance the weight; thrust balances the drag
    total = traj.tau_foil + traj.tau_strut + traj.tau_hull + traj.tau_other
    w = model.scal[0] * 9.80665
    np.testing.assert_allclose(total[0, :, 2], -w, rtol=1e-9)
    assert traj.thrust[0, 0] == pytest.approx(-(traj.tau_foil + traj.tau_strut)[0, 0, 0] - (
        traj.tau_other[0, 0, 0] - traj.thrust[0, 0]), rel=1e-9)
    # the forward foils carry ~70 % of the lift (same dynamic pressure on every strip at trim)
    area = model.strip[:, 3] * model.strip[:, 4]
    lift = traj.strip_cl[0, 0] * area
    frac = lift[traj.strip_foil < 2].sum() / lift.sum()
    print(f"forward share of the foil lift at trim: {frac:.3f}")
    assert frac == pytest.approx(0.70, abs=0.03)
    assert traj.broach_events.sum() == 0 and traj.hull_contact_events.sum() == 0


def test_controller_callback_and_seeded_noise(model, trimmed):
    p = ref70()
    p = dataclasses.replace(p, sensors=dataclasses.replace(p.sensors, height_noise=0.02, gyro_noise=0.001))
    m = build_model(p)
    tr = trim(m)
    seen = []

    def acs(t, meas, state):
        # a crude pitch/height hold on the measured sensors (sign conventions of physics.md 1.3)
        seen.append(meas.copy())
        cmd = np.repeat(tr.command[None], meas.shape[0], axis=0)
        dh = meas[:, 9] - 4.3
        th = meas[:, 1]
        cmd[:, 0] += -0.09 * dh - 1.5 * th
        cmd[:, 1] = cmd[:, 0]
        cmd[:, 2] += 1.5 * th
        return cmd

    sea = regular_head_sea(2, height=0.5, length=40.0)
    a = simulate(m, sea, acs, 5.0, 0.01, initial=tr, control_dt=0.05, rng=np.random.default_rng(5))
    b = simulate(m, sea, acs, 5.0, 0.01, initial=tr, control_dt=0.05, rng=np.random.default_rng(5))
    assert np.array_equal(a.x, b.x) and np.array_equal(a.measured, b.measured)
    c = simulate(m, sea, acs, 5.0, 0.01, initial=tr, control_dt=0.05, rng=np.random.default_rng(6))
    assert not np.array_equal(a.x, c.x)
    assert len(seen) == 3 * 100
    assert (a.measured[:, :-1, 9] != a.sensors[:, :-1, 9]).any()
    # commands are held for 5 physics steps
    assert np.all(a.command[0, 1:5] == a.command[0, 0])
    assert np.isfinite(a.x).all()


def test_command_schedule_and_validation(model, trimmed):
    sched = np.repeat(trimmed.command[None], 50, axis=0)
    sched[25:, 3] = 2 * DEG
    traj = simulate(model, calm_view(1), sched, 0.5, 0.01, initial=trimmed)
    assert traj.x[0, -1, 15] > 0.5 * DEG and traj.x[0, 25, 15] == 0.0
    with pytest.raises(ValueError, match="rows"):
        simulate(model, calm_view(1), sched[:, None, :][:10], 0.5, 0.01, initial=trimmed)
    with pytest.raises(ValueError, match="duration"):
        simulate(model, calm_view(1), None, -1.0, 0.01)
    with pytest.raises(ValueError, match="SeaView"):
        simulate(model, "calm", None, 1.0, 0.01)
    with pytest.raises(ValueError, match="initial state has 3 craft, the sea 2"):
        simulate(model, calm_view(2), None, 1.0, 0.01,
                 initial=CoreState(np.repeat(trimmed.state.x, 3, 0), np.repeat(trimmed.state.aux, 3, 0)))


def test_unsteady_lift_lag_option():
    p = dataclasses.replace(ref70(), hydro=HydroParams(lift_lag_chords=2.0))
    m = build_model(p)
    tr = trim(m)
    assert tr.residual < 1e-8
    quasi = build_model(ref70())
    trq = trim(quasi)
    # same trim (the lag states sit at their targets)
    np.testing.assert_allclose(tr.command, trq.command, atol=1e-9)
    # a flap step: with the lag the lift builds up over ~2c/U = 0.12 s
    sched = np.repeat(tr.command[None], 20, axis=0)
    sched[:, :2] += 3 * DEG
    lag = simulate(m, calm_view(1), sched, 0.2, 0.01, initial=tr)
    qs = simulate(quasi, calm_view(1), sched, 0.2, 0.01, initial=trq)
    dz_lag = lag.tau_foil[0, :, 2] - lag.tau_foil[0, 0, 2]
    dz_qs = qs.tau_foil[0, :, 2] - qs.tau_foil[0, 0, 2]
    assert dz_lag[5] > dz_qs[5]  # less extra lift (Z less negative) early with the lag
    assert np.isfinite(lag.x).all()


def test_variable_nozzle_option():
    m = build_model(dataclasses.replace(ref70(), propulsion=PropulsionParams(variable_nozzle=True)))
    tr = trim(m)
    tr0 = trim(build_model(ref70()))
    assert tr.command[4] == pytest.approx(tr0.command[4], rel=1e-9)  # same thrust at the design speed
    ts = trim(m, speed=17.0)
    ts0 = trim(build_model(ref70()), speed=17.0)
    assert ts.command[4] < ts0.command[4]  # more thrust off design


def test_simulate_accepts_sea_objects(model, trimmed):
    sea_states = pytest.importorskip("hydrofoil_env.sea.sea_states")
    spectral = pytest.importorskip("hydrofoil_env.sea.spectral")
    spec = sea_states.resolve_spectrum("neumann", sea_state="upper-4")
    sp = spectral.SpectralSea(spec, heading=0.0, rng=np.random.default_rng(1), n=2, n_components=40)
    traj = simulate(model, sp, None, 2.0, 0.01, initial=trimmed)
    assert traj.x.shape[0] == 2 and np.isfinite(traj.x).all()
    assert traj.foil_depth.std() > 0.01  # the sea really moves the surface over the foils
    shaped = pytest.importorskip("hydrofoil_env.sea.shaped_noise")
    sn = shaped.ShapedNoiseSea(spec, speed=trimmed.speed, heading=0.0, rng=np.random.default_rng(2), dt=0.01,
                               depth=1.9, n=1)
    traj = simulate(model, sn, None, 2.0, 0.01, initial=trimmed)
    assert np.isfinite(traj.x).all() and traj.foil_depth.std() > 0.01


@pytest.mark.parametrize("kwargs, match", [
    (dict(rng=np.random.default_rng(1), noise_key=3), "rng or noise_key"),
    (dict(noise_key=-1), r"\[0, 2\^64\)"),
    (dict(noise_key=[1, 2, 3]), "one per craft"),
    (dict(noise_key=1.5), "integer"),
    (dict(rng=7), "Generator"),
])
def test_noise_key_is_validated(model, trimmed, kwargs, match):
    with pytest.raises(ValueError, match=match):
        simulate(model, calm_view(1), None, 0.1, 0.01, initial=trimmed, **kwargs)


def test_rng_and_its_keys_give_the_same_noise(trimmed):
    """``rng`` draws one key per craft (as the env does at a reset): the same flight as those keys."""
    from hydrofoil_env.craft.sensor_noise import draw_noise_keys

    p = ref70()
    m = build_model(dataclasses.replace(p, sensors=dataclasses.replace(p.sensors, height_noise=0.03)))
    a = simulate(m, calm_view(2), None, 0.5, 0.01, initial=trimmed, rng=np.random.default_rng(9))
    b = simulate(m, calm_view(2), None, 0.5, 0.01, initial=trimmed,
                 noise_key=draw_noise_keys(np.random.default_rng(9), 2))
    assert np.array_equal(a.measured, b.measured) and not np.array_equal(a.measured[0], a.measured[1])
