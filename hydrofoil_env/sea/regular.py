"""Regular (sinusoidal) sea, paper "Sinusoidal Sea" eqs 1-10: one long-crested deep-water Airy wave.

Frames and heading. Earth NED (x north, y east, z down, mean surface z = 0); the craft starts at
the origin on course 0 (north, +x). ``heading`` psi is the wave direction relative to the course
(0 = head sea, pi = following sea); the earth direction the waves travel *toward* is chi = pi - psi.
Head sea: waves travel toward -x; psi = 90 deg: the waves come from port and travel toward +y
(starboard).

Check against eq 8. The single component is zeta = a cos(kx x + ky y - omega t + eps) with
(kx, ky) = k (cos chi, sin chi) = k (-cos psi, sin psi). A point moving with the craft at
(x, y) = (U t + l_X, l_Y) has phase

    k x cos chi + k y sin chi - omega t = -(2 pi / lambda) [(C + U cos psi) t + l_X cos psi - l_Y sin psi]
                                        = -Theta,

because omega = 2 pi C / lambda. Theta is exactly the bracket of eqs 8-10, *including the sign of
the - l_Y sin psi term*, which is what fixes chi = pi - psi (chi = pi + psi would flip it). With
eps = pi/2 - ``phase``, zeta = (H/2) cos(pi/2 - phase - Theta) = (H/2) sin(Theta + phase): for
``phase`` = 0 this is eq 8 and, at the height sensor (origin), eq 1/6 h = (H/2) sin(omega_e t) with
the signed encounter frequency omega_e = (2 pi / lambda)(C + U cos psi) (eqs 6-7).

Orbital velocity (kernel contract, :mod:`hydrofoil_env.sea.kinematics`): along the direction of wave
travel u = a omega e^{-kS} cos(.) = u_o e^{-2 pi S / lambda} sin(Theta) (eq 9, with U_EW read as the
component along the direction of wave travel) and up w = u_o e^{-2 pi S / lambda} cos(Theta)
(eq 10), u_o = omega H / 2 (eq 3) with the eq 5 depth decay; u lags w by 90 deg (eq 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import G
from ..validation import check_finite, check_positive, check_range
from .core_view import SeaView, components_view
from .kinematics import components_points

BREAKING_STEEPNESS = 1.0 / 7.0
"""Limiting steepness H / lambda of a deep-water wave (Stokes/Michell breaking limit) [-]."""


def _check_count(name: str, value: int) -> int:
    """Integer >= 1, else ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def _time_axis(duration: float, dt: float) -> np.ndarray:
    """Sample times 0, dt, ... [s] for ``round(duration / dt)`` samples (as :class:`CalmSea`)."""
    check_positive("duration", duration, unit="s")
    check_positive("dt", dt, unit="s")
    count = int(round(duration / dt))
    if count < 2:
        raise ValueError(f"duration / dt must give at least 2 samples, got duration={duration!r}, dt={dt!r}")
    return np.arange(count) * dt


@dataclass(frozen=True, slots=True, kw_only=True)
class RegularSea:
    """One long-crested sinusoidal wave in deep water (paper eqs 1-10), identical for ``n`` craft.

    Attributes:
        wave_height: Trough-to-crest height H [m] (> 0, H / lambda <= 1/7).
        wave_length: Wave length lambda [m] (> 0).
        heading: Wave heading psi relative to the course [rad], 0 = head sea, pi = following.
        n: Number of craft (rows of the core view).
        phase: Extra phase [rad]: the height sensor sees (H/2) sin(omega_e t + phase).
    """

    wave_height: float
    wave_length: float
    heading: float
    n: int = 1
    phase: float = 0.0

    kind = "regular"

    def __post_init__(self) -> None:
        h = check_positive("wave_height", self.wave_height, unit="m")
        lam = check_positive("wave_length", self.wave_length, unit="m")
        check_finite("heading", self.heading)
        check_finite("phase", self.phase)
        _check_count("n", self.n)
        if h / lam > BREAKING_STEEPNESS:
            raise ValueError(
                f"wave_height / wave_length must be <= 1/7 (breaking limit), got {h}/{lam} = {h / lam:.4g}"
            )

    @property
    def amplitude(self) -> float:
        """Wave amplitude H / 2 [m]."""
        return 0.5 * self.wave_height

    @property
    def wavenumber(self) -> float:
        """Deep-water wavenumber k = 2 pi / lambda [rad/m]."""
        return 2.0 * math.pi / self.wave_length

    @property
    def celerity(self) -> float:
        """Wave celerity C = sqrt(g lambda / 2 pi) [m/s] (eq 2)."""
        return math.sqrt(G * self.wave_length / (2.0 * math.pi))

    @property
    def omega(self) -> float:
        """Wave frequency omega = 2 pi C / lambda [rad/s] (eq 1)."""
        return 2.0 * math.pi * self.celerity / self.wave_length

    @property
    def period(self) -> float:
        """Wave period 2 pi / omega [s]."""
        return 2.0 * math.pi / self.omega

    @property
    def steepness(self) -> float:
        """Steepness H / lambda [-]."""
        return self.wave_height / self.wave_length

    @property
    def orbital_velocity(self) -> float:
        """Surface orbital velocity u_o = omega H / 2 [m/s] (eq 3)."""
        return self.omega * self.amplitude

    @property
    def direction(self) -> float:
        """Earth direction the waves travel toward, chi = pi - psi [rad] (0 = north, pi/2 = east)."""
        return math.pi - self.heading

    def decay(self, depth: float) -> float:
        """Orbital-velocity decay factor exp(-2 pi S / lambda) at ``depth`` S >= 0 [m] (eq 5)."""
        s = check_range("depth", depth, 0.0, unit="m")
        return math.exp(-self.wavenumber * s)

    def encounter_frequency(self, speed: float) -> float:
        """Signed encounter frequency (2 pi / lambda)(C + U cos psi) [rad/s] (eqs 6-7).

        Negative when the craft overtakes the waves (following seas with U |cos psi| > C): the
        height sensor then sees the wave with its time sense reversed.

        Args:
            speed: Craft speed U [m/s].
        """
        u = check_finite("speed", speed)
        return self.wavenumber * (self.celerity + u * math.cos(self.heading))

    def component_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(amp, omega, kx, ky, phase), each (n, 1), in the kernel convention [m, rad/s, rad/m, rad/m, rad]."""
        k, chi = self.wavenumber, self.direction
        shape = (self.n, 1)
        return (
            np.full(shape, self.amplitude),
            np.full(shape, self.omega),
            np.full(shape, k * math.cos(chi)),
            np.full(shape, k * math.sin(chi)),
            np.full(shape, 0.5 * math.pi - self.phase),
        )

    def core_view(self) -> SeaView:
        """Mode-0 :class:`SeaView` with one component per craft."""
        return components_view(*self.component_arrays())

    def sample(self, t: float | np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Elevation and NED orbital velocity at NED points (reference evaluation, not the hot path).

        Args:
            t: Time [s], scalar or (n,).
            points: (n, P, 3) or (P, 3) NED points [m] (z down, 0 = mean surface).

        Returns:
            zeta (n, P) [m] (up) and vel (n, P, 3) NED [m/s].
        """
        return _sample(self.component_arrays(), self.n, t, points)

    def track(self, duration: float, dt: float, *, speed: float, depth: float) -> dict[str, np.ndarray]:
        """The sea seen by a point moving at ``speed`` on course 0 from the origin.

        Args:
            duration: Record length [s] (``round(duration / dt)`` samples from t = 0).
            dt: Sample step [s].
            speed: Point speed U [m/s] (>= 0).
            depth: Depth S below the mean surface for the orbital velocity [m] (>= 0).

        Returns:
            Dict of (T,) arrays: ``t`` [s], ``x`` [m] (north), ``elevation`` [m] at the surface
            point, ``u`` [m/s] along the direction of wave travel and ``w`` [m/s] up at ``depth``.
        """
        u_pt = check_range("speed", speed, 0.0, unit="m/s")
        s = check_range("depth", depth, 0.0, unit="m")
        t = _time_axis(duration, dt)
        x = u_pt * t
        chi = self.direction
        amp, om, kx, ky, ph = (a[:1] for a in self.component_arrays())
        pts = np.zeros((t.size, 2, 3))
        pts[:, :, 0] = x[:, None]
        pts[:, 1, 2] = s
        reps = np.broadcast_to
        zeta, vel = components_points(
            np.ascontiguousarray(reps(amp, (t.size, 1))),
            np.ascontiguousarray(reps(om, (t.size, 1))),
            np.ascontiguousarray(reps(kx, (t.size, 1))),
            np.ascontiguousarray(reps(ky, (t.size, 1))),
            np.ascontiguousarray(reps(ph, (t.size, 1))),
            t,
            pts,
        )
        u_h = vel[:, 1, 0] * math.cos(chi) + vel[:, 1, 1] * math.sin(chi)
        return {"t": t, "x": x, "elevation": zeta[:, 0], "u": u_h, "w": -vel[:, 1, 2]}


def _sample(arrays, n: int, t, points) -> tuple[np.ndarray, np.ndarray]:
    """Evaluate component arrays (n, N) at times ``t`` and points (n, P, 3) or (P, 3)."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 2:
        pts = np.broadcast_to(pts, (n,) + pts.shape)
    if pts.ndim != 3 or pts.shape[0] != n or pts.shape[2] != 3:
        raise ValueError(f"points must have shape (P, 3) or ({n}, P, 3), got {np.shape(points)}")
    tt = np.broadcast_to(np.asarray(t, dtype=float), (n,))
    if not np.all(np.isfinite(tt)) or not np.all(np.isfinite(pts)):
        raise ValueError("t and points must be finite")
    return components_points(*arrays, np.ascontiguousarray(tt), np.ascontiguousarray(pts))


__all__ = ["BREAKING_STEEPNESS", "RegularSea"]
