"""Spectral sea: earth-frame superposition of random Airy components (physics.md 3.6).

Frames and heading as in :mod:`hydrofoil_env.sea.regular`: earth NED, the craft starts at the origin
on course 0 (+x, north); the wave heading psi is relative to the course (0 = head sea) and the waves
travel toward the earth direction chi = pi - psi (the sign that reproduces eq 8's - l_Y sin psi).

Realisation (drawn once, at construction, from the caller's ``np.random.Generator``):

* Bins (``binning="encounter"``, the default; :func:`encounter_bins`): dense in *encounter*
  frequency omega_e = |omega + omega^2 U cos(psi) / g| at the design ``speed`` U and ``heading``, so
  that a long record seen at that speed and heading has no gaps in its spectrum. 55 % of the
  components are spread uniformly in omega_e over the band holding 90 % of the encounter energy
  (widened by 0.03 Hz each side), 15 % uniformly in log(omega_e) over that band, 15 % by encounter
  energy and 15 % by omega_e^4-weighted energy (the acceleration moment m4, which sits in the tail:
  in head seas S_e falls only as omega_e^-3.5; :data:`ENCOUNTER_WEIGHTS`). In following and
  quartering seas each monotone branch of omega -> omega_e (below the fold
  omega* = g / (2 U |cos psi|), fold to omega_e = 0, overtaking) gets its own bins; the bins come
  from the cumulative energy of S, never from the Jacobian, so the fold is finite. Only
  the encounter band holding ``energy`` (default 99.9 %) of m0, equal tails, is synthesised. Each
  component's frequency is drawn inside its bin from the bin's energy distribution (so the
  frequencies are incommensurate, the record does not repeat, and every spectral moment is
  unbiased), and its amplitude carries the bin's energy exactly: a_i = sqrt(2 E_i). At U = 0 or
  in beam seas omega_e = omega. Measured against the earlier earth-frame bins in
  ``benchmarks/spectral_sea_discretisation.py``.
* ``binning="equal_energy"`` / ``"equal_width"`` (the earlier scheme, kept for comparison): the
  earth-frame band holding ``energy`` of m0 (:meth:`WaveSpectrum.omega_range`) split into bins of
  equal energy or width, the frequency uniform inside its bin, a_i = sqrt(2 S(omega_i) d omega_i).
  Equal-energy bins leave the high-frequency tail with few components and, at 0.03 Hz resolution,
  whole bands of a head-sea encounter spectrum empty.
* Phase uniform in [0, 2 pi), deep-water wavenumber k_i = omega_i^2 / g (each component a physical
  wave whatever the binning).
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
from .encounter import _branches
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

BINNINGS = ("encounter", "equal_energy", "equal_width")
"""Frequency discretisations of :class:`SpectralSea` (``"encounter"`` is the default; the other two are
the earlier earth-frame bins, kept for comparison)."""

_EDGE_CACHE = Memo("sea.spectral._EDGE_CACHE", 64)
"""(spectrum key, energy, binning, count) -> read-only bin edges [rad/s] (:meth:`SpectralSea._bin_edges`).

Owner: this module. Lifetime: the 64 keys seen last, or until :func:`~hydrofoil_env.caches.clear_caches`."""


def _frozen(a: np.ndarray) -> np.ndarray:
    """A read-only contiguous float copy."""
    out = np.array(a, dtype=float, order="C")
    out.setflags(write=False)
    return out


def _frozen_int(a: np.ndarray) -> np.ndarray:
    """A read-only contiguous int64 copy."""
    out = np.array(a, dtype=np.int64, order="C")
    out.setflags(write=False)
    return out


ENCOUNTER_WEIGHTS = (0.55, 0.15, 0.15, 0.15)
"""Shares of the components that the ``"encounter"`` discretisation places (a) uniformly in encounter
frequency over the band holding 90 % of the encounter energy (widened by 0.03 Hz each side), (b)
uniformly in log(omega_e) over that 90 % band (so the narrow low-frequency log bins of a following or
quartering sea are not left with one line), (c) by encounter energy and (d) by the
omega_e^4-weighted energy (the acceleration moment m4) over the synthesised band [-]. Chosen by
``benchmarks/spectral_sea_discretisation.py`` (0.7, 0, 0.15, 0.15 had more margin at 0.03 Hz in head
seas, 1.1 against 1.4 dB, but left 2.5 dB in the lowest log bin of a 4-hour following-sea record).
The line energies are unequal: for the elevation's extreme tail the sum counts as about 0.6 N
equal-energy lines (4-sigma exceedances 21 % below a Gaussian sea's at N = 100, 11 % at 200,
against 13.5 % and 6.8 % for equal-energy bins)."""

UNIFORM_MARGIN = 2.0 * math.pi * 0.03
"""Widening of the 90 % band on each side for the uniform part of the ``"encounter"`` density [rad/s]
(one 0.03 Hz analysis band, so a band straddling the 90 % band's edge is as dense as the inside)."""
SPEED_MAX = 40.0
"""Largest design speed of the encounter discretisation [m/s] (the factory's speed range)."""


@dataclass(frozen=True, slots=True, eq=False)
class EncounterBins:
    """Frequency bins of the ``"encounter"`` discretisation (shared by every realisation of one sea).

    Bin j is an interval [omega_lo[j], omega_hi[j]] of *wave* frequency on one monotone branch of
    omega -> |omega_e| (:func:`~hydrofoil_env.sea.encounter.encounter_frequency`), sorted by
    omega_lo. Its component carries the bin's energy exactly (a^2 / 2 = energy[j]); its frequency is
    drawn inside the bin from the bin's own energy distribution, so every moment of the encounter
    spectrum is unbiased.

    Attributes:
        omega_lo, omega_hi: (N,) bin edges [rad/s].
        cum_lo, energy: (N,) cumulative energy of S at omega_lo and the bin energy [m^2].
        branch: (N,) index of the branch (0: omega below the fold, 1: between the fold and
            omega_e = 0, 2: the overtaking branch; 0 for head and beam seas).
        band_e: Encounter band holding ``energy`` of m0, equal tails [rad/s].
        band90_e: Encounter band holding 90 % of m0 [rad/s].
        m0_band, m4_band: Target moments of the encounter spectrum over ``band_e`` [m^2, m^2/s^4].
        grid, cum: The spectrum's omega grid [rad/s] and cumulative energy on it [m^2] (for the draws).
    """

    omega_lo: np.ndarray
    omega_hi: np.ndarray
    cum_lo: np.ndarray
    energy: np.ndarray
    branch: np.ndarray
    band_e: tuple[float, float]
    band90_e: tuple[float, float]
    m0_band: float
    m4_band: float
    grid: np.ndarray
    cum: np.ndarray


def _inverse(x: np.ndarray, f: np.ndarray, target: float) -> float:
    """The smallest x where the non-decreasing piecewise-linear f (tabulated on x) reaches ``target``."""
    k = int(np.clip(np.searchsorted(f, target, side="left"), 1, x.size - 1))
    df = f[k] - f[k - 1]
    return float(x[k - 1] + (x[k] - x[k - 1]) * ((target - f[k - 1]) / df if df > 0 else 0.0))


def encounter_bins(
    spectrum: WaveSpectrum,
    *,
    speed: float,
    heading: float,
    n_components: int,
    energy: float = 0.999,
    weights: tuple[float, float, float, float] = ENCOUNTER_WEIGHTS,
) -> EncounterBins:
    """Bins whose components are dense in *encounter* frequency where a record resolves the spectrum.

    The map omega -> |omega_e| = |omega + omega^2 U cos(psi) / g| is split into its monotone
    branches (following and quartering seas: below the fold omega* = g / (2 U |cos psi|), between
    the fold and omega_e = 0, and the overtaking branch). On each branch a component density per unit
    omega is built from four normalised parts with the shares ``weights``: (a) uniform in
    omega_e over the band holding 90 % of the encounter energy widened by :data:`UNIFORM_MARGIN`,
    and (b) uniform in log(omega_e) over the 90 % band, both split between branches by their local
    share of S_e; (c) the encounter energy dE = S d omega; (d) omega_e^4 dE (the acceleration
    moment m4, whose integrand in head seas grows into the tail as omega_e^0.5). Components go to
    branches by their integral of that density (largest remainder; a branch holding a fraction
    p > 0.1 % of the energy gets at least max(1, floor(N p))) and, within a branch, into bins of
    equal integral. Everything is computed from the cumulative energy of S on omega, never from
    S / |d omega_e / d omega|, so the fold (where that Jacobian vanishes) gives finite bins.

    Only the encounter band holding ``energy`` of m0 (equal tails of the encounter energy) is
    synthesised. At ``speed`` 0 or in beam seas omega_e = omega and the bins are earth-frame ones.

    Args:
        spectrum: Earth-frame spectrum (hs > 0).
        speed: Design speed U of the discretisation [m/s].
        heading: Wave heading psi [rad], 0 = head sea.
        n_components: Number of bins N.
        energy: Fraction of m0 in the synthesised band.
        weights: Shares (uniform, log-uniform, energy, m4) of the components, each >= 0, sum > 0.
    """
    check_range("speed", speed, 0.0, SPEED_MAX, unit="m/s")
    check_finite("heading", heading)
    if len(weights) != 4 or min(weights) < 0.0 or not sum(weights) > 0.0 or not all(map(math.isfinite, weights)):
        raise ValueError(f"weights must be four finite shares >= 0 with a positive sum, got {weights!r}")
    if spectrum.hs <= 0.0:
        raise ValueError("spectrum must have hs > 0 for encounter bins (a calm sea has no energy to place)")
    grid = spectrum.omega_grid()
    cum = cumulative_energy(spectrum, grid)
    c = speed * math.cos(heading) / G
    # monotone branches of the map, each on its own omega sub-grid
    pieces = []
    for lo, hi in _branches(speed, heading, float(grid[-1])):
        inner = (grid > lo) & (grid < hi)
        w = np.concatenate(([lo], grid[inner], [hi]))
        pieces.append((w, np.abs(w + c * w * w), np.concatenate(([np.interp(lo, grid, cum)], cum[inner],
                                                                 [np.interp(hi, grid, cum)]))))
    # encounter-frequency grid up to where the spectrum holds all but 1e-7 of m0 (finer than a record resolves)
    w_top = np.linspace(0.0, float(np.interp((1.0 - 1e-7) * cum[-1], cum, grid)), 2001)
    eps = np.linspace(0.0, float(np.max(np.abs(w_top + c * w_top**2))), 16001)
    # cumulative encounter energy F_b(eps) of each branch (energy with |omega_e| < eps)
    f_tables = []
    for _, we, cw in pieces:
        inc = we[-1] >= we[0]
        we_s, cw_s = (we, cw) if inc else (we[::-1], cw[::-1])
        f_tables.append((we_s, cw_s - cw_s[0] if inc else cw_s[0] - cw_s))
    f_branch = [np.interp(eps, x, f) for x, f in f_tables]
    f_total = np.sum(f_branch, axis=0)
    total = sum(float(f[-1]) for _, f in f_tables)
    tail = 0.5 * (1.0 - energy)
    # F_total is piecewise linear between the branches' breakpoints: tabulated there, it inverts exactly
    knots = np.unique(np.concatenate([x for x, _ in f_tables]))
    f_knots = np.sum([np.interp(knots, x, f) for x, f in f_tables], axis=0)
    e_lo, e_hi, e90_lo, e90_hi = (_inverse(knots, f_knots, q * total) for q in (tail, 1.0 - tail, 0.05, 0.95))
    d_total = np.diff(f_total)
    share = [np.divide(np.diff(f), d_total, out=np.zeros_like(d_total), where=d_total > 0) for f in f_branch]
    eps_mid = 0.5 * (eps[1:] + eps[:-1])
    u_lo, u_hi = max(0.0, e90_lo - UNIFORM_MARGIN), e90_hi + UNIFORM_MARGIN
    # restrict each branch to the synthesised band and build its component density on omega
    dens, m0_band, m4_band = [], 0.0, 0.0
    for (w, we, _), sh in zip(pieces, share, strict=True):
        inc = we[-1] >= we[0]
        we_s, w_s = (we, w) if inc else (we[::-1], w[::-1])
        a, b = np.sort(np.interp([e_lo, e_hi], we_s, w_s))
        if b <= a:
            dens.append(None)
            continue
        wr = np.linspace(a, b, 3001)
        wer = np.abs(wr + c * wr * wr)
        s = spectrum.density(wr)
        jac = np.abs(1.0 + 2.0 * c * wr)
        in90 = (wer >= u_lo) & (wer <= u_hi)
        local = np.interp(wer, eps_mid, sh) * jac
        uni = np.where(in90, local, 0.0) / (u_hi - u_lo)
        in_log = (wer >= e90_lo) & (wer <= e90_hi)
        logd = np.where(in_log, local / np.maximum(wer, e90_lo), 0.0) / math.log(e90_hi / e90_lo)
        m4d = wer**4 * s
        m0_band += _trapz(s, wr)
        m4_band += _trapz(m4d, wr)
        dens.append((wr, uni, s, m4d, logd))
    wu, wl, we_, w4 = weights
    cums = []
    for d in dens:
        if d is None:
            cums.append(None)
            continue
        wr, uni, s, m4d, logd = d
        rho = wu * uni + wl * logd + we_ * s / m0_band + w4 * m4d / m4_band
        cm = np.concatenate(([0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(wr))))
        cm += 1e-12 * cm[-1] * (wr - wr[0]) / (wr[-1] - wr[0])  # strictly increasing for the inverse
        cums.append((wr, cm))
    totals = np.array([0.0 if x is None else x[1][-1] for x in cums])
    # a branch holding a fraction p > 0.1 % of the energy gets at least max(1, floor(N p)) components
    # (as many as equal-energy bins would give it; when N allows)
    p_branch = np.array([0.0 if d is None else _trapz(d[2], d[0]) for d in dens]) / m0_band
    floor = np.where(p_branch > 1e-3, np.maximum(1.0, np.floor(n_components * p_branch)), 0.0).astype(np.int64)
    if floor.sum() > n_components:
        floor[:] = 0
    counts = floor + _largest_remainder(n_components - int(floor.sum()), totals)
    lo_e, hi_e, br = [], [], []
    for i, (x, k) in enumerate(zip(cums, counts, strict=True)):
        if k == 0:
            continue
        wr, cm = x
        edges = np.interp(np.linspace(0.0, cm[-1], k + 1), cm, wr)
        edges[0], edges[-1] = wr[0], wr[-1]
        lo_e.append(edges[:-1])
        hi_e.append(edges[1:])
        br.append(np.full(k, i))
    w_lo, w_hi, branch = np.concatenate(lo_e), np.concatenate(hi_e), np.concatenate(br)
    order = np.argsort(w_lo, kind="stable")
    w_lo, w_hi, branch = w_lo[order], w_hi[order], branch[order]
    c_lo, c_hi = np.interp(w_lo, grid, cum), np.interp(w_hi, grid, cum)
    return EncounterBins(
        omega_lo=_frozen(w_lo), omega_hi=_frozen(w_hi), cum_lo=_frozen(c_lo), energy=_frozen(c_hi - c_lo),
        branch=_frozen_int(branch), band_e=(e_lo, e_hi), band90_e=(e90_lo, e90_hi), m0_band=m0_band,
        m4_band=m4_band, grid=_frozen(grid), cum=_frozen(cum),
    )


_BINS_CACHE = Memo("sea.spectral._BINS_CACHE", 64)
"""Owner: :class:`SpectralSea`. (spectrum key, speed, heading, count, energy) -> read-only
:class:`EncounterBins`; 64 entries, for the process's life (building the bins takes about 6 ms,
which would dominate an env reset)."""


def _cached_bins(spectrum: WaveSpectrum, speed: float, heading: float, n_components: int,
                 energy: float) -> EncounterBins:
    """:func:`encounter_bins` memoised in ``_BINS_CACHE`` (a pure-function cache: the bins are read-only)."""
    key = (spectrum.key, speed, heading, n_components, energy)
    hit = _BINS_CACHE.lookup(key)
    if hit is None:
        hit = _BINS_CACHE.store(key, encounter_bins(spectrum, speed=speed, heading=heading,
                                                    n_components=n_components, energy=energy))
    return hit


def _trapz(y: np.ndarray, x: np.ndarray) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def _largest_remainder(n: int, weights: np.ndarray) -> np.ndarray:
    """Split ``n`` into integer counts proportional to ``weights`` (largest-remainder rounding)."""
    q = n * weights / weights.sum()
    k = np.floor(q).astype(np.int64)
    k[np.argsort(-(q - k), kind="stable")[: n - int(k.sum())]] += 1
    return k


@dataclass(frozen=True, slots=True, eq=False)
class SpectralSea:
    """Random earth-frame sea of ``n_components`` Airy components per craft (physics.md 3.6).

    Args:
        spectrum: Earth-frame (direction-integrated) variance spectrum.
        heading: Mean wave heading psi relative to the course [rad], 0 = head sea (also the design
            heading of the ``"encounter"`` bins; a short-crested sea uses the mean heading there).
        rng: Generator for all random draws (frequency jitter, phases, directions); consumed at
            construction, in that order, so long- and short-crested seas of one seed share
            frequencies, amplitudes and phases.
        speed: Design speed of the ``"encounter"`` bins [m/s], in [0, 40] (0: earth-frame bins). The
            field stays valid at any speed and through turns; only the line density is tuned for it.
        n: Number of craft; each gets an independent realisation (row).
        n_components: Components per craft.
        spreading_s: cos-2s spreading exponent s > 0, or None for a long-crested sea.
        binning: ``"encounter"`` (default), or the earlier ``"equal_energy"`` / ``"equal_width"``
            earth-frame bins.
        energy: Fraction of m0 held by the synthesised band (equal tails).

    Attributes:
        amp, omega, kx, ky, phase: (n, N) read-only component arrays in the kernel convention
            [m, rad/s, rad/m, rad/m, rad].
        direction: (n, N) earth direction of travel of each component [rad] (0 = north).
        band: (lo, hi) synthesised frequency band [rad/s] (lowest and highest bin edge).
        bins: The :class:`EncounterBins` of an ``"encounter"`` sea (None for the other binnings and
            a calm sea).
    """

    spectrum: WaveSpectrum
    _: KW_ONLY
    heading: float
    rng: InitVar[np.random.Generator]
    speed: float = 0.0
    n: int = 1
    n_components: int = 200
    spreading_s: float | None = None
    binning: str = "encounter"
    energy: float = 0.999
    amp: np.ndarray = field(init=False, repr=False)
    omega: np.ndarray = field(init=False, repr=False)
    kx: np.ndarray = field(init=False, repr=False)
    ky: np.ndarray = field(init=False, repr=False)
    phase: np.ndarray = field(init=False, repr=False)
    direction: np.ndarray = field(init=False, repr=False)
    band: tuple[float, float] = field(init=False)
    bins: EncounterBins | None = field(init=False, repr=False)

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
        check_range("speed", self.speed, 0.0, SPEED_MAX, unit="m/s")

        bins = None
        if self.binning == "encounter" and self.spectrum.hs > 0.0:
            bins = _cached_bins(self.spectrum, float(self.speed), float(self.heading), n_comp, float(self.energy))
            omega, amp = self._draw_in_bins(bins, rng.random((n, n_comp)))
            band = (float(bins.omega_lo[0]), float(bins.omega_hi[-1]))
        else:
            edges = self._bin_edges(n_comp)
            width = np.diff(edges)
            omega = edges[:-1] + rng.random((n, n_comp)) * width
            amp = np.sqrt(2.0 * self.spectrum.density(omega) * width)
            band = (float(edges[0]), float(edges[-1]))
        phase = rng.uniform(0.0, 2.0 * math.pi, (n, n_comp))
        chi0 = math.pi - self.heading
        if self.spreading_s is None:
            chi = np.full((n, n_comp), chi0)
        else:
            b = rng.beta(self.spreading_s + 0.5, self.spreading_s + 0.5, (n, n_comp))
            chi = chi0 + 2.0 * np.arcsin(2.0 * b - 1.0)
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
        object.__setattr__(self, "band", band)
        object.__setattr__(self, "bins", bins)

    def _draw_in_bins(self, bins: EncounterBins, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(n, N) frequencies drawn inside each bin from its energy distribution, and the (n, N) amplitudes."""
        grid, cum = bins.grid, bins.cum
        omega = np.interp(bins.cum_lo + u * bins.energy, cum, grid)
        # a bin without resolvable energy: uniform inside it (its amplitude is ~0 anyway)
        flat = bins.energy <= 1e-12 * cum[-1]
        omega = np.where(flat, bins.omega_lo + u * (bins.omega_hi - bins.omega_lo), omega)
        omega = np.clip(omega, bins.omega_lo, bins.omega_hi)
        amp = np.broadcast_to(np.sqrt(2.0 * bins.energy), omega.shape)
        return omega, amp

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
