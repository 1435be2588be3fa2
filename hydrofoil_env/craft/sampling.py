"""Where the craft meets the sea: sampling the sea at the strips, struts, hull stations and sensors.

One call per derivative evaluation (:func:`sample_points`) fills a buffer of (zeta, v_n, v_e, v_d)
for every point the force loops read. Points on a straight row (the foil strips, the keel line)
are sampled with their row by phasor recurrence (:func:`point_lines`, :func:`fill_line`); "held"
sampling samples a point once per RK4 step at the step midpoint and its predicted position
(:func:`hold_context`, :func:`held_point`). The force laws are in :mod:`hydrofoil_env.craft.dynamics`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from ..caches import IdentityMemo
from ..constants import G
from ..frames import euler_trig_inline, rzyx_terms_inline
from ..sea.core_view import MODE_COMPONENTS, ramp_factor, sea_at
from ..sea.spectral import components_line_row_attached, line_constants, shift_phasors
from ..sea.spectral import components_point_fast_row as _fast_row
from .layout import IPHI, IPSI, ITHETA, IU, IX
from .model import (
    H_X,
    H_Z,
    S_X,
    S_Y,
    S_Z,
    T_X,
    T_Y,
    T_ZSAMPLE,
)
from .unsteady import WAVE_INERTIA_DELTA

_FAST_ROW_MIN = 8
"""Component count from which the vectorised kernels (and the strip/hull rows) are used."""
LINE_TOL = 1e-12
"""Largest deviation of a point from its row's equal spacing [m] (the rows are exact to rounding)."""
LINE_MIN_POINTS = 3
"""Shortest row evaluated by phasor recurrence (shorter ones are sampled point by point)."""

# The point context (N_CTX,) of :func:`held_point`: the body-to-NED rotation R (row-major), the NED
# position and the body velocities (u, v, w, p, q, r) of the state it was taken from, the sampling
# time [s], dt/2 [s] (0: the points now, no prediction) and k_max of the rows' sampler
# (:func:`line_scratch`).
(CTX_R00, CTX_R01, CTX_R02, CTX_R10, CTX_R11, CTX_R12, CTX_R20, CTX_R21, CTX_R22, CTX_X, CTX_Y, CTX_Z,
 CTX_U, CTX_V, CTX_W, CTX_P, CTX_Q, CTX_R, CTX_T, CTX_HALF_DT, CTX_KMAX) = range(21)
N_CTX = 21
# Columns of a sample buffer (points, N_SB) (``hold``, ``ln[LN_BUF]``): the sea at a point and its flag
# (0: not sampled yet, 1: sampled, 2: elevation only, see :func:`hull_row_velocities`), then the rate of
# the NED orbital velocity along the point's path [m/s^2] (strips, with the wave inertia only,
# :func:`sample_strip_rates`).
SB_ZETA, SB_VN, SB_VE, SB_VD, SB_FLAG, SB_AN, SB_AE, SB_AD = range(8)
N_SB = 8
# Fields of the per-craft row-sampler scratch tuple ``ln`` (:func:`line_scratch`).
LN_PRE, LN_SCR, LN_BUF, LN_NOW = range(4)



@njit(cache=True, nogil=True)
def sea_point(s, i, t, x, y, z, dx_b, dy_b):
    """:func:`sea_at` on a :class:`SeaView` NamedTuple: (zeta_up, v_n, v_e, v_d) (reference path)."""
    return sea_at(s.mode, s.amp, s.omega, s.kx, s.ky, s.phase, s.table, s.t0, s.dt, s.delay0, s.cdx, s.cdy,
                  s.chi_cos, s.chi_sin, s.k_c, s.s0, s.ramp_on, s.ramp_s, i, t, x, y, z, dx_b, dy_b)


@njit(inline="always")
def sea_sample(s, i, t, x, y, z, dx_b, dy_b):
    """The same arithmetic as :func:`sea_at` (ramp-in included), inlined into the derivative (hot path)."""
    f_r = ramp_factor(t, s.ramp_on, s.ramp_s)
    zeta, vn, ve, vd = _sea_sample_now(s, i, t, x, y, z, dx_b, dy_b)
    return f_r * zeta, f_r * vn, f_r * ve, f_r * vd


sea_sample_compiled = njit(cache=True, nogil=True)(sea_sample.py_func)
""":func:`sea_sample` compiled once, not inlined (the bow sensor, sampled once per full evaluation)."""


@njit(inline="always")
def _sea_sample_now(s, i, t, x, y, z, dx_b, dy_b):
    """:func:`sea_sample` before the ramp-in factor.

    ``sea_at`` slices the (n, N) arrays per call (``amp[i]``), which costs ~0.3 us per point in
    calm water when it is not inlined; this copy indexes them in place. With N >= 8 components it
    calls the sea package's vectorised ``components_point_fast_row`` (polynomial sincos/exp, equal
    to ``sea_at`` to ~1e-15 relative); otherwise, and in table mode, a test pins it to ``sea_at``
    bit for bit.
    """
    if s.mode == MODE_COMPONENTS:
        if s.amp.shape[1] >= _FAST_ROW_MIN:
            return _fast_row(s.amp, s.omega, s.kx, s.ky, s.phase, i, t, x, y, z)
        amp = s.amp
        omega = s.omega
        kx = s.kx
        ky = s.ky
        ph = s.phase
        zeta = 0.0
        vn = 0.0
        ve = 0.0
        vd = 0.0
        depth = z if z > 0.0 else 0.0
        for j in range(amp.shape[1]):
            a = amp[i, j]
            if a == 0.0:
                continue
            w = omega[i, j]
            k = w * w / G
            arg = kx[i, j] * x + ky[i, j] * y - w * t + ph[i, j]
            c = math.cos(arg)
            sn = math.sin(arg)
            zeta += a * c
            vel = a * w * math.exp(-k * depth)
            uh = vel * c
            vn += uh * kx[i, j] / k
            ve += uh * ky[i, j] / k
            vd -= vel * sn
        return zeta, vn, ve, vd
    delay = s.delay0[i] + s.cdx[i] * dx_b + s.cdy[i] * dy_b
    tab = s.table
    L = tab.shape[1]
    q = (t - delay - s.t0[i]) / s.dt
    if q <= 0.0:
        zeta, uh, w = tab[i, 0, 0], tab[i, 0, 1], tab[i, 0, 2]
    elif q >= L - 1:
        zeta, uh, w = tab[i, L - 1, 0], tab[i, L - 1, 1], tab[i, L - 1, 2]
    else:
        j = int(q)
        f = q - j
        g = 1.0 - f
        zeta = g * tab[i, j, 0] + f * tab[i, j + 1, 0]
        uh = g * tab[i, j, 1] + f * tab[i, j + 1, 1]
        w = g * tab[i, j, 2] + f * tab[i, j + 1, 2]
    depth = z if z > 0.0 else 0.0
    fac = math.exp(-s.k_c[i] * (depth - s.s0[i]))
    return zeta, fac * uh * s.chi_cos[i], fac * uh * s.chi_sin[i], -fac * w


@njit(inline="always")
def hull_out_of_reach(z_station, zeta_bound, full):
    """A hull station at NED depth ``z_station`` [m] that no crest can reach: skipped unless ``full``.

    The one rule of the sea sampler and the force loop, so a skipped station is never read.
    """
    return z_station + zeta_bound < 0.0 and not full


@njit(inline="always")
def held_point(ctx, rx, ry, rz):
    """NED point predicted at the step midpoint for body offset r: p0 + R0 (r + dt/2 (v0 + w0 x r)).

    ``ctx`` (the ``CTX_*`` layout) holds the state at the step start: R0, p0, nu0, then the
    midpoint time and dt/2.
    """
    hd = ctx[CTX_HALF_DT]
    bx = rx + hd * (ctx[CTX_U] + ctx[CTX_Q] * rz - ctx[CTX_R] * ry)
    by = ry + hd * (ctx[CTX_V] + ctx[CTX_R] * rx - ctx[CTX_P] * rz)
    bz = rz + hd * (ctx[CTX_W] + ctx[CTX_P] * ry - ctx[CTX_Q] * rx)
    return (ctx[CTX_X] + ctx[CTX_R00] * bx + ctx[CTX_R01] * by + ctx[CTX_R02] * bz,
            ctx[CTX_Y] + ctx[CTX_R10] * bx + ctx[CTX_R11] * by + ctx[CTX_R12] * bz,
            ctx[CTX_Z] + ctx[CTX_R20] * bx + ctx[CTX_R21] * by + ctx[CTX_R22] * bz)


@njit(cache=True, nogil=True)
def hold_context(x, t, dt, ctx):
    """Fill ``ctx`` (N_CTX,) for :func:`held_point` from the state ``x`` at the step start t, step dt (not k_max)."""
    cf, sf, ct, st, cp, sp = euler_trig_inline(x[IPHI], x[ITHETA], x[IPSI])
    (ctx[CTX_R00], ctx[CTX_R01], ctx[CTX_R02], ctx[CTX_R10], ctx[CTX_R11], ctx[CTX_R12], ctx[CTX_R20], ctx[CTX_R21],
     ctx[CTX_R22]) = rzyx_terms_inline(cf, sf, ct, st, cp, sp)
    for j in range(3):
        ctx[CTX_X + j] = x[IX + j]
    for j in range(6):
        ctx[CTX_U + j] = x[IU + j]
    ctx[CTX_T] = t + 0.5 * dt
    ctx[CTX_HALF_DT] = 0.5 * dt


class LineSet(NamedTuple):
    """Straight rows of equally spaced sea-sample points of a craft (foil strips, hull stations).

    Point indices are those of the held-sea array: strips 0..NS-1, struts NS..NS+2, hull stations
    NS+3.. . ``line_of[j]``: row of point j or -1; ``rows[L, 0]``: point count M of row L, then its
    M point indices in order; ``geo[L]``: body offset of the first point and the spacing [m].
    Struts whose sample point is a strip-row point shifted by the one body offset ``att_shift`` [m]
    (straight up or down the strut) are attached to that row point: ``att[L, 0]``: number of
    attached points of row L, ``att[L, 1 + m]``: the point attached to its m-th point or -1
    (:func:`~hydrofoil_env.sea.spectral.components_line_row_attached`).
    """

    line_of: np.ndarray  # (P,) int64
    rows: np.ndarray  # (L, 1 + max M) int64
    geo: np.ndarray  # (L, 6) float [m]
    att: np.ndarray  # (L, 1 + max M) int64
    att_shift: np.ndarray  # (3,) float [m]


def _runs(ids: list[int], r: np.ndarray, fixed: tuple[int, int], along: int, out: list) -> None:
    """Append (indices, r0, d) for each run of >= LINE_MIN_POINTS equally spaced points sharing ``fixed``."""
    keys: dict[tuple[float, float], list[int]] = {}
    for j in ids:
        keys.setdefault((float(r[j, fixed[0]]), float(r[j, fixed[1]])), []).append(j)
    for group in keys.values():
        group.sort(key=lambda j: r[j, along])
        a = 0
        while a < len(group):
            b = a + 1
            if b < len(group):
                d = r[group[b], along] - r[group[a], along]
                while b + 1 < len(group) and d > 0.0 and abs(r[group[b + 1], along] - r[group[a], along]
                                                             - (b + 1 - a) * d) <= LINE_TOL:
                    b += 1
            run = group[a:b + 1]
            if len(run) >= LINE_MIN_POINTS:
                step = (r[run[-1]] - r[run[0]]) / (len(run) - 1)
                out.append((run, r[run[0]].copy(), step))
                a = b + 1
            else:
                a += 1


_LINE_CACHE = IdentityMemo("craft.sampling._LINE_CACHE", 64)
"""(model.strip, model.hull, model.strut) -> their :class:`LineSet` (:func:`point_lines`).

Owner: this module. Keyed by the identity of the three arrays (a model's arrays are not changed in
place once built). Lifetime: until 64 other models have been seen, or :func:`~hydrofoil_env.caches.clear_caches`; an
entry keeps the three arrays alive."""


def point_lines(model) -> LineSet:
    """The :class:`LineSet` of a craft model (cached per model arrays).

    Foil strips sharing (x, z) and hull stations sharing z (all at y = 0), sorted along the row;
    runs of at least ``LINE_MIN_POINTS`` points equally spaced to ``LINE_TOL``; struts above or
    below a strip-row point attached to it (:func:`_attach_struts`).
    """
    hit = _LINE_CACHE.lookup(model.strip, model.hull, model.strut)
    if hit is not None:
        return hit
    ns = model.strip.shape[0]
    n_pts = ns + 3 + model.hull.shape[0]
    r = np.zeros((n_pts, 3))
    r[:ns] = model.strip[:, [S_X, S_Y, S_Z]]
    r[ns + 3:, 0] = model.hull[:, H_X]
    r[ns + 3:, 2] = model.hull[:, H_Z]
    found: list = []
    _runs(list(range(ns)), r, (0, 2), 1, found)
    _runs(list(range(ns + 3, n_pts)), r, (1, 2), 0, found)
    line_of = np.full(n_pts, -1, dtype=np.int64)
    rows = np.zeros((max(1, len(found)), 1 + max([len(f[0]) for f in found], default=1)), dtype=np.int64)
    geo = np.zeros((rows.shape[0], 6))
    for L, (run, r0, d) in enumerate(found):
        rows[L, 0] = len(run)
        rows[L, 1:1 + len(run)] = run
        line_of[run] = L
        geo[L, :3] = r0
        geo[L, 3:] = d
    att = np.full(rows.shape, -1, dtype=np.int64)
    att[:, 0] = 0
    shift = _attach_struts(model, rows, line_of, att)
    out = LineSet(line_of, rows, geo, att, shift)
    return _LINE_CACHE.store((model.strip, model.hull, model.strut), out)


def _attach_struts(model, rows: np.ndarray, line_of: np.ndarray, att: np.ndarray) -> np.ndarray:
    """Attach each strut whose (x, y) is a strip-row point's, at one common z offset, to that point (in ``att``).

    Returns:
        The common body offset of the attached strut points from their row points [m] (zeros if none).
    """
    ns = model.strip.shape[0]
    shift = None
    for s in range(model.strut.shape[0]):
        sx, sy, sz = model.strut[s, T_X], model.strut[s, T_Y], model.strut[s, T_ZSAMPLE]
        for k in range(ns):
            L = line_of[k]
            if L < 0 or abs(model.strip[k, S_X] - sx) > LINE_TOL or abs(model.strip[k, S_Y] - sy) > LINE_TOL:
                continue
            dz = float(sz - model.strip[k, S_Z])
            if shift is None:
                shift = dz
            if dz == shift:
                m = int(np.flatnonzero(rows[L, 1:1 + rows[L, 0]] == k)[0])
                att[L, 1 + m] = ns + s
                att[L, 0] += 1
            break
    return np.array([0.0, 0.0, 0.0 if shift is None else shift])


@njit(cache=True, nogil=True)
def line_scratch(sea, i, n_pts):
    """Per-craft scratch of the row sampler, the tuple ``ln`` (fields ``LN_*``).

    (pre (4, N), scr (9, N), buf (P, N_SB): the sea sampled now, now (N_CTX,): the current state's
    point context, with k_max of the rows at ``CTX_KMAX``).
    """
    n_comp = sea.amp.shape[1]
    pre = np.empty((4, n_comp))
    cnow = np.zeros(N_CTX)
    if sea.mode == MODE_COMPONENTS and n_comp >= _FAST_ROW_MIN:
        cnow[CTX_KMAX] = line_constants(sea.amp, sea.omega, sea.kx, sea.ky, i, pre)
    return pre, np.empty((9, n_comp)), np.zeros((n_pts, N_SB)), cnow


@njit(inline="always")
def ned_offset(c, dx, dy, dz):
    """NED image of the body offset (dx, dy, dz) [m] under the affine map of :func:`held_point`."""
    hd = c[CTX_HALF_DT]
    bx = dx + hd * (c[CTX_Q] * dz - c[CTX_R] * dy)
    by = dy + hd * (c[CTX_R] * dx - c[CTX_P] * dz)
    bz = dz + hd * (c[CTX_P] * dy - c[CTX_Q] * dx)
    return (c[CTX_R00] * bx + c[CTX_R01] * by + c[CTX_R02] * bz,
            c[CTX_R10] * bx + c[CTX_R11] * by + c[CTX_R12] * bz,
            c[CTX_R20] * bx + c[CTX_R21] * by + c[CTX_R22] * bz)


@njit(inline="always")
def fill_line(sea, i, L, lines, pre, scr, c, buf, dz_att, zeta_only):
    """Sample the sea at every point of row L (and its attached struts) into ``buf`` (hold layout).

    ``c`` is a :func:`held_point` context: the step start (held sea: midpoint time and predicted
    points) or the current state with dt/2 = 0 (sea sampled now at the points). The row's NED start
    and spacing follow from the same affine map as each point's. ``scr[6:9]`` must hold the shift
    factors of ``lines.att_shift`` (:func:`~hydrofoil_env.sea.spectral.shift_phasors`) if the row
    has attached points; ``dz_att`` is the NED z of that shift [m]. ``zeta_only``: a row at or above
    the mean surface gets the elevation only (``buf[., SB_FLAG] = 2``, see :func:`hull_row_velocities`).
    """
    g = lines.geo
    p0x, p0y, p0z = held_point(c, g[L, 0], g[L, 1], g[L, 2])
    sx, sy, sz = ned_offset(c, g[L, 3], g[L, 4], g[L, 5])
    m = lines.rows[L, 0]
    components_line_row_attached(sea.amp, sea.omega, sea.kx, sea.ky, sea.phase, i, c[CTX_T], p0x, p0y, p0z, sx, sy,
                                 sz, pre, c[CTX_KMAX], scr, buf, lines.rows[L, 1:1 + m], lines.att[L, 1:1 + m], dz_att,
                                 zeta_only)
    f_r = ramp_factor(c[CTX_T], sea.ramp_on, sea.ramp_s)
    if f_r != 1.0:  # the ramp-in: the row's points and the attached points it filled (empty before)
        for a in range(m):
            _ramp_row(buf, lines.rows[L, 1 + a], f_r)
            if lines.att[L, 1 + a] >= 0:
                _ramp_row(buf, lines.att[L, 1 + a], f_r)


@njit(inline="always")
def _ramp_row(buf, r, f_r):
    """Scale buffer row r by the ramp-in factor: all of it if filled (flag 1), the elevation if zeta-only (2)."""
    if buf[r, SB_FLAG] == 1.0:
        for q in range(SB_VD + 1):  # SB_ZETA .. SB_VD
            buf[r, q] *= f_r
    elif buf[r, SB_FLAG] == 2.0:
        buf[r, SB_ZETA] *= f_r


@njit(cache=True, nogil=True)
def fill_row(sea, i, L, lines, ln, c, buf):
    """:func:`fill_line` of row L with the full kinematics and no attached-strut shift.

    One compiled copy, not inlined, for the rare and the optional callers (:func:`hull_row_velocities`,
    :func:`sample_strip_rates`).
    """
    zeta_only = buf.shape[0] < 0  # False, typed bool: a literal would compile a second row sampler
    fill_line(sea, i, L, lines, ln[LN_PRE], ln[LN_SCR], c, buf, 0.0, zeta_only)


@njit(cache=True, nogil=True)
def hull_row_velocities(sea, i, L, lines, ln, c, buf):
    """Add the orbital velocities to row L of ``buf`` sampled with the elevation only (``buf[., SB_FLAG] == 2``).

    The hull stations need them only where the keel is immersed, which is rare: the row is sampled
    again in full (same context ``c``) and only its velocities are taken, so the elevation (and the
    contact decision made from it) stays that of the first pass.
    """
    tmp = np.zeros((buf.shape[0], N_SB))
    fill_row(sea, i, L, lines, ln, c, tmp)
    for a in range(lines.rows[L, 0]):
        r = lines.rows[L, 1 + a]
        buf[r, SB_VN] = tmp[r, SB_VN]
        buf[r, SB_VE] = tmp[r, SB_VE]
        buf[r, SB_VD] = tmp[r, SB_VD]
        buf[r, SB_FLAG] = 1.0


@njit(cache=True, nogil=True)
def sample_strip_rates(sea, i, strip, lines, ln, c, buf, use_lines):
    """Rate of the NED orbital velocity along each strip's path into ``buf[:NS, SB_AN:SB_AD + 1]`` [m/s^2].

    Forward difference of the sea sampled as :func:`sample_points` samples it (context ``c``: the held
    midpoint or the current state, with its body velocities): ``buf``'s strip velocities (this call's
    sample, taken first) and the sea at t + ``WAVE_INERTIA_DELTA`` with the points moved along their
    velocity by the same time (:func:`held_point` with dt/2 shifted by the same amount). Rows are
    sampled by :func:`fill_row` into a scratch buffer (their attached struts' rows there are not used).
    """
    ns = strip.shape[0]
    b = np.zeros((buf.shape[0], N_SB))
    cs = c.copy()
    cs[CTX_T] += WAVE_INERTIA_DELTA
    cs[CTX_HALF_DT] += WAVE_INERTIA_DELTA
    for j in range(ns):
        if b[j, SB_FLAG] != 0.0:
            continue
        if use_lines and lines.line_of[j] >= 0:
            fill_row(sea, i, lines.line_of[j], lines, ln, cs, b)
            continue
        sx, sy, sz = held_point(cs, strip[j, S_X], strip[j, S_Y], strip[j, S_Z])
        zeta, vn, ve, vd = sea_point(sea, i, cs[CTX_T], sx, sy, sz, strip[j, S_X], strip[j, S_Y])
        b[j, SB_VN] = vn
        b[j, SB_VE] = ve
        b[j, SB_VD] = vd
        b[j, SB_FLAG] = 1.0
    h = 1.0 / WAVE_INERTIA_DELTA
    for j in range(ns):
        for q in range(3):
            buf[j, SB_AN + q] = (b[j, SB_VN + q] - buf[j, SB_VN + q]) * h


@njit(cache=True, nogil=True)
def sample_points(sea, i, strip, strut, hull, zeta_bound, full, held, hold, ctx, lines, ln, use_lines, rates):
    """Sample the sea of every point this evaluation reads, into ``hold`` (held) or ``ln[LN_BUF]`` (now).

    One call per derivative evaluation, before the strip, strut and hull loops, which then only read
    rows (zeta, v_n, v_e, v_d, filled) of that buffer. Keeping the per-point work out of inlined
    helpers that take the sea view matters: numba reference-counts every array of a tuple bound to
    an inlined function's argument, which cost ~70 % of a calm-water evaluation. ``ln[LN_NOW]`` holds the
    current state's :func:`held_point` context (R, p, dt/2 = 0, time). Points: strips, struts (at
    ``T_ZSAMPLE``) and the hull stations that could touch the water (``z_keel + zeta_bound >= 0``,
    every one if ``full``). Held mode samples a point once per step (flag ``hold[j, SB_FLAG]``) at the
    step midpoint and its :func:`held_point` prediction; otherwise at the current time and point
    ``p + R r``. Points on a row (``use_lines``) are sampled with their row (:func:`fill_line`).
    ``rates``: also the strips' orbital-velocity rates (:func:`sample_strip_rates`), when the strips
    are sampled (the context ``ln[LN_NOW]`` must then hold the body velocities).
    """
    buf = hold if held else ln[LN_BUF]
    cn = ln[LN_NOW]
    line_of = lines.line_of
    amp = sea.amp
    fast = sea.mode == MODE_COMPONENTS and amp.shape[1] >= _FAST_ROW_MIN
    calm = sea.mode == MODE_COMPONENTS and amp.shape[1] == 0
    ns = strip.shape[0]
    nt = strut.shape[0]
    shifted = False
    dz_att = 0.0
    f_r = ramp_factor(ctx[CTX_T] if held else cn[CTX_T], sea.ramp_on, sea.ramp_s)  # one sample time per call
    rates_now = rates and not calm and buf[0, SB_FLAG] == 0.0  # the strips are sampled in this call
    for j in range(ns + nt + hull.shape[0]):
        if buf[j, SB_FLAG] != 0.0:
            continue
        if j < ns:
            rx, ry, rz = strip[j, S_X], strip[j, S_Y], strip[j, S_Z]
        elif j < ns + nt:
            rx, ry, rz = strut[j - ns, T_X], strut[j - ns, T_Y], strut[j - ns, T_ZSAMPLE]
        else:
            rx, ry, rz = hull[j - ns - nt, H_X], 0.0, hull[j - ns - nt, H_Z]
            if hull_out_of_reach(cn[CTX_Z] + cn[CTX_R20] * rx + cn[CTX_R22] * rz, zeta_bound, full):
                continue
        if use_lines and line_of[j] >= 0:
            L = line_of[j]
            c = ctx if held else cn
            if lines.att[L, 0] > 0 and not shifted:  # the shift factors of the attached struts, once per call
                shifted = True
                a = lines.att_shift
                dx, dy, dz_att = ned_offset(c, a[0], a[1], a[2])
                shift_phasors(sea.kx, sea.ky, ln[LN_PRE], i, dx, dy, dz_att, ln[LN_SCR])
            hull_row = lines.rows[L, 1] >= ns + nt  # the hull row: zeta only
            fill_line(sea, i, L, lines, ln[LN_PRE], ln[LN_SCR], c, buf, dz_att, hull_row)
            continue
        if calm:
            zeta, vn, ve, vd = 0.0, 0.0, 0.0, 0.0
        else:
            if held:
                sx, sy, sz = held_point(ctx, rx, ry, rz)
                ts = ctx[CTX_T]
            elif j < ns + nt:
                sx = cn[CTX_X] + cn[CTX_R00] * rx + cn[CTX_R01] * ry + cn[CTX_R02] * rz
                sy = cn[CTX_Y] + cn[CTX_R10] * rx + cn[CTX_R11] * ry + cn[CTX_R12] * rz
                sz = cn[CTX_Z] + cn[CTX_R20] * rx + cn[CTX_R21] * ry + cn[CTX_R22] * rz
                ts = cn[CTX_T]
            else:  # the hull stations' own expression (y = 0 dropped), as before
                sx = cn[CTX_X] + cn[CTX_R00] * rx + cn[CTX_R02] * rz
                sy = cn[CTX_Y] + cn[CTX_R10] * rx + cn[CTX_R12] * rz
                sz = cn[CTX_Z] + cn[CTX_R20] * rx + cn[CTX_R22] * rz
                ts = cn[CTX_T]
            if fast:
                zeta, vn, ve, vd = _fast_row(amp, sea.omega, sea.kx, sea.ky, sea.phase, i, ts, sx, sy, sz)
                zeta, vn, ve, vd = f_r * zeta, f_r * vn, f_r * ve, f_r * vd
            else:  # (sea_sample applies the ramp itself)
                zeta, vn, ve, vd = sea_sample(sea, i, ts, sx, sy, sz, rx, ry)
        buf[j, SB_ZETA] = zeta
        buf[j, SB_VN] = vn
        buf[j, SB_VE] = ve
        buf[j, SB_VD] = vd
        buf[j, SB_FLAG] = 1.0
    if rates_now:
        sample_strip_rates(sea, i, strip, lines, ln, ctx if held else cn, buf, use_lines)
