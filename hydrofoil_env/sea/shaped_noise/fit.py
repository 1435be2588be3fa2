"""The shaped-noise filter fit (step 3-4, eq 15), the grid of fitted conditions and the fits as data (issue 17)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from ...caches import Memo
from ...validation import check_finite, check_int, check_range
from .. import fit_store
from ..encounter import encounter_frequency, encounter_spectrum
from ..spectra import WaveSpectrum
from .common import _FLOOR_DB, _N_EXTRA_PAIRS, _N_FIT_BINS, NOISE_INTENSITY, _wrap
from .statespace import _basis, modal_matrices, stationary_covariance
from .targets import _WeightedSpectrum, encounter_targets

# --------------------------------------------------------------------------------------------
# Fit
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True, kw_only=True)
class ShapedNoiseFit:
    """Fitted shaping filters y = C (sI - A)^-1 B n, n white of intensity ``q``.

    Attributes:
        A: (d, d) modal state matrix [1/s] (2x2 blocks, stable).
        B: (d,) input vector [-].
        C: (3, d) output rows [elevation m, u m/s, w m/s] per unit state.
        q: Noise intensity [unit^2 s] (pi).
        omega_n: (d/2,) natural frequencies of the pole pairs [rad/s].
        zeta: (d/2,) damping ratios [-].
        n_elevation_pairs: Pole pairs fitted to the elevation (the rest serve the velocity rows).
        band: (lo, hi) fit band holding 99 % of the encounter elevation energy [rad/s].
        band90: (lo, hi) band holding 90 % of it [rad/s].
        velocity_band90: (lo, hi) band holding 90 % of the encounter velocity energy [rad/s].
        omega_e: (K,) fit grid [rad/s].
        targets: (3, K) target spectra [elevation m^2 s/rad, u and w m^2/s^2 s/rad].
        w_sign: (K,) +1 where w leads zeta by 90 deg, -1 where it lags.
        coherence: (K,) the real sea's squared w-zeta coherence (the filters have 1).
        error_db: (3, K) fitted |G|^2 over target [dB] on the grid.
        max_error_db: (3,) max |error| [dB]: elevation over ``band90``, u and w over ``velocity_band90``.
        phase_error_deg: (2,) max phase error of w vs zeta and u vs w over ``band90`` where the
            real sea's squared coherence is >= 0.5 (elsewhere the phase is not defined) [deg].
        min_coherence: Smallest squared w-zeta coherence of the real sea over ``band90`` [-]
            (low values: both encounter branches share the band; the filters force 1).
        m0: (3,) target variances [m^2, m^2/s^2, m^2/s^2].
        k_c: Velocity-spectrum energy-centroid wavenumber for depth corrections [rad/m].
        depth: Depth s0 of the velocity rows [m].
        spectrum: The earth-frame spectrum fitted.
        speed: Craft speed of the fit [m/s]: the grid point :func:`fit_conditions` gives.
        heading: Wave heading of the fit [rad]: the grid point :func:`fit_conditions` gives.
        P: (d, d) stationary state covariance (continuous Lyapunov equation; the start state of
            every stream is drawn from it).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    q: float
    omega_n: np.ndarray
    zeta: np.ndarray
    n_elevation_pairs: int
    band: tuple[float, float]
    band90: tuple[float, float]
    velocity_band90: tuple[float, float]
    omega_e: np.ndarray
    targets: np.ndarray
    w_sign: np.ndarray
    coherence: np.ndarray
    error_db: np.ndarray
    max_error_db: np.ndarray
    phase_error_deg: np.ndarray
    min_coherence: float
    m0: np.ndarray
    k_c: float
    depth: float
    spectrum: WaveSpectrum
    speed: float
    heading: float
    P: np.ndarray

    def response(self, omega: np.ndarray) -> np.ndarray:
        """(3, K) complex frequency responses C (j omega I - A)^-1 B at ``omega`` [rad/s]."""
        return (_basis(self.omega_n, self.zeta, np.asarray(omega, dtype=float)) @ self.C.T).T

    def stationary_variance(self) -> np.ndarray:
        """(3,) stationary output variances C P C^T from the Lyapunov equation."""
        P = stationary_covariance(self.A, self.B, self.q)
        return np.einsum("ij,jk,ik->i", self.C, P, self.C)


def _minimum_phase(omega: np.ndarray, power: np.ndarray, floor: float) -> np.ndarray:
    """Minimum-phase complex amplitude with |T|^2 = power at ``omega`` [rad/s] (real cepstrum)."""
    n = 1 << 15
    top = 4.0 * omega[-1]
    grid = np.linspace(0.0, top, n + 1)
    logmag = 0.5 * np.log(np.interp(grid, omega, power, left=power[0], right=floor) + floor)
    ceps = np.fft.irfft(logmag)  # real, even, length 2n
    fold = np.zeros_like(ceps)
    fold[0] = ceps[0]
    fold[1:n] = 2.0 * ceps[1:n]
    fold[n] = ceps[n]
    spec = np.exp(np.fft.rfft(fold))
    return np.interp(omega, grid, spec.real) + 1j * np.interp(omega, grid, spec.imag)


def _unpack(theta: np.ndarray, p: int) -> tuple[np.ndarray, np.ndarray]:
    omega_n = np.exp(np.clip(theta[:p], -30.0, 30.0))
    zeta = 0.02 + 0.96 / (1.0 + np.exp(-np.clip(theta[p : 2 * p], -40.0, 40.0)))  # (0.02, 0.98): stable complex pairs
    return omega_n, zeta


def _logit_zeta(z: float) -> float:
    x = (z - 0.02) / 0.96
    return math.log(x / (1.0 - x))


def _db(x: np.ndarray, floor: float) -> np.ndarray:
    return 10.0 * np.log10(x + floor)


def _linear_fit(V: np.ndarray, target: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """Real c minimising sum weight |V c - target|^2 (complex rows stacked as real and imaginary)."""
    Vw = V * weight[:, None]
    tw = target * weight
    M = np.vstack((Vw.real, Vw.imag))
    rhs = np.concatenate((tw.real, tw.imag))
    scale = np.linalg.norm(M, axis=0)
    scale[scale == 0.0] = 1.0
    c, *_ = np.linalg.lstsq(M / scale, rhs, rcond=None)
    return c / scale


def _basis_derivs(omega_n: np.ndarray, zeta: np.ndarray, omega: np.ndarray):
    """Basis (K, 2p) and its derivatives with respect to log(omega_n) and the damping parameter."""
    s = 1j * omega[:, None]
    g = (zeta - 0.02) / 0.96
    root = np.sqrt(1.0 - zeta**2)
    sig, wd = -zeta * omega_n, omega_n * root
    q = s - sig
    den = q**2 + wd**2
    v1, v2 = wd / den, q / den
    d1s, d1w = 2.0 * wd * q / den**2, 1.0 / den - 2.0 * wd**2 / den**2
    d2s, d2w = -1.0 / den + 2.0 * q**2 / den**2, -2.0 * q * wd / den**2
    dz = 0.96 * g * (1.0 - g)
    sa, wa = sig, wd  # d sigma / d log omega_n, d omega_d / d log omega_n
    sb, wb = -omega_n * dz, -omega_n * zeta / root * dz
    K, p = omega.size, omega_n.size
    V = np.empty((K, 2 * p), dtype=complex)
    Da = np.empty_like(V)
    Db = np.empty_like(V)
    V[:, 0::2], V[:, 1::2] = v1, v2
    Da[:, 0::2], Da[:, 1::2] = d1s * sa + d1w * wa, d2s * sa + d2w * wa
    Db[:, 0::2], Db[:, 1::2] = d1s * sb + d1w * wb, d2s * sb + d2w * wb
    return V, Da, Db


def _joint_problem(om, S, weight_h, rows, Wv=None, sign=None, weight_v=None):
    """Residual and Jacobian functions of x = [log omega_n (p), damping parameter (p), C (rows, 2p)].

    Residuals: the dB error of |G_h|^2 against S (weighted), and for ``rows == 3`` the complex
    errors of T_u against R G_h and of T_w against (+-j) R G_h relative to the target velocity
    amplitude (scaled so that 1 dB is about 1). G_h's phase is free: only the *relations* are
    prescribed, which a shared-pole realisation meets far better than a fit of the velocity rows
    to a fixed (e.g. minimum-phase) G_h.
    """
    floor = S.max() * 10.0 ** (_FLOOR_DB / 10.0)
    tdb = _db(S, floor)
    fh = np.sqrt(weight_h) * (10.0 / math.log(10.0))
    if rows == 3:
        vfloor = Wv.max() * 10.0 ** (_FLOOR_DB / 10.0)
        ratio = np.sqrt(Wv / np.maximum(S, floor * 1e-6))
        fv = np.sqrt(weight_v) * (20.0 / math.log(10.0)) / (np.sqrt(Wv) + math.sqrt(vfloor))
        jr = 1j * sign * ratio

    def split(x):
        p = (x.size) // (2 + 2 * rows)
        wn, z = _unpack(x[: 2 * p], p)
        return p, wn, z, x[2 * p :].reshape(rows, 2 * p)

    def resid(x):
        p, wn, z, c = split(x)
        r = _basis(wn, z, om) @ c.T
        gh = r[:, 0]
        out = [fh * np.log(np.abs(gh) ** 2 + floor) - np.sqrt(weight_h) * tdb]
        if rows == 3:
            eu = fv * (r[:, 1] - ratio * gh)
            ew = fv * (r[:, 2] - jr * gh)
            out += [eu.real, eu.imag, ew.real, ew.imag]
        return np.concatenate(out)

    def jac(x):
        p, wn, z, c = split(x)
        V, Da, Db = _basis_derivs(wn, z, om)
        K, d = om.size, 2 * p
        r = V @ c.T
        gh = r[:, 0]
        # d r_row / d (a_i, b_i): (K, rows, p)
        Ra = (Da[:, None, :] * c[None, :, :]).reshape(K, rows, p, 2).sum(-1)
        Rb = (Db[:, None, :] * c[None, :, :]).reshape(K, rows, p, 2).sum(-1)

        def block(dr_a, dr_b, dr_c):
            return np.concatenate((dr_a, dr_b, dr_c), axis=1)

        zero = np.zeros((K, d), dtype=complex)
        g = 2.0 * fh / (np.abs(gh) ** 2 + floor)
        cg = np.conj(gh)[:, None]
        cols_h = [V] + [zero] * (rows - 1)
        Jh = g[:, None] * np.real(cg * block(Ra[:, 0], Rb[:, 0], np.concatenate(cols_h, axis=1)))
        out = [Jh]
        if rows == 3:
            rr = ratio[:, None]
            Ju = fv[:, None] * block(Ra[:, 1] - rr * Ra[:, 0], Rb[:, 1] - rr * Rb[:, 0],
                                     np.concatenate((-rr * V, V, zero), axis=1))
            jj = jr[:, None]
            Jw = fv[:, None] * block(Ra[:, 2] - jj * Ra[:, 0], Rb[:, 2] - jj * Rb[:, 0],
                                     np.concatenate((-jj * V, zero, V), axis=1))
            out += [Ju.real, Ju.imag, Jw.real, Jw.imag]
        return np.concatenate(out, axis=0)

    return resid, jac


def _least_squares(resid, jac, x0: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                   max_nfev: int) -> tuple[np.ndarray, float]:
    """MINPACK Levenberg-Marquardt (``least_squares(method="lm")``) with soft bounds on the first ``lo.size``.

    The pole parameters are unconstrained by construction (log natural frequency, logistic
    damping: every pole stays stable); a linear penalty outside [lo, hi] only keeps the natural
    frequencies near the band. MINPACK's QR iterations are compiled and need no threaded BLAS,
    which keeps the fit fast on a loaded machine (the SVD-based 'trf' was 10x slower there).

    Returns:
        The solution and its cost 0.5 ||r||^2 (without the penalty).
    """
    n = lo.size
    w = 10.0

    def r_pen(x):
        y = x[:n]
        return np.concatenate((resid(x), w * (np.maximum(y - hi, 0.0) + np.maximum(lo - y, 0.0))))

    def j_pen(x):
        y = x[:n]
        P = np.zeros((n, x.size))
        P[np.arange(n), np.arange(n)] = w * ((y > hi).astype(float) - (y < lo).astype(float))
        return np.vstack((jac(x), P))

    res = optimize.least_squares(r_pen, x0, jac=j_pen, method="lm", x_scale="jac", max_nfev=max_nfev)
    r = resid(res.x)
    return res.x, 0.5 * float(r @ r)


def _pole_bounds(p: int, rows: int, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    d = 2 * p
    lb = np.concatenate((np.full(p, math.log(lo)), np.full(p, -8.0), np.full(rows * d, -np.inf)))
    ub = np.concatenate((np.full(p, math.log(hi)), np.full(p, 8.0), np.full(rows * d, np.inf)))
    return lb, ub


def _fit_elevation(omega: np.ndarray, S: np.ndarray, weight: np.ndarray, band: tuple[float, float],
                   p: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fit |G_h(j omega)|^2 to S in dB (poles and C_h), from a few deterministic starts.

    Each start: poles log-spaced over the band (one moved to the spectral peak), C_h the weighted
    linear least-squares fit to the minimum-phase square root of S (real cepstrum), then
    ``least_squares`` on all parameters with an analytic Jacobian. The best fit is kept.
    """
    floor = S.max() * 10.0 ** (_FLOOR_DB / 10.0)
    T = _minimum_phase(omega, S, floor)
    rel = np.sqrt(weight) / np.maximum(np.abs(T), 1e-300)
    resid, jac = _joint_problem(omega, S, weight, 1)
    lo, hi = band
    lb, ub = _pole_bounds(p, 1, lo / 4.0, hi * 2.0)
    w_peak = float(omega[np.argmax(S)])
    best = None
    for z0, at_peak in ((0.4, False), (0.7, False), (0.2, True)):
        wn = np.geomspace(lo, hi, p + 2)[1:-1]
        if at_peak:
            wn[np.argmin(np.abs(np.log(wn / w_peak)))] = w_peak
        z = np.full(p, z0)
        c = _linear_fit(_basis(wn, z, omega), T, rel)
        x0 = np.clip(np.concatenate((np.log(wn), np.full(p, _logit_zeta(z0)), c)), lb + 1e-9, ub - 1e-9)
        x, cost = _least_squares(resid, jac, x0, lb[: 2 * p], ub[: 2 * p], 400)
        if best is None or cost < best[1]:
            best = (x, cost)
    wn, z = _unpack(best[0][: 2 * p], p)
    return wn, z, best[0][2 * p :]


def _fit_joint(om: np.ndarray, S: np.ndarray, Wv: np.ndarray, sign: np.ndarray, weight_h: np.ndarray,
               weight_v: np.ndarray, omega_n: np.ndarray, zeta: np.ndarray, C: np.ndarray,
               pole_range: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint polish of all poles and the three rows (see :func:`_joint_problem`)."""
    m = omega_n.size
    resid, jac = _joint_problem(om, S, weight_h, 3, Wv, sign, weight_v)
    lb, ub = _pole_bounds(m, 3, *pole_range)
    theta = np.concatenate((np.log(omega_n), [_logit_zeta(min(max(z, 0.021), 0.979)) for z in zeta]))
    x0 = np.clip(np.concatenate((theta, C.ravel())), lb + 1e-9, ub - 1e-9)
    x, _ = _least_squares(resid, jac, x0, lb[: 2 * m], ub[: 2 * m], 600)
    wn, z = _unpack(x[: 2 * m], m)
    return wn, z, x[2 * m :].reshape(3, 2 * m)


def _band_from_edges(edges: np.ndarray, density: np.ndarray, fraction: float) -> tuple[float, float]:
    """Band [rad/s] holding ``fraction`` of the energy of bin averages ``density``, equal tails."""
    cum = np.concatenate(([0.0], np.cumsum(density * np.diff(edges))))
    tail = 0.5 * (1.0 - fraction) * cum[-1]
    return float(np.interp(tail, cum, edges)), float(np.interp(cum[-1] - tail, cum, edges))


def _band_mask(omega: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    return (omega >= band[0]) & (omega <= band[1])


AUTO_POLE_PAIRS = (4, 6, 8)
"""Elevation pole pairs tried in turn by ``n_pole_pairs=None`` until the fit is within tolerance."""
AUTO_TOLERANCE = (1.0, 10.0)
"""Fit tolerance of the automatic order choice: max |dB error| and max phase error [deg]."""


def fit_shaped_noise(
    spectrum: WaveSpectrum, *, speed: float, heading: float, depth: float = 1.9, n_pole_pairs: int | None = None
) -> ShapedNoiseFit:
    """Fit the elevation and velocity shaping filters to the encounter spectra (eqs 13-15).

    Args:
        spectrum: Earth-frame wave spectrum (hs > 0).
        speed: Craft speed U [m/s].
        heading: Wave heading psi [rad] (0 head sea, pi following sea).
        depth: Depth s0 of the velocity outputs [m].
        n_pole_pairs: Complex pole pairs of the elevation filter, in [2, 8]; None: the first of
            ``AUTO_POLE_PAIRS`` whose fit is within ``AUTO_TOLERANCE`` (else the best of them).
            Three more pairs always serve the velocity rows.

    Returns:
        The fitted filters, scaled so that each output's stationary variance equals its target m0.
        The fit is made at the grid point of (speed, heading) that :func:`fit_conditions` gives
        (0.1 m/s, 1 deg; headings +-psi share one fit). Fits are data: memoised per process (the
        same inputs return the same shared, read-only object) and stored on disk by
        :mod:`~hydrofoil_env.sea.fit_store` (shipped fits first, then the user cache; a miss is
        fitted, about 1-3 s, and written). Every process therefore uses the same bits for a
        condition; a fresh fit alone would not be reproducible to the last bit (2e-13 to 3e-11 in
        the filter matrices between processes, from the MINPACK iterations over NumPy/BLAS).
    """
    if not isinstance(spectrum, WaveSpectrum):
        raise TypeError(f"spectrum must be a WaveSpectrum, got {type(spectrum).__name__}")
    if spectrum.hs <= 0.0:
        raise ValueError("fit_shaped_noise needs hs > 0 (a calm sea needs no filter)")
    speed = check_range("speed", speed, 0.0, 60.0, unit="m/s")
    heading = _wrap(check_finite("heading", heading))
    depth = check_range("depth", depth, 0.0, 50.0, unit="m")
    if n_pole_pairs is not None:
        n_pole_pairs = check_int("n_pole_pairs", n_pole_pairs, 2, 8)
    speed_g, heading_g = fit_conditions(speed, heading)
    key = (*spectrum.key, speed_g, heading_g, depth, n_pole_pairs)
    hit = _FITS.lookup(key)
    if hit is None:
        hit = _FITS.store(key, _stored_fit(spectrum, speed_g, heading_g, depth, n_pole_pairs))
    return hit


_FITS_MAX = 32
_FITS = Memo("sea.shaped_noise.fit._FITS", _FITS_MAX)
"""(spectrum key, speed, heading, depth, pole pairs) -> the shared read-only :class:`ShapedNoiseFit`.

Owner: this module, in front of the on-disk store (:mod:`~hydrofoil_env.sea.fit_store`); every
sea of the same inputs in one process shares one set of filters. Lifetime: the 32 fits used last
(oldest dropped first), or until :func:`~hydrofoil_env.caches.clear_caches` (the next call reloads the same bits from
the store)."""

SPEED_STEP = 0.1
"""Speed grid of the fitted conditions [m/s] (see :func:`fit_conditions`)."""
HEADING_STEP_DEG = 1.0
"""Heading grid of the fitted conditions [deg]."""


def fit_conditions(speed: float, heading: float) -> tuple[float, float]:
    """The grid point (speed [m/s], heading [rad]) at which the filters of a condition are fitted.

    Speeds round to ``SPEED_STEP`` (0.1 m/s: 40 kn = 20.578 m/s is fitted at 20.6 m/s) and
    headings to ``HEADING_STEP_DEG`` (1 deg), so randomised speeds and headings reuse a finite set
    of stored fits. The encounter spectrum moves by a fraction of a percent across a grid cell;
    the sea itself (eq 16 delays, ``check_motion``) keeps the exact speed and heading.
    """
    speed_g = round(round(float(speed) / SPEED_STEP) * SPEED_STEP, 10)
    h_deg = round(math.degrees(_wrap(float(heading))) / HEADING_STEP_DEG) * HEADING_STEP_DEG
    h_deg = ((h_deg + 180.0) % 360.0) - 180.0  # 180 deg -> -180 deg (the fits of +-psi are the same)
    return speed_g, math.radians(h_deg)


_ARRAY_FIELDS = ("A", "B", "C", "omega_n", "zeta", "omega_e", "targets", "w_sign", "coherence", "error_db",
                 "max_error_db", "phase_error_deg", "m0", "P")
_SCALAR_FIELDS = ("q", "n_elevation_pairs", "band", "band90", "velocity_band90", "min_coherence", "k_c")


def _store_key(spectrum: WaveSpectrum, speed_g: float, heading_g: float, depth: float,
               n_pole_pairs: int | None) -> dict:
    """The on-disk key: the fit is the same for +-heading (cos psi only), so |heading| is stored."""
    return {"spectrum": [spectrum.kind, spectrum.hs, spectrum.tp, spectrum.gamma, repr(spectrum.wind_speed)],
            "speed": speed_g, "abs_heading_deg": abs(round(math.degrees(heading_g), 6)), "depth": depth,
            "n_pole_pairs": n_pole_pairs}


def _stored_fit(spectrum: WaveSpectrum, speed_g: float, heading_g: float, depth: float,
                n_pole_pairs: int | None) -> ShapedNoiseFit:
    """The fit of a grid condition from the store, fitted and stored on a miss."""
    key = _store_key(spectrum, speed_g, heading_g, depth, n_pole_pairs)
    hit = fit_store.load(key)
    if hit is None:
        fresh = _fit_auto(spectrum, speed_g, heading_g, depth, n_pole_pairs)
        hit = fit_store.save(key, *_fit_record(fresh))
    arrays, meta = hit
    return _fit_from_record(arrays, meta, spectrum, speed_g, heading_g, depth)


def _fit_record(fit: ShapedNoiseFit) -> tuple[dict[str, np.ndarray], dict]:
    """The arrays and JSON metadata the store keeps of a fit (the inverse of :func:`_fit_from_record`)."""
    return {f: np.asarray(getattr(fit, f)) for f in _ARRAY_FIELDS}, {f: getattr(fit, f) for f in _SCALAR_FIELDS}


def _fit_from_record(arrays: dict, meta: dict, spectrum: WaveSpectrum, speed: float, heading: float,
                     depth: float) -> ShapedNoiseFit:
    def ro(a) -> np.ndarray:
        a = np.array(a)
        a.setflags(write=False)
        return a

    return ShapedNoiseFit(
        **{f: ro(arrays[f]) for f in _ARRAY_FIELDS},
        q=float(meta["q"]), n_elevation_pairs=int(meta["n_elevation_pairs"]),
        band=tuple(float(v) for v in meta["band"]), band90=tuple(float(v) for v in meta["band90"]),
        velocity_band90=tuple(float(v) for v in meta["velocity_band90"]),
        min_coherence=float(meta["min_coherence"]), k_c=float(meta["k_c"]),
        depth=depth, spectrum=spectrum, speed=speed, heading=heading,
    )


def _fit_auto(spectrum: WaveSpectrum, speed: float, heading: float, depth: float,
              n_pole_pairs: int | None) -> ShapedNoiseFit:
    """The fixed-order fit, or the automatic order choice of :func:`fit_shaped_noise`."""
    if n_pole_pairs is not None:
        return _fit_once(spectrum, speed, heading, depth, n_pole_pairs)
    best, score = None, math.inf
    for p in AUTO_POLE_PAIRS:
        fit = _fit_once(spectrum, speed, heading, depth, p)
        s_db, s_ph = float(np.max(fit.max_error_db)), float(np.max(fit.phase_error_deg))
        if s_db + s_ph / 10.0 < score:
            best, score = fit, s_db + s_ph / 10.0
        if s_db <= AUTO_TOLERANCE[0] and s_ph <= AUTO_TOLERANCE[1]:
            break
    return best  # type: ignore[return-value]


def _fit_once(spectrum: WaveSpectrum, speed: float, heading: float, depth: float,
              n_pole_pairs: int) -> ShapedNoiseFit:
    """One fit with ``n_pole_pairs`` elevation pole pairs (see :func:`fit_shaped_noise`)."""
    # A wide grid first, to locate the band; then the fit grid on the 99 % band, extended.
    lo_w, hi_w = spectrum.omega_range(0.99999)
    dense = np.linspace(lo_w, hi_w, 4001)
    we = np.abs(encounter_frequency(dense, speed, heading))
    top = float(we.max()) * 1.2
    wide = np.concatenate(([0.0], np.geomspace(top * 1e-4, top, 800)))
    t_wide = encounter_targets(spectrum, wide, speed=speed, heading=heading, depth=depth)
    band = _band_from_edges(wide, t_wide.elevation, 0.99)
    band90 = _band_from_edges(wide, t_wide.elevation, 0.90)
    vband90 = _band_from_edges(wide, t_wide.velocity, 0.90)
    vband = _band_from_edges(wide, t_wide.velocity, 0.99)
    g_lo = min(band[0], vband[0]) / 2.0
    g_hi = max(band[1], vband[1]) * 2.0
    edges = np.geomspace(g_lo, g_hi, _N_FIT_BINS + 1)
    tg = encounter_targets(spectrum, edges, speed=speed, heading=heading, depth=depth)
    om = tg.omega_e
    S = tg.elevation
    # Weight: energy per log bin (omega S), square-rooted, with a floor inside the band.
    e_log = om * S / np.max(om * S)
    weight = np.sqrt(e_log) + np.where(_band_mask(om, band), 0.05, 0.005)
    wn_h, z_h, c_h = _fit_elevation(om, S, weight, band, n_pole_pairs)

    # Velocity rows: extra blocks log-spaced over the velocity band, then linear LS.
    wn_x = np.geomspace(vband[0], vband[1], _N_EXTRA_PAIRS)
    z_x = np.full(_N_EXTRA_PAIRS, 0.7)
    omega_n = np.concatenate((wn_h, wn_x))
    zeta = np.concatenate((z_h, z_x))
    V = _basis(omega_n, zeta, om)
    c_full_h = np.concatenate((c_h, np.zeros(2 * _N_EXTRA_PAIRS)))
    g_h = V @ c_full_h
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(S > 0.0, np.sqrt(tg.velocity / np.where(S > 0.0, S, 1.0)), 0.0)
    t_u = ratio * g_h
    t_w = 1j * tg.w_sign * t_u
    Wv = tg.velocity
    ev = om * Wv / np.max(om * Wv)
    wv = np.sqrt(ev) + np.where(_band_mask(om, vband), 0.05, 0.005)
    rel = wv / np.maximum(np.abs(t_u), 1e-12 * np.abs(t_u).max())
    c_u = _linear_fit(V, t_u, rel)
    c_w = _linear_fit(V, t_w, rel)
    C = np.vstack((c_full_h, c_u, c_w))
    omega_n, zeta, C = _fit_joint(om, S, Wv, tg.w_sign, weight, wv, omega_n, zeta, C,
                                  (min(band[0], vband[0]) / 4.0, max(band[1], vband[1]) * 2.0))
    A, B = modal_matrices(omega_n, zeta)
    V = _basis(omega_n, zeta, om)

    # Scale each row to its target variance (m0 conservation).
    m0_h = float(np.sum(t_wide.elevation * np.diff(wide)))
    m0_v = float(np.sum(t_wide.velocity * np.diff(wide)))
    m0 = np.array([m0_h, m0_v, m0_v])
    P = stationary_covariance(A, B)
    var = np.einsum("ij,jk,ik->i", C, P, C)
    C = C * np.sqrt(m0 / var)[:, None]

    resp = (V @ C.T).T
    targets = np.vstack((S, Wv, Wv))
    floors = targets.max(axis=1, keepdims=True) * 10.0 ** (_FLOOR_DB / 10.0)
    with np.errstate(divide="ignore"):
        err = 10.0 * np.log10((np.abs(resp) ** 2 + 1e-300) / np.maximum(targets, floors * 1e-6))
    in90 = _band_mask(om, band90)
    inv90 = _band_mask(om, vband90)
    max_err = np.array([np.max(np.abs(err[0, in90])), np.max(np.abs(err[1, inv90])),
                        np.max(np.abs(err[2, inv90]))])
    ph_w = np.angle(resp[2] / resp[0])
    ph_uw = np.angle(resp[1] / resp[2])
    sel = in90 & (tg.coherence >= 0.5)  # where the real sea has a definite w-zeta phase
    sel = sel if np.any(sel) else in90
    ph_err = np.array([
        np.max(np.abs(np.angle(np.exp(1j * (ph_w[sel] - tg.w_sign[sel] * math.pi / 2))))),
        np.max(np.abs(np.angle(np.exp(1j * (ph_uw[sel] + tg.w_sign[sel] * math.pi / 2))))),
    ]) * 180.0 / math.pi
    min_coh = float(np.min(tg.coherence[in90]))
    # Velocity-spectrum energy centroid wavenumber (depth correction of the core view).
    kspec = _WeightedSpectrum(spectrum, depth, 2, 0, speed, heading, wavenumber=True)
    k_num = float(np.sum(encounter_spectrum(kspec, wide, speed, heading) * np.diff(wide)))  # type: ignore[arg-type]
    k_c = k_num / m0_v

    def ro(a: np.ndarray) -> np.ndarray:
        a = np.array(a, dtype=float if not np.iscomplexobj(a) else complex)
        a.setflags(write=False)
        return a

    return ShapedNoiseFit(
        A=ro(A), B=ro(B), C=ro(C), q=NOISE_INTENSITY, omega_n=ro(omega_n), zeta=ro(zeta),
        n_elevation_pairs=n_pole_pairs, band=band, band90=band90, velocity_band90=vband90,
        omega_e=ro(om), targets=ro(targets), w_sign=ro(tg.w_sign), coherence=ro(tg.coherence),
        error_db=ro(err), max_error_db=ro(max_err), phase_error_deg=ro(ph_err),
        min_coherence=min_coh, m0=ro(m0),
        k_c=k_c, depth=depth, spectrum=spectrum, speed=speed, heading=heading, P=ro(P),
    )
