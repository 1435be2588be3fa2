"""Symmetric inputs in a head sea keep the lateral motion at zero; mirrored inputs mirror the motion."""

import numpy as np
from conftest import regular_head_sea

from hydrofoil_env.constants import DEG
from hydrofoil_env.sim import simulate

LATERAL = [1, 3, 5, 7, 9, 11]  # y, phi, psi, v, p, r


def test_symmetric_inputs_in_head_sea_give_no_lateral_motion(model, trimmed):
    sea = regular_head_sea(1, phase=0.3)
    n_steps = 800
    cmd = np.repeat(trimmed.command[None], n_steps, axis=0)
    t = np.arange(n_steps) * 0.01
    # symmetric but time-varying: both forward flaps together, aft flap, throttle; rudder 0
    cmd[:, 0] += 2 * DEG * np.sin(2.0 * t)
    cmd[:, 1] = cmd[:, 0]
    cmd[:, 2] += 1 * DEG * np.cos(1.3 * t)
    traj = simulate(model, sea, cmd, n_steps * 0.01, 0.01, initial=trimmed)
    lat = np.abs(traj.x[0][:, LATERAL]).max()
    print("max |lateral state| in head sea:", lat)
    assert lat < 1e-12
    assert np.abs(traj.x[0, :, 4]).max() > 0.1 * DEG  # the longitudinal motion is not trivial
    assert np.abs(traj.tau_strut[0, :, 1]).max() < 1e-6


def test_mirrored_inputs_give_mirrored_motion(model, trimmed):
    sea = regular_head_sea(1, phase=1.1)
    n_steps = 300
    t = np.arange(n_steps) * 0.01
    a = np.repeat(trimmed.command[None], n_steps, axis=0)
    a[:, 0] += 2 * DEG * np.sin(3.0 * t)
    a[:, 1] -= 1 * DEG * np.sin(2.0 * t)
    a[:, 3] += 1 * DEG * np.sin(1.5 * t)
    b = a.copy()
    b[:, 0], b[:, 1] = a[:, 1], a[:, 0]
    b[:, 3] = -a[:, 3]
    ta = simulate(model, sea, a, n_steps * 0.01, 0.01, initial=trimmed)
    tb = simulate(model, sea, b, n_steps * 0.01, 0.01, initial=trimmed)
    xa, xb = ta.x[0], tb.x[0]
    sign = np.ones(xa.shape[1])
    sign[LATERAL] = -1.0
    # mirrored actuators: port <-> starboard flap, rudder sign
    mirror_x = xb.copy()
    mirror_x[:, 12], mirror_x[:, 13] = xb[:, 13], xb[:, 12]
    expect = xa * sign
    expect[:, 15] = -xa[:, 15]
    assert np.abs(xa[:, 3]).max() > 0.5 * DEG  # the asymmetric input really rolls the craft
    scale = np.abs(xa).max(axis=0) + 1e-9
    err = (np.abs(mirror_x[:, :16] - expect[:, :16]) / scale[:16]).max()
    print("max relative mirror error:", err)
    assert err < 1e-9
