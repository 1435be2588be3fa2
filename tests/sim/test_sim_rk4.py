"""RK4 order of convergence and batch-vs-single equality."""

import numpy as np
from conftest import random_head_seas, regular_head_sea

from hydrofoil_env.constants import DEG
from hydrofoil_env.sea.core_view import components_view
from hydrofoil_env.sim import CoreState, advance


def _run(model, state, cmd, sea, dt, duration):
    return advance(model, state, cmd, sea, 0.0, dt, int(round(duration / dt))).state.x[0]


def test_rk4_fourth_order(model, trimmed):
    sea = regular_head_sea(1, height=1.0, length=40.0, phase=0.4)
    x = trimmed.state.x.copy()
    x[0, 3] = 0.5 * DEG  # exercise the lateral states too (short run: the roll mode is slow enough)
    x[0, 8] = 0.2
    st = CoreState(x, trimmed.state.aux)
    cmd = trimmed.command.copy()
    cmd[3] = 0.5 * DEG  # rudder offset (within the servo's linear range after the first instant)
    dt = 0.02  # servo lag 0.04 s: lambda dt = -0.5, inside RK4's asymptotic range
    dur = 2.0
    x1 = _run(model, st, cmd, sea, dt, dur)
    x2 = _run(model, st, cmd, sea, dt / 2, dur)
    x4 = _run(model, st, cmd, sea, dt / 4, dur)
    idx = [2, 3, 4, 6, 7, 8, 9, 10, 11]
    e1 = np.abs(x1[idx] - x2[idx]).max()
    e2 = np.abs(x2[idx] - x4[idx]).max()
    order = np.log2(e1 / e2)
    print(f"RK4: |x_dt - x_dt/2| = {e1:.3e}, |x_dt/2 - x_dt/4| = {e2:.3e}, observed order {order:.2f}")
    assert 3.6 < order < 4.6


def test_rk4_error_at_chosen_step_is_small(model, trimmed):
    """dt = 0.01 s (100 Hz) against dt = 0.0025 s in the 5 ft / 75 ft head sea (1.16 Hz encounter)."""
    sea = regular_head_sea(1)
    x1 = _run(model, trimmed.state, trimmed.command, sea, 0.01, 5.0)
    x4 = _run(model, trimmed.state, trimmed.command, sea, 0.0025, 5.0)
    ez = abs(x1[2] - x4[2])
    eth = abs(x1[4] - x4[4])
    print(f"dt = 0.01 s vs 0.0025 s after 5 s: |dz| = {ez:.2e} m, |dtheta| = {np.degrees(eth):.2e} deg")
    assert ez < 1e-4 and eth < 1e-5


def test_batch_of_64_equals_64_single_runs(model, trimmed):
    n = 64
    rng = np.random.default_rng(7)
    sea = random_head_seas(n, rng)
    x = np.repeat(trimmed.state.x, n, axis=0)
    x[:, 2] += rng.uniform(-0.2, 0.2, n)
    x[:, 3] += rng.uniform(-0.01, 0.01, n)
    aux = np.repeat(trimmed.state.aux, n, axis=0)
    cmd = np.repeat(trimmed.command[None], n, axis=0)
    cmd[:, :4] += rng.uniform(-0.02, 0.02, (n, 4))
    batch, (rx, ra, rd), _ = advance(model, CoreState(x, aux), cmd, sea, 0.0, 0.01, 200, record=True)
    for i in range(n):
        one = components_view(*(f[i:i + 1] for f in sea[1:6]))
        single, (sx, sa, sd), _ = advance(model, CoreState(x[i:i + 1], aux[i:i + 1]), cmd[i], one, 0.0, 0.01, 200,
                                          record=True)
        assert np.array_equal(single.x[0], batch.x[i])
        assert np.array_equal(single.aux[0], batch.aux[i])
        assert np.array_equal(sd[0], rd[i])
    # the threaded split and the serial loop agree bit for bit too
    serial = advance(model, CoreState(x, aux), cmd, sea, 0.0, 0.01, 200, parallel=False).state
    assert np.array_equal(serial.x, batch.x)
