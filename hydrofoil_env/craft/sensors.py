"""Sensors: the clean readings come from the core's diagnostics; this adds seeded noise and lag.

Channels (``SENSOR_NAMES``), all SI: vertical gyro phi, theta [rad]; rate gyros p, q, r [rad/s];
vertical accelerometers at the CG, steering station, forward and aft stations [m/s^2] (reading =
-(body-z specific force) - g: zero in level unaccelerated flight, + = accelerating up); bow height
sensor [m] (vertical distance from the sensor down to the local instantaneous water surface);
speed log [m/s] (body surge speed through the water).

Noise is white Gaussian with the rms of :class:`~hydrofoil_env.craft.params.SensorParams`, from
the counter-based model of :mod:`~hydrofoil_env.craft.sensor_noise` (a hash of each row's key, the
sample index and the channel: the environment's noise, drawn identically here); the lag is a
first-order filter with time constant ``SensorParams.lag`` discretised exactly for the sample
interval (the environment requires lag 0).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..frames import point_depth
from .layout import N_SENS, SENSOR_NAMES
from .model import P_SENSOR_LAG, CraftModel
from .sensor_noise import sensor_noise

__all__ = ["SENSOR_NAMES", "SensorFilter", "accel_reading", "sensor_index", "surface_under_bow_sensor"]


@njit(cache=True, nogil=True)
def accel_reading(r, dvx, dvy, dvz, dp, dq, dr, uu, vv, ww, p, q, rr, gbz, g):
    """Vertical accelerometer at body offset r: -(specific force)_z - g [m/s^2], + = up."""
    rx, ry, rz = r[0], r[1], r[2]
    # velocity of the point in body axes
    vpx = uu + q * rz - rr * ry
    vpy = vv + rr * rx - p * rz
    # a_z = vdot_z + (wdot x r)_z + (w x v_p)_z
    az = dvz + dp * ry - dq * rx + p * vpy - q * vpx
    return gbz - az - g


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

    The state is the lagged value and the sample counter; both are explicit and per instance.
    Sample k (the k-th call, from 0) of row i gets the noise
    ``sensor_noise(keys[i], k, rms)``: the environment's noise of agent step k for the same key.

    Args:
        model: The craft model (noise rms and lag from its SensorParams).
        keys: (n,) uint64 noise keys of the rows (:func:`~hydrofoil_env.craft.sensor_noise.draw_noise_keys`),
            or ``None`` = no noise.
        dt: Sample interval [s].
    """

    def __init__(self, model: CraftModel, keys: np.ndarray | None, dt: float) -> None:
        self._sigma = np.asarray(model.sensor_noise, dtype=float)
        lag = float(model.scal[P_SENSOR_LAG])
        self._a = math.exp(-dt / lag) if lag > 0.0 else 0.0
        self._keys = None if keys is None else np.asarray(keys, dtype=np.uint64).reshape(-1)
        self._k = 0
        self._y: np.ndarray | None = None

    def __call__(self, clean: np.ndarray) -> np.ndarray:
        """Measured readings (n, 11) from clean readings (n, 11); returns a new array."""
        clean = np.asarray(clean, dtype=float)
        if clean.ndim != 2 or clean.shape[-1] != N_SENS:
            raise ValueError(f"clean sensor array must be (n, {N_SENS}), got {clean.shape}")
        y = clean if self._y is None or self._a == 0.0 else self._a * self._y + (1.0 - self._a) * clean
        self._y = y
        k = self._k
        self._k += 1
        if self._keys is not None and self._sigma.any():
            if self._keys.shape[0] != clean.shape[0]:
                raise ValueError(f"{self._keys.shape[0]} noise keys for {clean.shape[0]} craft")
            return y + sensor_noise(self._keys, np.full(clean.shape[0], k, dtype=np.int64), self._sigma)
        return y.copy()
