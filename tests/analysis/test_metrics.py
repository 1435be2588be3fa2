import math

import numpy as np
import pytest

from hydrofoil_env.analysis.metrics import (
    mean_frequency_hz,
    msi_pct,
    peak_frequency_hz,
    response_stats,
    significant_amplitude,
)
from hydrofoil_env.constants import G


def test_sine_statistics():
    dt = 0.01
    t = np.arange(0, 600, dt)
    x = 2.0 * np.sin(2 * np.pi * 0.4 * t) + 1.0
    st = response_stats(x, dt)
    assert st["rms"] == pytest.approx(2.0 / math.sqrt(2), rel=1e-3)
    assert st["sig"] == pytest.approx(2 * st["rms"])
    assert significant_amplitude(x) == pytest.approx(st["sig"])
    assert st["max"] == pytest.approx(2.0, rel=1e-3)
    assert st["peak_hz"] == pytest.approx(0.4, abs=1 / 60)
    assert mean_frequency_hz(x, dt) == pytest.approx(0.4, abs=0.02)


def test_gaussian_significant_amplitude_is_mean_of_highest_third():
    # narrow-band Gaussian: mean of the highest third of the peaks ~ 2 sigma (Rayleigh)
    rng = np.random.default_rng(0)
    dt = 0.05
    t = np.arange(0, 20000, dt)
    w = rng.standard_normal(t.size)
    from scipy import signal

    b, a = signal.butter(2, [0.38, 0.42], btype="band", fs=1 / dt)
    x = signal.lfilter(b, a, w)
    pk = signal.find_peaks(x)[0]
    amps = np.sort(x[pk])[::-1]
    h13 = amps[: len(amps) // 3].mean()
    assert h13 == pytest.approx(significant_amplitude(x), rel=0.05)
    assert peak_frequency_hz(x, dt) == pytest.approx(0.4, abs=0.03)


def test_msi_matches_physics_sheet():
    # physics.md section 4: sigma 1.079 m/s^2 -> 15 % at 0.3 Hz, 6.4 % at 0.4 Hz, 2.1 % at 0.5 Hz
    assert msi_pct(1.079, 0.3) == pytest.approx(15.0, abs=1.0)
    assert msi_pct(1.079, 0.4) == pytest.approx(6.4, abs=0.5)
    assert msi_pct(1.079, 0.5) == pytest.approx(2.1, abs=0.3)
    assert msi_pct(0.0, 0.4) == 0.0
    assert msi_pct(1.0, 0.4) < msi_pct(2.0, 0.4)
    assert 0.0 <= msi_pct(5 * G, 0.2) <= 100.0


def test_bad_inputs_name_the_argument():
    with pytest.raises(ValueError, match="x must"):
        response_stats(np.zeros(5), 0.01)
    with pytest.raises(ValueError, match="dt"):
        response_stats(np.zeros(100), 0.0)
    assert math.isnan(response_stats(np.zeros(100), 0.01)["peak_hz"])
