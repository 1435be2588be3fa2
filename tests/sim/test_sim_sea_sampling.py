"""``sea_sampling="step"`` / ``"call"`` (sea held over the RK4 step / the call), ``advance(..., final_diag=True)``."""

from dataclasses import replace

import numpy as np
import pytest
from conftest import random_head_seas, regular_head_sea

from hydrofoil_env.constants import DEG
from hydrofoil_env.craft.model import build_model
from hydrofoil_env.craft.params import HydroParams, ref70
from hydrofoil_env.sea.core_view import components_view
from hydrofoil_env.sim import Advanced, CoreState, advance, evaluate
from hydrofoil_env.sim.trim import trim

_IDX = [2, 3, 4, 6, 7, 8, 9, 10, 11]


@pytest.fixture(scope="module")
def qs():
    """REF-70 without the wave inertia: a held sample is then the whole sea's error (the orders below)."""
    m = build_model(replace(ref70(), hydro=HydroParams(wave_inertia=False)))
    return m, trim(m)


def _state(trimmed):
    x = trimmed.state.x.copy()
    x[0, 3] = 0.5 * DEG
    x[0, 8] = 0.2
    return CoreState(x, trimmed.state.aux)


def _run(model, state, cmd, sea, dt, duration, mode):
    return advance(model, state, cmd, sea, 0.0, dt, int(round(duration / dt)), sea_sampling=mode).state.x[0]


def test_step_mode_is_second_order_and_close_to_stage(qs):
    model, trimmed = qs
    sea = regular_head_sea(1, height=1.0, length=40.0, phase=0.4)
    st = _state(trimmed)
    cmd = trimmed.command.copy()
    cmd[3] = 0.5 * DEG
    idx = [2, 3, 4, 6, 7, 8, 9, 10, 11]
    x1, x2, x4 = (_run(model, st, cmd, sea, dt, 2.0, "step")[idx] for dt in (0.02, 0.01, 0.005))
    e1 = np.abs(x1 - x2).max()
    e2 = np.abs(x2 - x4).max()
    order = np.log2(e1 / e2)
    assert 1.8 < order < 2.3
    ref = _run(model, st, cmd, sea, 0.0025, 2.0, "stage")[idx]
    assert np.abs(x2 - ref).max() < 1e-4  # at the chosen 100 Hz step


def test_step_mode_calm_water_equals_stage(model, trimmed):
    """With no waves there is nothing to hold: both modes give the same numbers."""
    sea = components_view(*(np.zeros((1, 0)) for _ in range(5)))
    a = advance(model, _state(trimmed), trimmed.command, sea, 0.0, 0.01, 100, sea_sampling="stage").state
    b = advance(model, _state(trimmed), trimmed.command, sea, 0.0, 0.01, 100, sea_sampling="step").state
    assert np.array_equal(a.x, b.x) and np.array_equal(a.aux, b.aux)


def _calls(model, state, cmd, sea, dt, n_per_call, duration):
    """x after ``duration`` of calls of ``n_per_call`` steps each with ``sea_sampling="call"``."""
    st = state
    for k in range(int(round(duration / (dt * n_per_call)))):
        st = advance(model, st, cmd, sea, k * n_per_call * dt, dt, n_per_call, sea_sampling="call").state
    return st.x[0]


def test_call_mode_is_step_mode_for_one_step_calls(model, trimmed):
    sea = regular_head_sea(1, height=1.0, length=40.0, phase=0.4)
    st = _state(trimmed)
    a, b = st, st
    for k in range(30):
        a = advance(model, a, trimmed.command, sea, k * 0.01, 0.01, 1, sea_sampling="call").state
        b = advance(model, b, trimmed.command, sea, k * 0.01, 0.01, 1, sea_sampling="step").state
    assert np.array_equal(a.x, b.x) and np.array_equal(a.aux, b.aux)


def test_held_wave_inertia_is_first_order_and_as_small_at_the_working_steps(model, trimmed, qs):
    """The held wave-inertia rate is taken along the step-start body velocity, not the midpoint's: O(dt).

    Its convective part (v . grad w) misses a dt/2 of body acceleration, so step mode converges at
    first order with the term on (the sea alone: second order, above). At the 0.025 / 0.01 s steps
    flown its error is 1.3x / 1.8x that of the craft without the term (measured; bound 2x).
    """
    sea = regular_head_sea(1, height=1.0, length=40.0, phase=0.4)
    cmd = trimmed.command.copy()
    cmd[3] = 0.5 * DEG
    dts = (0.025, 0.01, 0.005, 0.0025)
    err = {}
    for name, (m, tr) in (("inertia", (model, trimmed)), ("qs", qs)):
        st = _state(tr)
        ref = _run(m, st, cmd, sea, 0.00125, 2.0, "stage")[_IDX]
        err[name] = [np.abs(_run(m, st, cmd, sea, dt, 2.0, "step")[_IDX] - ref).max() for dt in dts]
    order = np.log2(err["inertia"][2] / err["inertia"][3])
    assert 0.9 < order < 1.6 and 1.9 < np.log2(err["qs"][2] / err["qs"][3]) < 2.1
    assert err["inertia"][0] < 2.0 * err["qs"][0] and err["inertia"][1] < 2.0 * err["qs"][1]


def test_call_mode_is_second_order_in_the_hold_interval(qs):
    """One sample held over n RK4 steps: the forcing error scales with (n dt)^2 at a fixed dt."""
    model, trimmed = qs
    sea = regular_head_sea(1, height=1.0, length=40.0, phase=0.4)
    st = _state(trimmed)
    cmd = trimmed.command.copy()
    cmd[3] = 0.5 * DEG
    idx = [2, 3, 4, 6, 7, 8, 9, 10, 11]
    ref = _run(model, st, cmd, sea, 0.005, 2.0, "stage")[idx]
    e = [np.abs(_calls(model, st, cmd, sea, 0.005, n, 2.0)[idx] - ref).max() for n in (2, 4, 8)]
    assert 1.7 < np.log2(e[1] / e[0]) < 2.3 and 1.7 < np.log2(e[2] / e[1]) < 2.3
    assert e[1] < 1e-3  # the env's 0.05-s hold at a finer step


@pytest.mark.parametrize("mode", ["stage", "step", "call"])
def test_final_diag_and_records_equal_evaluate(model, trimmed, mode):
    n = 20  # threaded split
    rng = np.random.default_rng(3)
    sea = random_head_seas(n, rng)
    x = np.repeat(trimmed.state.x, n, axis=0)
    x[:, 2] += rng.uniform(-0.2, 0.2, n)
    st = CoreState(x, np.repeat(trimmed.state.aux, n, axis=0))
    res = advance(model, st, trimmed.command, sea, 0.3, 0.01, 50, sea_sampling=mode)
    assert isinstance(res, Advanced) and res.records is None and res.final_diag is None  # one return type
    plain = res.state
    new, (rx, ra, rd), fin = advance(model, st, trimmed.command, sea, 0.3, 0.01, 50, sea_sampling=mode,
                                     record=True, final_diag=True)
    assert np.array_equal(plain.x, new.x) and np.array_equal(plain.aux, new.aux)  # recording changes nothing
    _, d_end = evaluate(model, new, trimmed.command, sea, 0.3 + 50 * 0.01)
    assert np.array_equal(fin, d_end)
    s2, no_records, fin2 = advance(model, st, trimmed.command, sea, 0.3, 0.01, 50, sea_sampling=mode,
                                   final_diag=True, t_final=0.8)
    assert no_records is None
    assert np.array_equal(s2.x, new.x)
    assert np.array_equal(fin2, evaluate(model, new, trimmed.command, sea, 0.8)[1])
    # records: the diagnostics at each step start with the sea at that instant and the step's flags
    for s in (0, 17, 49):
        _, d = evaluate(model, CoreState(rx[:, s], ra[:, s]), trimmed.command, sea, 0.3 + s * 0.01)
        assert np.array_equal(rd[:, s], d)
    # batch of n equals n single runs
    for i in (0, 7, n - 1):
        one = components_view(*(f[i:i + 1] for f in sea[1:6]))
        si = advance(model, CoreState(x[i:i + 1], st.aux[i:i + 1]), trimmed.command, one, 0.3, 0.01, 50,
                     sea_sampling=mode).state
        assert np.array_equal(si.x[0], new.x[i])


def test_sea_sampling_is_validated(model, trimmed):
    with pytest.raises(ValueError, match="sea_sampling"):
        advance(model, trimmed.state, trimmed.command, regular_head_sea(1), 0.0, 0.01, 1, sea_sampling="exact")
