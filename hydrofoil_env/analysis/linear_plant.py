"""A linear test plant with a known transfer function, for checking the superposition machinery.

:class:`LinearPlant` is a single-input, multi-output discrete-time state-space system. The input is
the wave elevation zeta [m]. It is built from a continuous system by zero-order-hold
discretisation at the sample step ``dt``. Its exact frequency response for sampled input is the
discrete one, ``C (e^{j w dt} I - Ad)^-1 Bd + D`` (:meth:`LinearPlant.frequency_response`), so
the recovered H can be compared to rounding. :func:`second_order_plant` gives a plant whose outputs
look like the craft's: a damped heave mode, its acceleration, and a lagged pitch.
:func:`sine_record` and :func:`random_record` feed it the same inputs the craft sees and return
:class:`~hydrofoil_env.analysis.superposition.ResponseRecord` objects.

The plant needs no craft: it stands in for the simulator, so the tests of the method run in
milliseconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..validation import check_positive
from .superposition import ResponseRecord

__all__ = ["LinearPlant", "random_record", "second_order_plant", "sine_record"]


@dataclass(frozen=True, slots=True, kw_only=True)
class LinearPlant:
    """x[k+1] = Ad x[k] + Bd u[k],  y[k] = C x[k] + D u[k]  (u = wave elevation [m]).

    Attributes:
        Ad: (nx, nx) state matrix.
        Bd: (nx, 1) input matrix.
        C: (ny, nx) output matrix.
        D: (ny, 1) feed-through.
        dt: Sample step [s].
        names: (ny,) output names.
    """

    Ad: np.ndarray
    Bd: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float
    names: tuple[str, ...]

    @classmethod
    def from_continuous(cls, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, dt: float,
                        names: tuple[str, ...]) -> LinearPlant:
        """Zero-order-hold discretisation of a continuous (A, B, C, D) at step ``dt`` [s]."""
        check_positive("dt", dt, unit="s")
        Ad, Bd, Cd, Dd, _ = signal.cont2discrete((A, B, C, D), dt, method="zoh")
        if len(names) != Cd.shape[0]:
            raise ValueError(f"names must have one name per output ({Cd.shape[0]}), got {len(names)}")
        return cls(Ad=np.asarray(Ad), Bd=np.asarray(Bd), C=np.asarray(Cd), D=np.asarray(Dd), dt=float(dt),
                   names=tuple(names))

    def frequency_response(self, f_hz: np.ndarray) -> dict[str, np.ndarray]:
        """Exact discrete-time response to sampled input at ``f_hz`` [Hz]: name -> (F,) complex."""
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        nx = self.Ad.shape[0]
        out = np.empty((self.C.shape[0], f.size), complex)
        for i, fi in enumerate(f):
            z = np.exp(2j * math.pi * fi * self.dt)
            out[:, i] = (self.C @ np.linalg.solve(z * np.eye(nx) - self.Ad, self.Bd) + self.D)[:, 0]
        return {m: out[j] for j, m in enumerate(self.names)}

    def respond(self, u: np.ndarray) -> dict[str, np.ndarray]:
        """Outputs for inputs u (n, T) from a zero state: name -> (n, T)."""
        u = np.atleast_2d(np.asarray(u, dtype=float))
        num, den = signal.ss2tf(self.Ad, self.Bd, self.C, self.D)
        return {m: signal.lfilter(num[j], den, u, axis=-1) for j, m in enumerate(self.names)}

    def record(self, t: np.ndarray, u: np.ndarray) -> ResponseRecord:
        """A :class:`ResponseRecord` of the plant driven by u (n, T) sampled at ``t`` (T,) [s]."""
        u = np.atleast_2d(np.asarray(u, dtype=float))
        return ResponseRecord(t=np.asarray(t, dtype=float), dt=self.dt, elevation=u, responses=self.respond(u),
                              broached=np.zeros(u.shape + (3,), bool))


def second_order_plant(dt: float = 0.01, *, f_n_hz: float = 0.45, zeta: float = 0.25,
                       pitch_lag_s: float = 0.4) -> LinearPlant:
    """A craft-like test plant: heave h'' + 2 zeta w_n h' + w_n^2 h = w_n^2 zeta_w, plus two outputs.

    Outputs: ``heave`` h [m], ``az`` = h'' [m/s^2], and ``pitch`` = first-order lag (time constant
    ``pitch_lag_s``) of 0.02 h' [rad]. The known continuous transfer functions are
    H_heave = w_n^2 / (s^2 + 2 zeta w_n s + w_n^2), H_az = s^2 H_heave and
    H_pitch = 0.02 s H_heave / (1 + T s). The discretised plant's exact response is
    :meth:`LinearPlant.frequency_response`.
    """
    wn = 2.0 * math.pi * check_positive("f_n_hz", f_n_hz, unit="Hz")
    z = check_positive("zeta", zeta)
    T = check_positive("pitch_lag_s", pitch_lag_s, unit="s")
    A = np.array([[0.0, 1.0, 0.0], [-wn**2, -2 * z * wn, 0.0], [0.0, 0.02 / T, -1.0 / T]])
    B = np.array([[0.0], [wn**2], [0.0]])
    C = np.array([[1.0, 0.0, 0.0], [-wn**2, -2 * z * wn, 0.0], [0.0, 0.0, 1.0]])
    D = np.array([[0.0], [wn**2], [0.0]])
    return LinearPlant.from_continuous(A, B, C, D, dt, ("heave", "az", "pitch"))


def sine_record(plant: LinearPlant, f_hz: np.ndarray, amplitude: float, duration: float) -> ResponseRecord:
    """The plant in n regular waves (one frequency per row), zeta = a sin(2 pi f t), from rest."""
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    t = plant.dt * np.arange(int(round(duration / plant.dt)) + 1)
    u = amplitude * np.sin(2.0 * math.pi * f[:, None] * t[None, :])
    return plant.record(t, u)


def random_record(plant: LinearPlant, elevation: np.ndarray) -> ResponseRecord:
    """The plant driven by one random elevation series (T,) [m]."""
    u = np.asarray(elevation, dtype=float)[None, :]
    return plant.record(plant.dt * np.arange(u.shape[1]), u)
