"""Spectral sea: earth-frame superposition of random Airy components (physics.md 3.6).

Frames and heading as in :mod:`hydrofoil_env.sea.regular`: earth NED, the craft starts at the origin
on course 0 (+x, north); the wave heading psi is relative to the course (0 = head sea) and the waves
travel toward the earth direction chi = pi - psi (the sign that reproduces eq 8's - l_Y sin psi).

Realisation (drawn once, at construction, from the caller's ``np.random.Generator``):

* Band: the interval holding ``energy`` (default 99.9 %) of m0, equal tails
  (:meth:`WaveSpectrum.omega_range`), split into ``n_components`` bins of equal energy (default) or
  equal width. Each component's frequency is drawn uniformly inside its bin, so the frequencies are
  incommensurate and the record does not repeat within an episode.
* Amplitude a_i = sqrt(2 S(omega_i) d omega_i) (d omega_i: bin width), phase uniform in [0, 2 pi),
  deep-water wavenumber k_i = omega_i^2 / g.
* Direction: long-crested by default (all toward chi). With ``spreading_s = s`` each component gets
  its own direction from the cos-2s distribution D(theta) ~ cos^{2s}((theta - chi) / 2) on
  (-pi, pi] (sampled exactly: (1 + sin((theta - chi) / 2)) / 2 ~ Beta(s + 1/2, s + 1/2)). S(omega)
  is then the direction-integrated spectrum: spreading only redistributes the components over
  directions, so m0 (and the point spectrum at a fixed point) is unchanged. Relation to physics.md
  3.1/3.6: its cos^2(theta - theta0) spreading on |theta - theta0| <= pi/2 is the same idea (the
  paper's C1 = (pi/2) C already lumps that directional integral into the long-crested spectrum, so
  S(omega) is used unchanged); cos^2 has mean resultant length E[cos(theta - theta0)] = 8 / (3 pi)
  = 0.849, which cos-2s matches at s/(s+1) = 0.849, i.e. s = 5.6 (s = 5.4 matches its second
  circular moment E[cos 2(theta - theta0)] = 1/2). Use ``spreading_s`` near 5.5 for "physics.md
  cos^2". One direction per component (single summation) gives the right point and directional
  spectra; it is not a full double-summation field.

Kernels. The field is exported unchanged to the craft core (mode 0 ``SeaView``, contract kernel
:func:`~hydrofoil_env.sea.kinematics.components_point`). This module adds faster evaluations of
*the same contract* (documented new functions; the contract kernel is untouched):

* :func:`components_point_fast`: a drop-in for ``components_point`` (same signature and result),
  and :func:`components_point_fast_row` on row i of the (n, N) arrays (no slicing). The
  per-component sin, cos and exp are computed branch-free (Cody-Waite reduction modulo pi/2
  with the Cephes sin/cos polynomials; exp(-k d) by a degree-16 Taylor series of exp(-k d / 128)
  and seven squarings), which lets LLVM vectorise the element-wise phasor passes. The kernels use
  no fastmath (issue 17): the component sums run in source order, so every compiled copy of a
  kernel (fresh or loaded from the numba cache, standalone or linked into a caller) gives the same
  bits. Agreement with it: a few ulp of the phase argument (~1e-15 near the
  origin; the argument itself carries ~1e-16 |arg| rounding in both kernels); exp(-k d) to 1e-13
  relative for k d <= 64, clamped at exp(-64) beyond (below 2e-28 of the surface value).
* :func:`components_craft_into` / :func:`components_craft`: all P points of one craft at one time.
* :func:`components_line_into`: a straight row of equally spaced points (foil strips) by phasor
  recurrence along the row, exact to rounding; :func:`components_line_row` the same on row i of
  the (n, N) arrays with precomputed constants (:func:`line_constants`), used by the craft core for
  the foil strips and hull stations; :func:`components_line_row_attached` also samples points at one
  fixed shift from row points (the craft's strut sample points above the foil strips) from the row's
  phasors and the shift factors of :func:`shift_phasors`.
* :func:`components_craft_batch` (serial) and :func:`components_craft_batch_parallel` (prange)
  over n craft; :func:`sea_points_into`: ``sea_at`` for all points of a craft, any view mode.
"""

from __future__ import annotations

import math
from dataclasses import KW_ONLY, InitVar, dataclass, field, fields

import numpy as np

from ..caches import Memo
from ..constants import G
from ..validation import check_choice, check_finite, check_range
from .core_view import SeaView, components_view
from .regular import _check_count, _sample, _time_axis
from .spectra import WaveSpectrum, cumulative_energy
from .spectral_kernels import (  # noqa: F401 - re-exported
    _track_kernel,
    components_craft,
    components_craft_batch,
    components_craft_batch_parallel,
    components_craft_into,
    components_line_into,
    components_line_row,
    components_line_row_attached,
    components_point_fast,
    components_point_fast_row,
    line_constants,
    sea_points_into,
    shift_phasors,
)

BINNINGS = ("equal_energy", "equal_width")
"""Frequency binnings of :class:`SpectralSea`."""

_EDGE_CACHE = Memo("sea.spectral._EDGE_CACHE", 64)
"""(spectrum key, energy, binning, count) -> read-only bin edges [rad/s] (:meth:`SpectralSea._bin_edges`).

Owner: this module. Lifetime: the 64 keys seen last, or until :func:`~hydrofoil_env.caches.clear_caches`."""


def _frozen(a: np.ndarray) -> np.ndarray:
    """A read-only contiguous float copy."""
    out = np.array(a, dtype=float, order="C")
    out.setflags(write=False)
    return out


@dataclass(frozen=True, slots=True, eq=False)
class SpectralSea:
    """Random earth-frame sea of ``n_components`` Airy components per craft (physics.md 3.6).

    Args:
        spectrum: Earth-frame (direction-integrated) variance spectrum.
        heading: Mean wave heading psi relative to the course [rad], 0 = head sea.
        rng: Generator for all random draws (frequency jitter, phases, directions); consumed at
            construction, in that order, so long- and short-crested seas of one seed share
            frequencies, amplitudes and phases.
        n: Number of craft; each gets an independent realisation (row).
        n_components: Components per craft.
        spreading_s: cos-2s spreading exponent s > 0, or None for a long-crested sea.
        binning: ``"equal_energy"`` or ``"equal_width"`` frequency bins.
        energy: Fraction of m0 held by the synthesised band (equal tails).

    Attributes:
        amp, omega, kx, ky, phase: (n, N) read-only component arrays in the kernel convention
            [m, rad/s, rad/m, rad/m, rad].
        direction: (n, N) earth direction of travel of each component [rad] (0 = north).
        band: (lo, hi) synthesised frequency band [rad/s].
    """

    spectrum: WaveSpectrum
    _: KW_ONLY
    heading: float
    rng: InitVar[np.random.Generator]
    n: int = 1
    n_components: int = 200
    spreading_s: float | None = None
    binning: str = "equal_energy"
    energy: float = 0.999
    amp: np.ndarray = field(init=False, repr=False)
    omega: np.ndarray = field(init=False, repr=False)
    kx: np.ndarray = field(init=False, repr=False)
    ky: np.ndarray = field(init=False, repr=False)
    phase: np.ndarray = field(init=False, repr=False)
    direction: np.ndarray = field(init=False, repr=False)
    band: tuple[float, float] = field(init=False)

    kind = "spectral"

    def __post_init__(self, rng: np.random.Generator) -> None:
        if not isinstance(self.spectrum, WaveSpectrum):
            raise ValueError(f"spectrum must be a WaveSpectrum, got {type(self.spectrum).__name__}")
        check_finite("heading", self.heading)
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        n = _check_count("n", self.n)
        n_comp = _check_count("n_components", self.n_components)
        if n_comp > 100_000:
            raise ValueError(f"n_components must be <= 100000, got {n_comp}")
        if self.spreading_s is not None:
            check_range("spreading_s", self.spreading_s, 0.0, 1000.0, lo_open=True)
        check_choice("binning", self.binning, BINNINGS)
        check_range("energy", self.energy, 0.5, 1.0, hi_open=True)

        edges = self._bin_edges(n_comp)
        width = np.diff(edges)
        omega = edges[:-1] + rng.random((n, n_comp)) * width
        phase = rng.uniform(0.0, 2.0 * math.pi, (n, n_comp))
        chi0 = math.pi - self.heading
        if self.spreading_s is None:
            chi = np.full((n, n_comp), chi0)
        else:
            b = rng.beta(self.spreading_s + 0.5, self.spreading_s + 0.5, (n, n_comp))
            chi = chi0 + 2.0 * np.arcsin(2.0 * b - 1.0)
        amp = np.sqrt(2.0 * self.spectrum.density(omega) * width)
        k = omega**2 / G
        for name, value in (
            ("amp", amp),
            ("omega", omega),
            ("kx", k * np.cos(chi)),
            ("ky", k * np.sin(chi)),
            ("phase", phase),
            ("direction", chi),
        ):
            object.__setattr__(self, name, _frozen(value))
        object.__setattr__(self, "band", (float(edges[0]), float(edges[-1])))

    def __getstate__(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def __setstate__(self, state: dict) -> None:
        for name, value in state.items():
            object.__setattr__(self, name, _frozen(value) if isinstance(value, np.ndarray) else value)

    def _bin_edges(self, n_comp: int) -> np.ndarray:
        """Bin edges [rad/s] over the band holding ``energy`` of m0 (nominal band for a calm sea).

        Cached (read-only) per spectrum, energy, binning and count: ~2 ms per realisation otherwise,
        which dominated an env reset.
        """
        key = (*self.spectrum.key, self.energy, self.binning, n_comp)
        edges = _EDGE_CACHE.lookup(key)
        if edges is None:
            edges = _EDGE_CACHE.store(key, _frozen(self._compute_bin_edges(n_comp)))
        return edges

    def _compute_bin_edges(self, n_comp: int) -> np.ndarray:
        spec = self.spectrum
        if spec.hs == 0.0:
            return np.linspace(0.5 * spec.omega_peak, 3.0 * spec.omega_peak, n_comp + 1)
        lo, hi = spec.omega_range(self.energy)
        if self.binning == "equal_width":
            return np.linspace(lo, hi, n_comp + 1)
        grid = spec.omega_grid()
        cum = cumulative_energy(spec, grid)
        c_lo, c_hi = np.interp([lo, hi], grid, cum)
        inner = np.interp(np.linspace(c_lo, c_hi, n_comp + 1)[1:-1], cum, grid)
        return np.concatenate(([lo], inner, [hi]))

    @property
    def mean_direction(self) -> float:
        """Mean earth direction of wave travel chi = pi - psi [rad]."""
        return math.pi - self.heading

    @property
    def m0(self) -> float:
        """Target zeroth moment of the spectrum [m^2]."""
        return self.spectrum.m0_closed_form

    @property
    def m0_realised(self) -> np.ndarray:
        """(n,) variance of each realisation, sum a_i^2 / 2 [m^2]."""
        return 0.5 * np.sum(self.amp**2, axis=1)

    def core_view(self) -> SeaView:
        """Mode-0 :class:`SeaView` with ``n_components`` components per craft (writeable copies)."""
        return components_view(*(np.array(a) for a in (self.amp, self.omega, self.kx, self.ky, self.phase)))

    def sample(self, t: float | np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Elevation and NED orbital velocity at NED points with the contract kernel.

        Args:
            t: Time [s], scalar or (n,).
            points: (n, P, 3) or (P, 3) NED points [m].

        Returns:
            zeta (n, P) [m] (up) and vel (n, P, 3) NED [m/s].
        """
        arrays = (self.amp, self.omega, self.kx, self.ky, self.phase)
        return _sample(arrays, self.n, t, points)

    def track(
        self,
        duration: float,
        dt: float,
        *,
        speed: float,
        depth: float,
        heading_rate: float = 0.0,
        craft: int = 0,
    ) -> dict[str, np.ndarray]:
        """The sea seen by a point starting at the origin on course 0, at constant speed and turn rate.

        The point follows course(t) = r t (r > 0 turns to starboard, toward +y):
        x = (U / r) sin(r t), y = (2 U / r) sin^2(r t / 2) (straight along +x for r = 0). The field
        is evaluated exactly at the moving point (:func:`components_craft`), so turns are valid.

        Args:
            duration: Record length [s] (``round(duration / dt)`` samples from t = 0).
            dt: Sample step [s].
            speed: Point speed U [m/s] (>= 0).
            depth: Depth below the mean surface for the orbital velocity [m] (>= 0).
            heading_rate: Constant turn rate r [rad/s].
            craft: Which realisation (row) to use.

        Returns:
            Dict of (T,) arrays: ``t`` [s], ``x``, ``y`` [m], ``course`` [rad], ``elevation`` [m]
            at the surface point, ``u`` [m/s] along the mean direction of wave travel chi and ``w``
            [m/s] up at ``depth``.
        """
        u_pt = check_range("speed", speed, 0.0, unit="m/s")
        s = check_range("depth", depth, 0.0, unit="m")
        r = check_range("heading_rate", heading_rate, -2.0, 2.0, unit="rad/s")
        if isinstance(craft, bool) or not isinstance(craft, (int, np.integer)) or not 0 <= craft < self.n:
            raise ValueError(f"craft must be an integer in [0, {self.n}), got {craft!r}")
        t = _time_axis(duration, dt)
        course = r * t
        if r == 0.0:
            x, y = u_pt * t, np.zeros_like(t)
        else:
            x = (u_pt / r) * np.sin(course)
            y = (2.0 * u_pt / r) * np.sin(0.5 * course) ** 2
        chi = self.mean_direction
        elev, u, w = _track_kernel(
            self.amp[craft], self.omega[craft], self.kx[craft], self.ky[craft], self.phase[craft],
            t, x, y, s, math.cos(chi), math.sin(chi),
        )
        return {"t": t, "x": x, "y": y, "course": course, "elevation": elev, "u": u, "w": w}


__all__ = [
    "BINNINGS",
    "SpectralSea",
    "components_craft",
    "components_craft_batch",
    "components_craft_batch_parallel",
    "components_craft_into",
    "components_line_into",
    "components_line_row",
    "components_line_row_attached",
    "components_point_fast",
    "components_point_fast_row",
    "line_constants",
    "sea_points_into",
    "shift_phasors",
]
