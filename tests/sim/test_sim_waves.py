"""Regular head waves 5 ft / 75 ft, trim controls held: a distorted sinusoid at the encounter frequency."""

import numpy as np
from conftest import encounter_hz, regular_head_sea

from hydrofoil_env.sim import simulate


def _harmonics(t, y, fe, nh=3, npoly=2):
    """Least-squares fit of a slow polynomial trend + nh harmonics of fe; amplitudes and R^2 of the harmonics."""
    cols = [(t - t.mean()) ** p for p in range(npoly + 1)]
    for h in range(1, nh + 1):
        cols += [np.cos(2 * np.pi * h * fe * t), np.sin(2 * np.pi * h * fe * t)]
    a = np.stack(cols, axis=1)
    c, *_ = np.linalg.lstsq(a, y, rcond=None)
    detrended = y - a[:, :npoly + 1] @ c[:npoly + 1]
    resid = y - a @ c
    amps = np.array([np.hypot(c[npoly + 1 + 2 * h], c[npoly + 2 + 2 * h]) for h in range(nh)])
    return amps, 1.0 - resid.var() / detrended.var()


def test_regular_head_waves_distorted_sinusoid(model, trimmed):
    sea = regular_head_sea(1)
    traj = simulate(model, sea, None, 20.0, 0.01, initial=trimmed)
    assert np.isfinite(traj.x).all() and np.isfinite(traj.sensors).all() and np.isfinite(traj.tau_hull).all()
    fe = encounter_hz(trimmed.speed)
    # analyse 1-8 s: open loop the craft has no height hold and drifts down (see report), touching the
    # water with its keel after ~9 s; the window ends before that
    sl = (traj.t >= 1.0) & (traj.t <= 8.0)
    assert not traj.hull_contact[0, sl].any()
    t = traj.t[sl]
    out = {}
    for name in ("az_steering", "az_cg", "theta", "bow_height"):
        amps, r2 = _harmonics(t, traj.sensor(name)[0, sl], fe)
        out[name] = (amps, r2)
        print(f"{name}: harmonic amplitudes at {fe:.3f} Hz x (1, 2, 3) = {amps}, R^2 = {r2:.3f}")
    amps, r2 = out["az_steering"]
    assert r2 > 0.85  # the response is periodic at the encounter frequency ...
    assert amps[0] > 5 * amps[1:].max()  # ... dominated by the fundamental ...
    assert amps[1] > 0.01 * amps[0]  # ... and visibly distorted (nonlinear foil forces)
    assert out["theta"][1] > 0.85
    # periodogram peak of the acceleration at the encounter frequency
    y = traj.sensor("az_steering")[0, sl]
    y = y - np.polyval(np.polyfit(t, y, 2), t)
    f = np.fft.rfftfreq(8 * y.size, 0.01)
    p = np.abs(np.fft.rfft(y * np.hanning(y.size), 8 * y.size))
    assert abs(f[np.argmax(p)] - fe) < 0.05
    print("broach events", traj.broach_events, "hull contact events", traj.hull_contact_events,
          "min keel clearance", traj.keel_clearance.min())
