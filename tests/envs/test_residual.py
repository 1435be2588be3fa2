"""Residual mode with a zero action reproduces the ACS baseline run by ``simulate`` exactly."""

from __future__ import annotations

import numpy as np
import pytest
from envhelpers import make

from hydrofoil_env.control import acs_command, acs_params, acs_reset
from hydrofoil_env.control.acs import overtaking_weight, quartering_weight
from hydrofoil_env.craft.layout import SENSOR_NAMES
from hydrofoil_env.sim import PHYSICS_DT, simulate

AZ = SENSOR_NAMES.index("az_steering")


def _acs(model, tr, h_set, weight=0.0, tuning="default", quartering=0.0):
    """``simulate``'s command callable for the ACS at 20 Hz from the trim (the env's residual mode with a
    zero action; ``weight`` and ``quartering`` are the overtaking- and quartering-sea weights of the
    episode's heading)."""
    p = acs_params(model, tuning=tuning)
    state = {"s": acs_reset(p, tr.command[None])}
    setpoint = np.array([[h_set, 0.0, tr.speed, weight, quartering]])

    def acs(t, measured, st):
        u, state["s"] = acs_command(p, state["s"], measured, setpoint, 0.05)
        return u

    return acs


@pytest.mark.parametrize("kwargs", [dict(), dict(sea="regular", heading_deg=30.0, speed_kn=36.0),
                                    dict(acs_tuning="paper", sea_state=5), dict(heading_deg=150.0)],
                         ids=["spectral", "regular", "paper", "quartering"])
def test_zero_residual_equals_simulate_with_acs(kwargs):
    n_steps = 200  # 10 s at 20 Hz
    env = make(control="residual", **kwargs)
    env.reset(seed=11)
    b = env.unwrapped.batch
    view = b.sea.view  # the episode's sea realisation
    tr, h_set = b.trim_at(b.v_set[0])
    xs, az = [], []
    for _ in range(n_steps):
        _, _, term, trunc, info = env.step(np.zeros(4, np.float32))
        assert not (term or trunc)
        xs.append(b.x[0].copy())
        az.append(info["az_steering"])

    # the env sets its ACS for the episode's wave heading (crest terms from 120 deg)
    w = float(overtaking_weight(np.deg2rad(kwargs.get("heading_deg", 0.0))))
    assert w == (1.0 if kwargs.get("heading_deg", 0.0) >= 120.0 else 0.0)
    wq = float(quartering_weight(np.deg2rad(kwargs.get("heading_deg", 0.0))))
    assert wq == pytest.approx(0.5 if kwargs.get("heading_deg", 0.0) == 150.0 else 0.0)
    acs = _acs(b.model, tr, h_set, w, kwargs.get("acs_tuning", "default"), wq)

    dt, every = b.cfg.physics_dt, b.cfg.n_substeps
    assert dt == PHYSICS_DT  # the env's default step is the one of simulate / hydrofoil-eval
    traj = simulate(b.model, view, acs, duration=n_steps * 0.05, initial=tr, control_dt=0.05,
                    sea_sampling=b.cfg.sea_sampling)
    # bit-identical states at every agent step, identical measured sensors
    assert np.array_equal(np.array(xs), traj.x[0, every::every])
    assert np.array_equal(b.measured[0], traj.measured[0, -1])
    az_sim = traj.measured[0, every::every, AZ]
    assert np.array_equal(np.array(az), az_sim)
    assert np.sqrt(np.mean(np.square(az))) == np.sqrt(np.mean(np.square(az_sim)))


def test_residual_action_changes_command():
    env = make(control="residual", sea="calm")
    env.reset(seed=0)
    env.step(np.zeros(4, np.float32))
    u0 = env.unwrapped.batch.u.copy()
    env2 = make(control="residual", sea="calm")
    env2.reset(seed=0)
    env2.step(np.array([1.0, 0, 0, 0], np.float32))
    u1 = env2.unwrapped.batch.u
    lim = env.unwrapped.batch.limits[0]
    assert u1[0, 0] - u0[0, 0] == pytest.approx(0.25 * lim)


def test_shaped_noise_streams_and_matches_simulate():
    """The shaped-noise table is extended as the episode runs (core_view_until) and the run equals
    ``simulate`` through the same sea realisation (a copy taken at reset, viewed in one piece)."""
    import copy

    n_steps = 300  # 15 s: crosses the first 10-s table chunk
    env = make(control="residual", sea="shaped_noise")
    env.reset(seed=5)
    b = env.unwrapped.batch
    sea_copy = copy.deepcopy(b.sea.seas[0])
    tr, h_set = b.trim_at(b.v_set[0])
    xs = []
    for _ in range(n_steps):
        _, _, term, trunc, info = env.step(np.zeros(4, np.float32))
        assert not (term or trunc) and info["sea_valid"]
        xs.append(b.x[0].copy())
    assert b.sea.t_cover[0] > 15.0

    acs = _acs(b.model, tr, h_set)

    view = sea_copy.core_view_until(n_steps * 0.05 + 0.1, t_start=0.0)  # the whole episode in one table
    every = b.cfg.n_substeps
    traj = simulate(b.model, view, acs, duration=n_steps * 0.05, dt=b.cfg.physics_dt, initial=tr, control_dt=0.05,
                    sea_sampling=b.cfg.sea_sampling, sea_ramp_s=b.cfg.sea_ramp_s)  # the episode's ramp-in
    xs = np.array(xs)
    sim = traj.x[0, every::every]
    # bit-identical up to the first table extension (10 s); after it the streamed table has a later
    # origin t0 and the sea's interpolation index (t - t0) / dt rounds in the last bit
    assert np.array_equal(xs[:199], sim[:199])
    np.testing.assert_allclose(xs, sim, rtol=1e-9, atol=1e-9)


def test_env_and_evaluator_end_a_crashing_flight_alike():
    """One crash rule (sim.termination): the env's episode end and the evaluator's first_crash on the same
    flight (residual zero action = simulate with the ACS) agree on the instant and the cause."""
    from hydrofoil_env.constants import G
    from hydrofoil_env.craft.model import P_MASS
    from hydrofoil_env.sim.termination import first_crash

    env = make(control="residual", sea_state=6, max_episode_steps=None)
    env.reset(seed=2)
    b = env.unwrapped.batch
    view = b.sea.view
    tr, h_set = b.trim_at(b.v_set[0])
    for _ in range(2000):
        _, _, term, trunc, info = env.step(np.zeros(4, np.float32))
        if term:
            break
    assert term, "the sea state 6 flight should crash"
    t_env = info["time"]
    cause_env = next(c for c in ("numerical_failure", "capsize", "hull_slam", "flight_lost") if info[c])

    acs = _acs(b.model, tr, h_set)

    traj = simulate(b.model, view, acs, duration=t_env, initial=tr, control_dt=0.05, sea_sampling=b.cfg.sea_sampling)
    k_crash, cause = first_crash(traj, theta0=tr.pitch, speed_set=tr.speed,
                                 weight=float(b.model.scal[P_MASS]) * G)
    assert k_crash is not None and cause == cause_env
    # the env checks at agent steps (every 2nd recorded instant): the record can see it one physics step earlier
    assert t_env - 0.05 < traj.t[k_crash] <= t_env


def test_env_sensor_noise_is_the_simulate_noise():
    """One sensor model: the env's noisy measurements (sensor_noise=True) are the ones ``simulate``
    draws for the same key, bit for bit, and the flights through them are identical."""
    n_steps = 100
    env = make(control="residual", sensor_noise=True)
    env.reset(seed=4)
    b = env.unwrapped.batch
    assert b.noise_rms.any()
    view = b.sea.view
    tr, h_set = b.trim_at(b.v_set[0])
    meas, xs = [b.measured[0].copy()], []
    for _ in range(n_steps):
        env.step(np.zeros(4, np.float32))
        meas.append(b.measured[0].copy())
        xs.append(b.x[0].copy())
    traj = simulate(b.model, view, _acs(b.model, tr, h_set), duration=n_steps * 0.05, initial=tr, control_dt=0.05,
                    sea_sampling=b.cfg.sea_sampling, noise_key=b.noise_key[:1])
    every = b.cfg.n_substeps
    sim_meas = traj.measured[0, ::every]
    assert np.array_equal(np.array(meas), sim_meas)
    assert (sim_meas != traj.sensors[0, ::every]).any()  # the noise is there
    assert np.array_equal(np.array(xs), traj.x[0, every::every])
    other = simulate(b.model, view, _acs(b.model, tr, h_set), duration=1.0, initial=tr, control_dt=0.05,
                     sea_sampling=b.cfg.sea_sampling, noise_key=int(b.noise_key[0]) + 1)
    assert not np.array_equal(other.measured[0, ::every], sim_meas[:other.measured.shape[1] // every + 1])
