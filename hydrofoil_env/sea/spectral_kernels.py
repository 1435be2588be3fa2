"""Compiled kernels of the spectral sea: Airy component sums at points, along rows and for whole craft.

Sums run in source order with no fastmath (bit-identical in every compiled copy, issue 17);
sin/cos use a Cody-Waite reduction and exp a short Taylor series on the bounded arguments of the
sea (see the comments at each helper). Rows of points (foil strips, keel) are sampled by phasor
recurrence from their shallow end (factors only shrink, issue 16). The sea object that owns the
component arrays is :class:`hydrofoil_env.sea.spectral.SpectralSea`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..constants import G
from .core_view import ramp_factor, sea_at

# Cody-Waite split of pi/2 (Cephes DP1..DP3 for pi/4, doubled): n * _PIO2_1 is exact for |n| < 2^29.
_PIO2_1 = 2.0 * 7.85398125648498535156e-1
_PIO2_2 = 2.0 * 3.77489470793079817668e-8
_PIO2_3 = 2.0 * 2.69515142907905952645e-15
_TWO_OVER_PI = 2.0 / math.pi
# Cephes sin/cos minimax coefficients on [-pi/4, pi/4].
_S0, _S1, _S2 = 1.58962301576546568060e-10, -2.50507477628578072866e-8, 2.75573136213857245213e-6
_S3, _S4, _S5 = -1.98412698295895385996e-4, 8.33333333332211858878e-3, -1.66666666666666307295e-1
_C0, _C1, _C2 = -1.13585365213876817300e-11, 2.08757008419747316778e-9, -2.75573141792967388112e-7
_C3, _C4, _C5 = 2.48015872888517045348e-5, -1.38888888888730564116e-3, 4.16666666666665929218e-2
_EXP_FLOOR = -64.0  # exp(-k d) is clamped at exp(-64)
_INV_G = 1.0 / G
# Taylor coefficients 1 / m! of exp.
_E0 = 1.0
_E1 = 1.0
_E2 = 0.5
_E3 = 0.16666666666666666
_E4 = 0.041666666666666664
_E5 = 0.008333333333333333
_E6 = 0.001388888888888889
_E7 = 0.0001984126984126984
_E8 = 2.48015873015873e-05
_E9 = 2.7557319223985893e-06
_E10 = 2.755731922398589e-07
_E11 = 2.505210838544172e-08
_E12 = 2.08767569878681e-09
_E13 = 1.6059043836821613e-10
_E14 = 1.1470745597729725e-11
_E15 = 7.647163731819816e-13
_E16 = 4.779477332387385e-14

# No fastmath anywhere in the sea kernels (issue 17): with "reassoc" / "contract" LLVM may vectorise a
# component sum or fuse a multiply-add differently in each copy of a kernel (the standalone cached
# one, the copy linked into a freshly compiled caller), so a run that compiled the kernels gave other
# bits than one that loaded them from the cache. Strict IEEE code gives the same bits in every copy.


@njit(inline="always")
def _sincos(arg):
    """(cos, sin) of ``arg`` [rad], branch-free: Cody-Waite reduction mod pi/2, Cephes polynomials."""
    q = np.rint(arg * _TWO_OVER_PI)
    r = ((arg - q * _PIO2_1) - q * _PIO2_2) - q * _PIO2_3
    h = np.floor(q * 0.5)
    swap = q - 2.0 * h  # 1 for odd quadrants
    sign = 1.0 - 2.0 * (h - 2.0 * np.floor(h * 0.5))  # -1 for quadrants 2, 3
    r2 = r * r
    sr = r + r * r2 * (((((_S0 * r2 + _S1) * r2 + _S2) * r2 + _S3) * r2 + _S4) * r2 + _S5)
    cr = 1.0 - 0.5 * r2 + r2 * r2 * (((((_C0 * r2 + _C1) * r2 + _C2) * r2 + _C3) * r2 + _C4) * r2 + _C5)
    return sign * (cr - swap * (cr + sr)), sign * (sr + swap * (cr - sr))


@njit(inline="always")
def _exp_small(x):
    """exp(x) for -64 <= x <= 64 (x is clamped below at -64): Taylor of exp(x / 128), 7 squarings."""
    x = x if x > _EXP_FLOOR else _EXP_FLOOR
    u = x * (1.0 / 128.0)
    p = _E16
    p = p * u + _E15
    p = p * u + _E14
    p = p * u + _E13
    p = p * u + _E12
    p = p * u + _E11
    p = p * u + _E10
    p = p * u + _E9
    p = p * u + _E8
    p = p * u + _E7
    p = p * u + _E6
    p = p * u + _E5
    p = p * u + _E4
    p = p * u + _E3
    p = p * u + _E2
    p = p * u + _E1
    p = p * u + _E0
    p = p * p
    p = p * p
    p = p * p
    p = p * p
    p = p * p
    p = p * p
    return p * p


@njit(cache=True, nogil=True)
def components_point_fast(amp, omega, kx, ky, phase, t, x, y, z):
    """Drop-in, vectorised :func:`~hydrofoil_env.sea.kinematics.components_point` (same signature).

    Same contract: (N,) component arrays [m, rad/s, rad/m, rad/m, rad], time t [s], NED point
    (x, y, z) [m]; returns (zeta, v_n, v_e, v_d) [m, m/s]. Components with omega = 0 contribute
    nothing (the contract kernel needs amp = 0 there).
    """
    depth = z if z > 0.0 else 0.0
    zs = 0.0
    vn = 0.0
    ve = 0.0
    vd = 0.0
    for j in range(amp.shape[0]):
        w = omega[j]
        k = w * w * _INV_G
        c, sn = _sincos(kx[j] * x + ky[j] * y - w * t + phase[j])
        vel = amp[j] * w * _exp_small(-k * depth)
        uh = vel * c * (1.0 / k if k > 0.0 else 0.0)
        zs += amp[j] * c
        vn += uh * kx[j]
        ve += uh * ky[j]
        vd -= vel * sn
    return zs, vn, ve, vd


@njit(cache=True, nogil=True)
def components_point_fast_row(amp, omega, kx, ky, phase, i, t, x, y, z):
    """:func:`components_point_fast` on row ``i`` of (n, N) component arrays (no slicing)."""
    depth = z if z > 0.0 else 0.0
    zs = 0.0
    vn = 0.0
    ve = 0.0
    vd = 0.0
    for j in range(amp.shape[1]):
        w = omega[i, j]
        k = w * w * _INV_G
        c, sn = _sincos(kx[i, j] * x + ky[i, j] * y - w * t + phase[i, j])
        vel = amp[i, j] * w * _exp_small(-k * depth)
        uh = vel * c * (1.0 / k if k > 0.0 else 0.0)
        zs += amp[i, j] * c
        vn += uh * kx[i, j]
        ve += uh * ky[i, j]
        vd -= vel * sn
    return zs, vn, ve, vd


@njit(cache=True, nogil=True)
def _phasor_pass(kx, ky, omega, phase, k, t, x, y, depth, cbuf, sbuf, ebuf):
    """cos, sin of kx x + ky y - omega t + phase and exp(-k depth) per component (vectorisable)."""
    for j in range(kx.shape[0]):
        c, sn = _sincos(kx[j] * x + ky[j] * y - omega[j] * t + phase[j])
        cbuf[j] = c
        sbuf[j] = sn
        ebuf[j] = _exp_small(-k[j] * depth)


@njit(cache=True, nogil=True)
def _prepare(amp, omega, kx, ky):
    """Per-component k = omega^2 / g, a omega and the unit travel direction (ux, uy)."""
    n_comp = amp.shape[0]
    k = omega * omega * _INV_G
    aw = amp * omega
    ux = np.empty(n_comp)
    uy = np.empty(n_comp)
    for j in range(n_comp):
        if k[j] > 0.0:
            ux[j] = kx[j] / k[j]
            uy[j] = ky[j] / k[j]
        else:
            ux[j] = 0.0
            uy[j] = 0.0
    return k, aw, ux, uy


@njit(cache=True, nogil=True)
def components_craft_into(amp, omega, kx, ky, phase, t, pts, zeta_out, vel_out):
    """:func:`components_point_fast` for all P points of one craft at one time, into outputs.

    Args:
        amp, omega, kx, ky, phase: (N,) component arrays [m, rad/s, rad/m, rad/m, rad].
        t: Time [s].
        pts: (P, 3) NED points [m].
        zeta_out: (P,) output elevation (up) [m].
        vel_out: (P, 3) output NED orbital velocity [m/s].
    """
    for p in range(pts.shape[0]):
        z, vn, ve, vd = components_point_fast(amp, omega, kx, ky, phase, t, pts[p, 0], pts[p, 1], pts[p, 2])
        zeta_out[p] = z
        vel_out[p, 0] = vn
        vel_out[p, 1] = ve
        vel_out[p, 2] = vd


@njit(cache=True, nogil=True)
def components_line_into(amp, omega, kx, ky, phase, t, p0, step, zeta_out, vel_out):
    """The contract kernel at M equally spaced points p0 + m step, m = 0..M-1, by phasor recurrence.

    Exact to rounding: per component the phasor exp(i (k.p0 - omega t + eps)) and depth factor
    exp(-k d0) are computed once, then advanced point by point by the fixed factors
    exp(i k.step) and exp(-k step_z) (one complex and one real multiply per point and component
    instead of fresh sin, cos and exp). Meant for foil strips and other straight rows of points.
    If the row is not wholly at or below the mean surface (the depth clamp max(z, 0) is not
    linear there) or max(k) |step_z| > 64, it falls back to :func:`components_craft_into`.

    Args:
        amp, omega, kx, ky, phase: (N,) component arrays [m, rad/s, rad/m, rad/m, rad].
        t: Time [s].
        p0: (3,) NED position of the first point [m].
        step: (3,) NED spacing between consecutive points [m].
        zeta_out: (M,) output elevation (up) [m]; M sets the number of points.
        vel_out: (M, 3) output NED orbital velocity [m/s].
    """
    n_pts = zeta_out.shape[0]
    n_comp = amp.shape[0]
    if n_pts == 0:
        return
    k, aw, ux, uy = _prepare(amp, omega, kx, ky)
    k_max = 0.0
    for j in range(n_comp):
        k_max = max(k_max, k[j])
    z_last = p0[2] + (n_pts - 1) * step[2]
    if p0[2] < 0.0 or z_last < 0.0 or k_max * abs(step[2]) > -_EXP_FLOOR:
        pts = np.empty((n_pts, 3))
        for m in range(n_pts):
            for c in range(3):
                pts[m, c] = p0[c] + m * step[c]
        components_craft_into(amp, omega, kx, ky, phase, t, pts, zeta_out, vel_out)
        return
    # walk from the shallow end, so the depth factors only shrink (a clamped start stays below exp(-64))
    m0, dm = (n_pts - 1, -1) if step[2] < 0.0 else (0, 1)
    start = np.empty(3)
    for c in range(3):
        start[c] = p0[c] + m0 * step[c]
    cb = np.empty(n_comp)
    sb = np.empty(n_comp)
    eb = np.empty(n_comp)
    cs = np.empty(n_comp)
    ss = np.empty(n_comp)
    es = np.empty(n_comp)
    zero = np.zeros(n_comp)
    _phasor_pass(kx, ky, omega, phase, k, t, start[0], start[1], start[2], cb, sb, eb)
    _phasor_pass(kx, ky, zero, zero, k, 0.0, dm * step[0], dm * step[1], dm * step[2], cs, ss, es)
    for m in range(n_pts):
        zs, vn, ve, vd = _line_point(amp, aw, ux, uy, cb, sb, eb, cs, ss, es, True)
        mr = m0 + dm * m
        zeta_out[mr] = zs
        vel_out[mr, 0] = vn
        vel_out[mr, 1] = ve
        vel_out[mr, 2] = vd


@njit(inline="always")
def _line_point(amp, aw, ux, uy, cb, sb, eb, cs, ss, es, advance):
    """Sums of one point of a row from the phasors (cb, sb, eb).

    With ``advance`` the phasors are then advanced by (cs, ss, es) to the next point; otherwise the
    sums are those of the point shifted by the factors (cs, ss, es) and the phasors are unchanged.
    """
    zs = 0.0
    vn = 0.0
    ve = 0.0
    vd = 0.0
    for j in range(amp.shape[0]):
        if advance:
            c = cb[j]
            sn = sb[j]
            e = eb[j]
        else:
            c = cb[j] * cs[j] - sb[j] * ss[j]
            sn = sb[j] * cs[j] + cb[j] * ss[j]
            e = eb[j] * es[j]
        zs += amp[j] * c
        vel = aw[j] * e
        uh = vel * c
        vn += uh * ux[j]
        ve += uh * uy[j]
        vd -= vel * sn
        if advance:
            cb[j] = c * cs[j] - sn * ss[j]  # advance to the next point
            sb[j] = sn * cs[j] + c * ss[j]
            eb[j] = e * es[j]
    return zs, vn, ve, vd


@njit(inline="always")
def _line_zeta(amp, cb, sb, cs, ss):
    """Elevation of one point of a row from the phasors (cb, sb), then advance them by (cs, ss)."""
    zs = 0.0
    for j in range(amp.shape[0]):
        c = cb[j]
        sn = sb[j]
        zs += amp[j] * c
        cb[j] = c * cs[j] - sn * ss[j]
        sb[j] = sn * cs[j] + c * ss[j]
    return zs


@njit(cache=True, nogil=True)
def line_constants(amp, omega, kx, ky, i, pre):
    """Per-component constants of row i for :func:`components_line_row`, into ``pre`` (4, N).

    Rows: a omega [m/s], unit travel direction (k_x / k, k_y / k) [-], k = omega^2 / g [rad/m].

    Returns:
        max k [rad/m].
    """
    k_max = 0.0
    for j in range(amp.shape[1]):
        w = omega[i, j]
        k = w * w * _INV_G
        pre[0, j] = amp[i, j] * w
        pre[1, j] = kx[i, j] / k if k > 0.0 else 0.0
        pre[2, j] = ky[i, j] / k if k > 0.0 else 0.0
        pre[3, j] = k
        k_max = max(k_max, k)
    return k_max


@njit(cache=True, nogil=True)
def components_line_row(amp, omega, kx, ky, phase, i, t, p0x, p0y, p0z, sx, sy, sz, pre, k_max, scr, out, rows):
    """:func:`components_point_fast_row` at the M points p0 + m s of a straight row, by phasor recurrence.

    Per component the phasor exp(i (k.p0 - omega t + eps)) and depth factor exp(-k d0) are computed
    once (as in ``components_point_fast_row``) and advanced point to point by exp(i k.s) and
    exp(-k s_z): one complex and one real multiply per point and component instead of a fresh
    sin, cos and exp. Equal to the direct evaluation at each point to ~1e-12 of the amplitude sum
    (the direct phase argument itself carries ~1e-16 |arg| rounding). A row crossing the mean
    surface is two straight segments (the depth clamp max(z, 0) is linear on each): the depth
    factor restarts at the first point past the crossing (one exp per component). Where
    max(k) |s_z| > 64 the points are evaluated directly.

    Args:
        amp, omega, kx, ky, phase: (n, N) component arrays [m, rad/s, rad/m, rad/m, rad].
        i: Row (craft).
        t: Time [s].
        p0x, p0y, p0z: NED position of the first point [m].
        sx, sy, sz: NED spacing of the points [m].
        pre: (4, N) from :func:`line_constants` for row i; k_max its return value [rad/m].
        scr: (6, N) scratch.
        out: (P, >= 5) output: row ``rows[m]`` gets (zeta, v_n, v_e, v_d) of point m and out[., 4] = 1.
        rows: (M,) output rows; M sets the number of points.
    """
    _line_row(amp, omega, kx, ky, phase, i, t, p0x, p0y, p0z, sx, sy, sz, pre, k_max, scr, out, rows, rows, False,
              0.0, False)


@njit(cache=True, nogil=True)
def components_line_row_attached(amp, omega, kx, ky, phase, i, t, p0x, p0y, p0z, sx, sy, sz, pre, k_max, scr, out,
                                 rows, att, dz_att, zeta_only):
    """:func:`components_line_row` that also samples points attached to the row's points by one fixed shift.

    Point m's attached point (output row ``att[m]`` >= 0) lies at p0 + m s + d; its phasor and depth
    factor are point m's times the shift factors exp(i k.d), exp(-k d_z) of :func:`shift_phasors`,
    in ``scr[6:9]``, so it costs one pass of sums instead of a fresh sin, cos and exp per component
    (equal to the direct evaluation to ~1e-12 of the amplitude sum). Attached points are only
    sampled where the row is wholly submerged, the attached point is at or below the mean surface
    (NED z + ``dz_att`` >= 0) and max(k) |dz_att| <= 64 (32 for a shift upwards, see :func:`_line_row`);
    the others are left untouched
    (``out[., 4]`` stays as it was) for the caller to sample directly.

    With ``zeta_only``, a row wholly at or above the mean surface (the hull keel) gets the elevation
    only (one multiply-add per point and component besides the phasor advance): ``out[., 0]`` is
    written and ``out[., 4]`` set to 2, the velocities are not written.

    Args:
        scr: (9, N) scratch; rows 6-8 hold the shift factors.
        att: (M,) output row of the point attached to row point m, or -1.
        dz_att: NED z of the shift d [m].
        zeta_only: Elevation only for a row at or above the mean surface.
        (the rest as :func:`components_line_row`)
    """
    _line_row(amp, omega, kx, ky, phase, i, t, p0x, p0y, p0z, sx, sy, sz, pre, k_max, scr, out, rows, att, True,
              dz_att, zeta_only)


@njit(cache=True, nogil=True)
def shift_phasors(kx, ky, pre, i, dx, dy, dz, scr):
    """Shift factors cos, sin of k.d and exp(-k d_z) of row i into ``scr[6:9]`` for NED shift d [m]."""
    k = pre[3]
    for j in range(kx.shape[1]):
        c, sn = _sincos(kx[i, j] * dx + ky[i, j] * dy)
        scr[6, j] = c
        scr[7, j] = sn
        scr[8, j] = _exp_small(-k[j] * dz)


@njit(inline="always")
def _line_row(amp, omega, kx, ky, phase, i, t, p0x, p0y, p0z, sx, sy, sz, pre, k_max, scr, out, rows, att, has_att,
              dz_att, zeta_only):
    """The row sampler of :func:`components_line_row` (attached points if ``has_att``, see ``zeta_only`` there).

    The row is walked from its shallow end, so the depth factors only shrink along it: a factor
    clamped at the start (k d > 64) stays at or below exp(-64) instead of growing by exp(k |s_z|)
    per point (walked from the deep end, a rolled foil's high-k components came out up to ~1e30
    times too large). An attached point above its row point (``dz_att`` < 0) multiplies the row's
    factor by up to exp(k |dz_att|), so attachment is taken only where max(k) |dz_att| <= 32: a
    clamped factor then stays below exp(-32).
    """
    n_pts = rows.shape[0]
    m0 = 0
    dm = 1
    if sz < 0.0:  # start at the other end: point m of the walk is row point n_pts - 1 - m
        p0x += (n_pts - 1) * sx
        p0y += (n_pts - 1) * sy
        p0z += (n_pts - 1) * sz
        sx, sy, sz = -sx, -sy, -sz
        m0 = n_pts - 1
        dm = -1
    z_last = p0z + (n_pts - 1) * sz
    m_sw = n_pts  # crossing rows: the first submerged point
    if p0z >= 0.0 and k_max * sz <= -_EXP_FLOOR:  # wholly submerged (sz >= 0)
        d0 = p0z
        dz = sz
    elif z_last <= 0.0:  # wholly at or above the mean surface
        d0 = 0.0
        dz = 0.0
    elif k_max * sz <= -_EXP_FLOOR:  # the row rises out of the water once: above, then submerged
        m_sw = 1
        while p0z + m_sw * sz <= 0.0:
            m_sw += 1
        d0 = 0.0
        dz = 0.0
    else:
        for m in range(n_pts):
            r = rows[m0 + dm * m]
            out[r, 0], out[r, 1], out[r, 2], out[r, 3] = components_point_fast_row(
                amp, omega, kx, ky, phase, i, t, p0x + m * sx, p0y + m * sy, p0z + m * sz)
            out[r, 4] = 1.0
        return
    k = pre[3]
    cb = scr[0]
    sb = scr[1]
    eb = scr[2]
    cs = scr[3]
    ss = scr[4]
    es = scr[5]
    for j in range(amp.shape[1]):
        c, sn = _sincos(kx[i, j] * p0x + ky[i, j] * p0y - omega[i, j] * t + phase[i, j])
        cb[j] = c
        sb[j] = sn
        c, sn = _sincos(kx[i, j] * sx + ky[i, j] * sy)
        cs[j] = c
        ss[j] = sn
    crossing = m_sw < n_pts
    above = d0 == 0.0 and dz == 0.0  # the (first) segment at or above the mean surface
    submerged = not above and not crossing  # the whole row
    amp_i = amp[i]
    if zeta_only and above and not crossing:
        for m in range(n_pts):
            r = rows[m0 + dm * m]
            out[r, 0] = _line_zeta(amp_i, cb, sb, cs, ss)
            out[r, 4] = 2.0
        return
    if above:  # exp(-k * 0) = 1 exactly
        for j in range(amp.shape[1]):
            eb[j] = 1.0
            es[j] = 1.0
    else:
        for j in range(amp.shape[1]):
            eb[j] = _exp_small(-k[j] * d0)
            es[j] = _exp_small(-k[j] * dz)
    attach = has_att and submerged and k_max * abs(dz_att) <= (-_EXP_FLOOR if dz_att >= 0.0 else -0.5 * _EXP_FLOOR)
    for m in range(n_pts):
        if m == m_sw:  # crossing row: the depth factor of the submerged segment
            d_sw = p0z + m * sz
            for j in range(amp.shape[1]):
                eb[j] = _exp_small(-k[j] * d_sw)
                es[j] = _exp_small(-k[j] * sz)
        mr = m0 + dm * m
        if attach and att[mr] >= 0 and p0z + m * sz + dz_att >= 0.0:
            a = att[mr]
            out[a, 0], out[a, 1], out[a, 2], out[a, 3] = _line_point(amp_i, pre[0], pre[1], pre[2], cb, sb, eb,
                                                                     scr[6], scr[7], scr[8], False)
            out[a, 4] = 1.0
        r = rows[mr]
        out[r, 0], out[r, 1], out[r, 2], out[r, 3] = _line_point(amp_i, pre[0], pre[1], pre[2], cb, sb, eb, cs,
                                                                 ss, es, True)
        out[r, 4] = 1.0


@njit(cache=True, nogil=True)
def components_craft(amp, omega, kx, ky, phase, t, pts):
    """Allocating form of :func:`components_craft_into`: returns zeta (P,) [m] and vel (P, 3) [m/s]."""
    zeta = np.empty(pts.shape[0])
    vel = np.empty((pts.shape[0], 3))
    components_craft_into(amp, omega, kx, ky, phase, t, pts, zeta, vel)
    return zeta, vel


def _craft_batch(name: str, parallel: bool, doc: str):
    """The batched :func:`components_craft` kernel ``name``, its craft loop over ``range`` or ``prange``.

    One body, two compiled functions. Each is a distinct function object whose ``__qualname__`` is
    set to ``name`` before ``njit`` sees it, so numba names its cache files after ``name`` (not after
    this factory) and the two never share an index; their closure cell (``range`` / ``prange``) is
    part of numba's cache key as well.
    """
    loop = prange if parallel else range

    def kernel(amp, omega, kx, ky, phase, t, pts):
        n = pts.shape[0]
        zeta = np.empty((n, pts.shape[1]))
        vel = np.empty((n, pts.shape[1], 3))
        for i in loop(n):
            components_craft_into(amp[i], omega[i], kx[i], ky[i], phase[i], t[i], pts[i], zeta[i], vel[i])
        return zeta, vel

    kernel.__name__ = kernel.__qualname__ = name
    kernel.__doc__ = doc
    return njit(cache=True, parallel=True)(kernel) if parallel else njit(cache=True, nogil=True)(kernel)


components_craft_batch = _craft_batch(
    "components_craft_batch", False,
    """Batched :func:`components_craft` (serial): (n, N) components, t (n,), pts (n, P, 3).

    Returns:
        zeta (n, P) [m] and vel (n, P, 3) NED [m/s], as :func:`components_points`.
    """)
components_craft_batch_parallel = _craft_batch(
    "components_craft_batch_parallel", True,
    """:func:`components_craft_batch` with the craft loop spread over threads (numba ``prange``).""")


@njit(cache=True, nogil=True)
def sea_points_into(mode, amp, omega, kx, ky, phase, table, t0, dt, delay0, cdx, cdy, chi_cos, chi_sin, k_c, s0,
                    ramp_on, ramp_s, i, t, pts, offsets_b, zeta_out, vel_out):
    """:func:`~hydrofoil_env.sea.core_view.sea_at` for all P points of craft ``i`` in one call.

    Takes the :class:`SeaView` fields in order (``sea_points_into(*view, i, t, ...)``). Mode 0 uses
    the vectorised :func:`components_craft_into`; mode 1 (table) calls ``sea_at`` point by point.

    Args:
        i: Craft index.
        t: Time [s].
        pts: (P, 3) NED points [m].
        offsets_b: (P, 2) body-frame offsets (dx_b, dy_b) of the points from the CG [m] (mode 1).
        zeta_out: (P,) output elevation (up) [m].
        vel_out: (P, 3) output NED orbital velocity [m/s].
    """
    if mode == 0:
        components_craft_into(amp[i], omega[i], kx[i], ky[i], phase[i], t, pts, zeta_out, vel_out)
        f_r = ramp_factor(t, ramp_on, ramp_s)
        if f_r != 1.0:
            for p in range(pts.shape[0]):
                zeta_out[p] *= f_r
                for c in range(3):
                    vel_out[p, c] *= f_r
        return
    for p in range(pts.shape[0]):
        z, vn, ve, vd = sea_at(mode, amp, omega, kx, ky, phase, table, t0, dt, delay0, cdx, cdy, chi_cos,
                               chi_sin, k_c, s0, ramp_on, ramp_s, i, t, pts[p, 0], pts[p, 1], pts[p, 2],
                               offsets_b[p, 0], offsets_b[p, 1])
        zeta_out[p] = z
        vel_out[p, 0] = vn
        vel_out[p, 1] = ve
        vel_out[p, 2] = vd


@njit(cache=True, nogil=True)
def _track_kernel(amp, omega, kx, ky, phase, t, x, y, depth, cchi, schi):
    """Elevation at (x, y, 0) and u (along chi), w (up) at (x, y, depth) for each time."""
    n_t = t.shape[0]
    elev = np.empty(n_t)
    u = np.empty(n_t)
    w = np.empty(n_t)
    pts = np.zeros((2, 3))
    zeta = np.empty(2)
    vel = np.empty((2, 3))
    pts[1, 2] = depth
    for i in range(n_t):
        pts[0, 0] = x[i]
        pts[0, 1] = y[i]
        pts[1, 0] = x[i]
        pts[1, 1] = y[i]
        components_craft_into(amp, omega, kx, ky, phase, t[i], pts, zeta, vel)
        elev[i] = zeta[0]
        u[i] = vel[1, 0] * cchi + vel[1, 1] * schi
        w[i] = -vel[1, 2]
    return elev, u, w
