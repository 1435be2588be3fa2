"""Sensors: the clean readings come from the core's diagnostics; this adds seeded noise and lag.

Channels (``SENSOR_NAMES``), all SI: vertical gyro phi, theta [rad]; rate gyros p, q, r [rad/s];
vertical accelerometers at the CG, steering station, forward and aft stations [m/s^2] (reading =
-(body-z specific force) - g: zero in level unaccelerated flight, + = accelerating up); bow height
sensor [m] (vertical distance from the sensor down to the local instantaneous water surface);
speed log [m/s] (body surge speed through the water).

Noise is white Gaussian with the rms of :class:`~hydrofoil_env.craft.params.SensorParams`, drawn
from the caller's ``numpy.random.Generator``; the lag is a first-order filter with time constant
``SensorParams.lag`` discretised exactly for the sample interval.
"""

from __future__ import annotations

import math

import numpy as np

from ..frames import point_depth
from .layout import N_SENS, SENSOR_NAMES
from .model import P_SENSOR_LAG, CraftModel

__all__ = ["SENSOR_NAMES", "SensorFilter", "sensor_index", "surface_under_bow_sensor"]


def surface_under_bow_sensor(model: CraftModel, eta: np.ndarray, bow_height: np.ndarray) -> np.ndarray:
    """Surface elevation under the bow height sensor [m] (up +) from its reading and the pose.

    The sensor measures the vertical distance down to the local surface, so
    zeta = -bow_height - z_sensor with z_sensor the sensor's NED depth (its body offset rotated by
    pitch and roll).

    Args:
        model: The craft (its bow-sensor offset, ``model.sens[0]``).
        eta: (..., 6) pose [x, y, z, phi, theta, psi] (NED, z down) [m, rad].
        bow_height: (...) bow-sensor readings [m].
    """
    sx, sy, sz = np.asarray(model.sens)[0]
    phi, th = eta[..., 3], eta[..., 4]
    z_sensor = point_depth(eta[..., 2], sx, sy, sz, np.cos(phi), np.sin(phi), np.cos(th), np.sin(th))
    return -bow_height - z_sensor


def sensor_index(name: str) -> int:
    """Column of sensor ``name`` in sensor arrays.

    Raises:
        ValueError: for an unknown name.
    """
    if name not in SENSOR_NAMES:
        raise ValueError(f"sensor must be one of {', '.join(SENSOR_NAMES)}, got {name!r}")
    return SENSOR_NAMES.index(name)


class SensorFilter:
    """Seeded noise + first-order lag applied to clean sensor samples of n craft.

    The filter state (the lagged value) is the only state; it is explicit and per instance.

    Args:
        model: The craft model (noise rms and lag from its SensorParams).
        rng: Noise source; ``None`` = no noise.
        dt: Sample interval [s].
    """

    def __init__(self, model: CraftModel, rng: np.random.Generator | None, dt: float) -> None:
        self._sigma = np.asarray(model.sensor_noise, dtype=float)
        lag = float(model.scal[P_SENSOR_LAG])
        self._a = math.exp(-dt / lag) if lag > 0.0 else 0.0
        self._rng = rng
        self._y: np.ndarray | None = None

    def __call__(self, clean: np.ndarray) -> np.ndarray:
        """Measured readings (n, 11) from clean readings (n, 11); returns a new array."""
        clean = np.asarray(clean, dtype=float)
        if clean.shape[-1] != N_SENS:
            raise ValueError(f"clean sensor array must end in {N_SENS} channels, got {clean.shape}")
        y = clean if self._y is None or self._a == 0.0 else self._a * self._y + (1.0 - self._a) * clean
        self._y = y
        if self._rng is not None and self._sigma.any():
            return y + self._rng.standard_normal(clean.shape) * self._sigma
        return y.copy()
