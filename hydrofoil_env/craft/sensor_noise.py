"""Sensor noise, the one model of the env and ``simulate``: a counter-based hash of (key, sample, channel).

Each craft row has a 63-bit key (:func:`draw_noise_keys`, drawn from the run's or episode's seeded
generator); the noise of sample k (the k-th measurement of the run: the env's agent step, or the
k-th call of :class:`~hydrofoil_env.craft.sensors.SensorFilter`) on channel c is a standard normal
draw from SplitMix64 hashes of (key, k, c) (Box-Muller) times the channel's rms. So the noise of a
row does not depend on the batch layout, the number of rows or the order of the calls, and the env
(``sensor_noise=True``), ``simulate`` and ``hydrofoil-eval`` draw the same noise from the same key.
"""

from __future__ import annotations

import numpy as np

__all__ = ["counter_normal", "draw_noise_keys", "sensor_noise"]

_KEY_HIGH = 2**63 - 1


def _splitmix(z: np.ndarray) -> np.ndarray:
    """SplitMix64 finaliser on uint64 arrays (wrapping arithmetic)."""
    with np.errstate(over="ignore"):
        z = z + np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return z ^ (z >> np.uint64(31))


def counter_normal(key: np.ndarray, step: np.ndarray, n_channels: int) -> np.ndarray:
    """(n, n_channels) standard normal draws from (key, step, channel) by hashing (Box-Muller)."""
    with np.errstate(over="ignore"):
        base = _splitmix(key.astype(np.uint64) ^ _splitmix(step.astype(np.uint64)))
        ch = np.arange(2 * n_channels, dtype=np.uint64)
        bits = _splitmix(base[:, None] + ch[None, :] * np.uint64(0xD1B54A32D192ED03))
    u = ((bits >> np.uint64(11)).astype(np.float64) + 0.5) * (1.0 / 9007199254740992.0)
    u1, u2 = u[:, :n_channels], u[:, n_channels:]
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)


def draw_noise_keys(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n,) uint64 noise keys drawn from ``rng`` (one ``integers`` draw per row, in row order)."""
    return np.array([rng.integers(0, _KEY_HIGH, dtype=np.int64) for _ in range(n)], dtype=np.uint64)


def sensor_noise(keys: np.ndarray, sample: np.ndarray, rms: np.ndarray) -> np.ndarray:
    """(n, channels) additive sensor noise of rows ``keys`` at their sample indices ``sample`` [SI].

    Args:
        keys: (n,) uint64 row keys (:func:`draw_noise_keys`).
        sample: (n,) sample index of each row (0 = the first measurement).
        rms: (channels,) noise rms per channel [m, rad, rad/s, m/s^2, m/s].
    """
    rms = np.asarray(rms, dtype=float)
    return counter_normal(np.asarray(keys), np.asarray(sample), rms.shape[0]) * rms
