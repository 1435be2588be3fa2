"""The sea ramp-in (issue 14, item 3): runs and episodes start in calm water and meet the full sea smoothly."""

from __future__ import annotations

import numpy as np
import pytest

from hydrofoil_env.craft.layout import D_SENS, D_STRIP_H
from hydrofoil_env.sea.core_view import SEA_RAMP_S, calm_view, ramp_factor, sea_at, with_ramp
from hydrofoil_env.sea.factory import make_sea, make_spectrum_from_selectors
from hydrofoil_env.sim import evaluate, simulate

BOW = D_SENS + 9


def test_ramp_factor_is_a_smoothstep():
    T = 4.0
    t = np.linspace(-1.0, 6.0, 701)
    r = np.array([ramp_factor(x, 0.0, T) for x in t])
    assert r[t <= 0.0].max() == 0.0 and r[t >= T].min() == 1.0
    assert ramp_factor(2.0, 0.0, T) == 0.5 and ramp_factor(1.0, 0.0, T) == pytest.approx(0.15625)
    assert np.all(np.diff(r) >= 0.0)
    slope = np.diff(r) / np.diff(t)
    # C1: the slope peaks at 1.5 / T and changes by at most the curvature 6 / T^2 per sample (no jump at the ends)
    assert slope.max() == pytest.approx(1.5 / T, rel=1e-3) and np.abs(np.diff(slope)).max() <= 1.01 * 6 / T**2 * 0.01
    assert ramp_factor(-5.0, 0.0, 0.0) == 1.0  # no ramp


@pytest.mark.parametrize("generator", ["spectral", "shaped_noise", "regular"])
def test_the_core_meets_the_sea_times_the_ramp(model, trimmed, generator):
    """Every sample the core takes (strip submergence on the phasor rows and point by point, the bow
    sensor's surface) is the full sea's times ramp_factor: h_ramped - h_calm = r (h_full - h_calm)."""
    spec = make_spectrum_from_selectors("neumann", sea_state="5")
    sea = make_sea(generator, rng=np.random.default_rng(3), speed=trimmed.speed, heading=0.4, spectrum=spec,
                   wave_height=1.5, wave_length=40.0, dt=0.025, n_components=200)
    view = sea.core_view_until(30.0) if hasattr(sea, "core_view_until") else sea.core_view()
    ramped = with_ramp(view, 8.0, 1.0)
    st, u = trimmed.state, trimmed.command
    _, calm = evaluate(model, st, u, calm_view(1), 0.0)
    cols = np.r_[D_STRIP_H:D_STRIP_H + model.strip.shape[0], BOW]
    for t in (0.5, 1.0, 3.0, 5.0, 9.0, 12.0):
        _, full = evaluate(model, st, u, view, t)
        _, got = evaluate(model, st, u, ramped, t)
        r = ramp_factor(t, 1.0, 8.0)
        want = calm[:, cols] + r * (full[:, cols] - calm[:, cols])
        np.testing.assert_allclose(got[:, cols], want, rtol=0, atol=1e-12)
        if r == 1.0:
            assert np.array_equal(got, full)
        z, *_ = sea_at(*ramped, 0, t, 3.0, 1.0, 2.0, 0.0, 0.0)
        zf, *_ = sea_at(*view, 0, t, 3.0, 1.0, 2.0, 0.0, 0.0)
        assert z == r * zf


def test_simulate_ramps_from_its_start_and_keeps_the_view_ramp_by_default(model, trimmed):
    spec = make_spectrum_from_selectors("neumann", sea_state="4")
    view = make_sea("spectral", rng=np.random.default_rng(1), speed=trimmed.speed, heading=0.0, spectrum=spec,
                    n_components=100).core_view()
    a = simulate(model, view, None, 2.0, 0.025, initial=trimmed, sea_ramp_s=SEA_RAMP_S)
    b = simulate(model, with_ramp(view, SEA_RAMP_S), None, 2.0, 0.025, initial=trimmed)
    assert np.array_equal(a.x, b.x)
    c = simulate(model, view, None, 2.0, 0.025, initial=trimmed)  # no ramp: the view's own (none)
    assert not np.array_equal(a.x, c.x)
    # the ramped run starts at trim in calm water: after the first step it is within 1e-5 of the
    # calm-water run (the ramp is ~2e-5 at the step midpoint; the wave inertia also sees the ramp's own
    # rate, 3e-3 1/s there: 1.8e-6 with it, 2e-7 without), the unramped one is 1e-2 away
    calm = simulate(model, calm_view(1), None, 0.025, 0.025, initial=trimmed)
    assert np.array_equal(a.x[:, 0], calm.x[:, 0])
    assert np.abs(a.x[:, 1] - calm.x[:, 1]).max() < 1e-5 < 1e-3 < np.abs(c.x[:, 1] - calm.x[:, 1]).max()
    with pytest.raises(ValueError, match=r"sea_ramp_s must be in \[0, 600\] s"):
        simulate(model, view, None, 1.0, 0.025, initial=trimmed, sea_ramp_s=-1.0)


def test_episode_that_starts_in_a_trough_is_not_decided_at_t0():
    """Sea state 6, seed 3: at calm-water trim the craft starts with a foil out of a trough and the
    episode ends at the first step; with the default ramp it is still flying after 5 s."""
    import gymnasium as gym

    import hydrofoil_env  # noqa: F401

    def steps_flown(**kw):
        env = gym.make("hydrofoil_env/Seakeeping-v0", control="residual", sea_state=6, **kw)
        env.reset(seed=3)
        for k in range(100):
            _, _, term, _, _ = env.step(np.zeros(4, np.float32))
            if term:
                return k + 1
        return 100

    assert steps_flown(sea_ramp_s=0.0) == 1
    assert steps_flown() == 100
    with pytest.raises(ValueError, match="sea_ramp_s"):
        gym.make("hydrofoil_env/Seakeeping-v0", sea_ramp_s=601.0)
