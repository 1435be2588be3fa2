"""The 6-DOF derivative of one craft (numba): forces from strips, struts, hull, thrust, air, gravity.

Rigid body about the CG (Fossen 2021 eq. 3.56 with the origin at the CG):
``(M_RB + M_A) nu_dot = tau - C_RB(nu) nu``, ``C_RB(nu) nu = [m w x v; w x (I w)]``. The added
mass M_A comes from the foil strips (heave) and struts (sway) with all couplings; its Coriolis /
Munk terms are left out because the quasi-steady strip lift already contains the steady
circulation forces (estimate, documented). Kinematics ``eta_dot = J(eta) nu`` with
R = Rz(psi) Ry(theta) Rx(phi); near theta = +-90 deg cos(theta) is floored at 1e-6 so the Euler
rates stay finite (:mod:`hydrofoil_env.frames`).

Every strip quarter-chord point, strut and immersed hull station gets its own sea sample
(:func:`hydrofoil_env.sea.core_view.sea_at`, with the body offsets from the CG), the local
submergence under the instantaneous surface ``h = z_NED + zeta`` and the velocity through the
water ``v + w x r - R^T v_orbital``. Hull stations are only sampled when they could touch the
water (``z_keel_NED + zeta_bound > 0``). With ``held`` (the core's ``sea_sampling="step"``) the sea
of each point is taken from a once-per-step sample (:func:`sample_points`) instead; the point
positions, depths and velocities are still this state's.

Unsteady lift (``HydroParams.unsteady_lift``): quasi-steady by default; the first-order lag of
each strip's C_L (``lift_lag_chords``, state I_LIFT + k); or the 2-state Sears filter of each
strip's effective angle (states I_LIFT + k and I_LIFT + NS + k, :mod:`hydrofoil_env.craft.unsteady`),
with the strip coefficients evaluated at the filtered angle; or (``"theodorsen_sears"``) that filter on
the orbital gust's part of the angle and R. T. Jones' Theodorsen filter on the rest (I_LIFT + 2 NS + k,
I_LIFT + 3 NS + k). With ``HydroParams.wave_inertia`` each strip adds its added mass times the rate of
its body-z orbital velocity along its path (sampled by forward difference, no state). The rear strips'
downwash is taken from the front strips' current (lagged or filtered) lift, or with ``HydroParams.downwash_delay``
from that lift l/U earlier through a (4, 4) Pade delay line (4 states after the lift states,
:data:`~hydrofoil_env.craft.unsteady.DELAY_A`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..frames import euler_rates_inline, euler_trig_inline, rzyx_terms_inline
from .actuators import servo_rate
from .foils import froude_ratio, smoothstep, strip_coefficients_at, strip_force
from .hull import station_force
from .layout import (
    A_STRIP_VENT,
    D_KEEL_CLEAR,
    D_SENS,
    D_STRIP_H,
    D_STRUT_HWET,
    D_STRUT_Y,
    D_TAU_FOIL,
    D_TAU_HULL,
    D_TAU_OTHER,
    D_TAU_STRUT,
    D_THRUST,
    I_DELTA,
    I_LIFT,
    IP,
    IPHI,
    IPSI,
    IQ,
    IR,
    ITHETA,
    IU,
    IV,
    IW,
    IX,
    IY,
    IZ,
    W_H,
    W_KEEL,
    W_STRUT_BETA,
    W_STRUT_HWET,
)
from .model import (
    H_DX,
    H_HALFB,
    H_TANB,
    H_X,
    H_Z,
    P_AIR_AF,
    P_AIR_AS,
    P_AIR_CDF,
    P_AIR_CDS,
    P_AIR_Z,
    P_CLMAX,
    P_DOWNWASH,
    P_DW_DELAY,
    P_DW_LENGTH,
    P_EMERGE,
    P_FLAPDRAG,
    P_FROUDE,
    P_G,
    P_HULL_CF,
    P_HULL_DAMP,
    P_IXX,
    P_IXZ,
    P_IYY,
    P_IZZ,
    P_LAG,
    P_MASS,
    P_PROX,
    P_RHO,
    P_RHO_AIR,
    P_SEARS,
    P_T_DESIGN,
    P_T_SLOPE,
    P_T_Z,
    P_U_DESIGN,
    P_VENT_LIFT,
    P_VNOZZLE,
    P_WAVE_INERTIA,
    P_WAVEDRAG,
    S_A,
    S_ACT,
    S_BSPAN,
    S_CD0,
    S_CHORD,
    S_FRONT,
    S_HB16,
    S_IA,
    S_ICHORD,
    S_INC,
    S_INDK,
    S_MA,
    S_PAIR,
    S_REAR,
    S_TAU,
    S_WIDTH,
    S_X,
    S_Y,
    S_Z,
    SENS_AFT,
    SENS_BOW,
    SENS_FWD,
    SENS_STEER,
    T_ASPF,
    T_CD0,
    T_CHORD,
    T_CPF,
    T_PAIR,
    T_STEER,
    T_THICK,
    T_VFAC,
    T_X,
    T_Y,
    T_ZROOT,
    T_ZTIP,
)
from .propulsion import thrust
from .sampling import (  # noqa: F401 - re-exported
    _FAST_ROW_MIN,
    CTX_HALF_DT,
    CTX_R,
    CTX_R00,
    CTX_R01,
    CTX_R02,
    CTX_R10,
    CTX_R11,
    CTX_R12,
    CTX_R20,
    CTX_R21,
    CTX_R22,
    CTX_T,
    CTX_U,
    CTX_X,
    CTX_Y,
    CTX_Z,
    LINE_MIN_POINTS,
    LINE_TOL,
    LN_BUF,
    LN_NOW,
    N_CTX,
    N_SB,
    SB_AD,
    SB_AE,
    SB_AN,
    SB_FLAG,
    SB_VD,
    SB_VE,
    SB_VN,
    SB_ZETA,
    LineSet,
    fill_line,
    held_point,
    hold_context,
    hull_out_of_reach,
    hull_row_velocities,
    line_scratch,
    ned_offset,
    point_lines,
    sample_points,
    sea_point,
    sea_sample,
    sea_sample_compiled,
)
from .sensors import accel_reading
from .struts import strut_force
from .unsteady import (
    SEARS_A1,
    SEARS_A2,
    SEARS_B1,
    SEARS_B2,
    THEO_A1,
    THEO_A2,
    THEO_B1,
    THEO_B2,
    delayed_downwash,
)

__all__ = ["LineSet", "derivative", "derivative_kernel", "hold_context", "held_point", "hull_row_velocities",
           "line_scratch", "point_lines", "sample_points", "sea_point", "sea_sample"]

def _derivative(model, sea, i, t, x, u, aux, zeta_bound, xdot, work, diag, full, held, hold, ctx, lines, ln,
                use_lines):
    """State derivative of craft ``i`` (writes ``xdot``, ``work`` and, if ``full``, ``diag``).

    Args:
        model: :class:`~hydrofoil_env.craft.model.CraftModel`.
        sea: :class:`~hydrofoil_env.sea.core_view.SeaView` for the batch.
        i: Craft index in the sea view.
        t: Time [s].
        x: (NX,) state (layout in :mod:`hydrofoil_env.craft.layout`).
        u: (5,) command: four actuator commands [rad], throttle [-].
        aux: (NA,) discrete flags (ventilation state is read here, never written).
        zeta_bound: Upper bound of the surface elevation of this craft's sea [m].
        xdot: (NX,) output derivative.
        work: (n_work(NS),) output scratch (``W_*`` in the layout): strip submergence, strip alpha_eff, strut beta_eff,
            strut wetted depth, maximum keel immersion.
        diag: (ND,) output diagnostics (only written if ``full``).
        full: Also evaluate the diagnostics, sensors and every hull station.
        held: Use the once-per-step sea of ``hold`` (see :func:`sample_points`) instead of sampling
            the sea at (t, this state's points); the bow sensor (``full`` only) is always sampled.
        hold: (NS + 3 + NH, N_SB) held sea per strip, strut, hull station (only used if ``held``).
        ctx: (N_CTX,) step-start context of :func:`held_point` (only used if ``held``).
        lines: :class:`LineSet` of the model (see :func:`point_lines`).
        ln: :func:`line_scratch` of this craft.
        use_lines: Sample the sea of the strip rows and the hull row by phasor recurrence along
            each row (:func:`~hydrofoil_env.sea.spectral.components_line_row`, equal to point-by-point
            sampling to ~1e-12; the whole hull row as soon as one station could touch the water,
            which with a spectral sea's amplitude-sum bound is nearly always); only for component
            seas with N >= 8.
    """
    strip = model.strip
    strut = model.strut
    hull = model.hull
    sc = model.scal
    ns = strip.shape[0]
    g = sc[P_G]
    rho = sc[P_RHO]
    clmax = sc[P_CLMAX]
    use_froude = sc[P_FROUDE] > 0.5
    wave_drag = sc[P_WAVEDRAG] > 0.5
    flap_drag = sc[P_FLAPDRAG]
    vent_lift = sc[P_VENT_LIFT]
    prox = sc[P_PROX]
    emerge = sc[P_EMERGE]
    lag = sc[P_LAG]
    sears = sc[P_SEARS] > 0.5  # a Sears filter (alone: on the whole angle; with theo: on the gust part)
    theo = sc[P_SEARS] > 1.5  # the Theodorsen filter on the motion part
    delay = sc[P_DW_DELAY] > 0.5
    inertia = sc[P_WAVE_INERTIA] > 0.5
    idl = I_LIFT + (4 * ns if theo else (2 * ns if sears else ns))  # first downwash-delay state
    dw = sc[P_DOWNWASH]
    px, py, pz = x[IX], x[IY], x[IZ]
    phi, th, psi = x[IPHI], x[ITHETA], x[IPSI]
    uu, vv, ww, p, q, rr = x[IU], x[IV], x[IW], x[IP], x[IQ], x[IR]
    cf, sf, ct, st, cp, sp = euler_trig_inline(phi, th, psi)
    R00, R01, R02, R10, R11, R12, R20, R21, R22 = rzyx_terms_inline(cf, sf, ct, st, cp, sp)
    # the current state's point context (sampling now, and the hull stations' reach), then the sea
    cn = ln[LN_NOW]
    (cn[CTX_R00], cn[CTX_R01], cn[CTX_R02], cn[CTX_R10], cn[CTX_R11], cn[CTX_R12], cn[CTX_R20], cn[CTX_R21],
     cn[CTX_R22]) = R00, R01, R02, R10, R11, R12, R20, R21, R22
    cn[CTX_X], cn[CTX_Y], cn[CTX_Z] = px, py, pz
    for a in range(CTX_U, CTX_R + 1):  # (the velocities move the points only for the wave inertia's rates)
        cn[a] = x[IU + a - CTX_U] if inertia else 0.0
    cn[CTX_T] = t
    cn[CTX_HALF_DT] = 0.0
    if held:
        sea_buf = hold
    else:
        sea_buf = ln[LN_BUF]
        for a in range(sea_buf.shape[0]):
            sea_buf[a, SB_FLAG] = 0.0
    need = True
    if held and hold[0, SB_FLAG] != 0.0:  # strips and struts sampled this step: is a reachable hull station missing?
        need = False
        nt = strut.shape[0]
        for j in range(hull.shape[0]):
            if hold[ns + nt + j, SB_FLAG] == 0.0 and not hull_out_of_reach(pz + R20 * hull[j, H_X] + R22 * hull[j, H_Z],
                                                                     zeta_bound, full):
                need = True
                break
    if need:  # (a call binds ~25 arrays, each reference-counted: skip it when there is nothing to sample)
        sample_points(sea, i, strip, strut, hull, zeta_bound, full, held, hold, ctx, lines, ln, use_lines, inertia)

    X = 0.0
    Y = 0.0
    Z = 0.0
    K = 0.0
    M = 0.0
    N = 0.0
    fsum = 0.0
    fw = 0.0
    k_first = 0.0
    n_first = 0.0
    y_first = 0.0
    iprox = 1.0 / prox if prox > 0.0 else 0.0
    iemerge = 1.0 / emerge
    fr_chord = -1.0
    fr = 1.0
    u2 = uu * uu
    eps = 0.0
    eps_done = False
    for k in range(ns):
        if strip[k, S_REAR] > 0.5 and not eps_done:
            eps = dw * fsum / fw if fw > 0.0 else 0.0
            eps_done = True
            if delay:
                eps = delayed_downwash(x, xdot, idl, eps, uu, sc[P_DW_LENGTH])
        rx = strip[k, S_X]
        ry = strip[k, S_Y]
        rz = strip[k, S_Z]
        nz = pz + R20 * rx + R21 * ry + R22 * rz
        zeta, vn, ve, vd = sea_buf[k, SB_ZETA], sea_buf[k, SB_VN], sea_buf[k, SB_VE], sea_buf[k, SB_VD]
        h = nz + zeta
        bx = R00 * vn + R10 * ve + R20 * vd  # body-frame orbital velocity x, z
        bz = R02 * vn + R12 * ve + R22 * vd
        vx = uu + q * rz - rr * ry - bx
        vz = ww + p * ry - q * rx - bz
        chord = strip[k, S_CHORD]
        act = int(strip[k, S_ACT])
        delta = x[I_DELTA + act]
        vent = aux[A_STRIP_VENT + k] > 0.5
        if chord != fr_chord:
            fr_chord = chord
            fr = froude_ratio(math.sqrt(u2 / (g * chord))) if use_froude else 1.0
        if sears:  # 2-state Sears filter of the effective angle, then the nonlinear strip model at it
            fa = math.atan2(vz, abs(vx))
            aq = fa + strip[k, S_INC] + strip[k, S_TAU] * delta - (eps if strip[k, S_REAR] > 0.5 else 0.0)
            vmag = math.sqrt(vx * vx + vz * vz)
            rs = 2.0 * (vmag if vmag > 1.0 else 1.0) * strip[k, S_ICHORD]  # ds/dt [1/s]
            z1 = x[I_LIFT + k]
            z2 = x[I_LIFT + ns + k]
            if theo:  # Sears on the orbital gust's part of the angle, Theodorsen on the rest
                am = aq - fa + math.atan2(ww + p * ry - q * rx, abs(uu + q * rz - rr * ry))
                ag = aq - am
                z3 = x[I_LIFT + 2 * ns + k]
                z4 = x[I_LIFT + 3 * ns + k]
                xdot[I_LIFT + 2 * ns + k] = rs * THEO_B1 * (am - z3)
                xdot[I_LIFT + 3 * ns + k] = rs * THEO_B2 * (am - z4)
                af = am + THEO_A1 * (z3 - am) + THEO_A2 * (z4 - am)
            else:
                ag = aq
                af = 0.0
            xdot[I_LIFT + k] = rs * SEARS_B1 * (ag - z1)
            xdot[I_LIFT + ns + k] = rs * SEARS_B2 * (ag - z2)
            ain = (af + ag if theo else ag) + SEARS_A1 * (z1 - ag) + SEARS_A2 * (z2 - ag)
        else:  # the quasi-steady angle
            ain = (math.atan2(vz, abs(vx)) + strip[k, S_INC] + strip[k, S_TAU] * delta
                   - (eps if strip[k, S_REAR] > 0.5 else 0.0))
        # one call site of the inlined strip model, so its body is compiled once
        clt, cd, ae = strip_coefficients_at(ain, h, vx, vz, delta, vent, chord, strip[k, S_A], strip[k, S_CD0],
                                            strip[k, S_INDK], strip[k, S_BSPAN], clmax, fr, wave_drag, flap_drag,
                                            vent_lift, prox, emerge, g, strip[k, S_ICHORD], strip[k, S_HB16], iprox,
                                            iemerge)
        if sears:
            cl = clt
        elif lag > 0.0:
            cl = x[I_LIFT + k]
            vmag = math.sqrt(vx * vx + vz * vz)
            tl = lag * chord / (vmag if vmag > 1.0 else 1.0)
            xdot[I_LIFT + k] = (clt - cl) / tl
        else:
            cl = clt
            xdot[I_LIFT + k] = 0.0
        if strip[k, S_FRONT] > 0.5:
            fsum += strip[k, S_WIDTH] * cl * strip[k, S_IA]
            fw += strip[k, S_WIDTH]
        fx, fz = strip_force(0.5 * rho * chord * strip[k, S_WIDTH], vx, vz, cl, cd)
        if inertia and h > 0.0:  # added mass x the rate of the body-z orbital velocity along the strip's path
            by = R01 * vn + R11 * ve + R21 * vd
            an, ae_, ad = sea_buf[k, SB_AN], sea_buf[k, SB_AE], sea_buf[k, SB_AD]
            wdot = R02 * an + R12 * ae_ + R22 * ad - (p * by - q * bx)
            fz += smoothstep(h * strip[k, S_ICHORD] * iemerge) * strip[k, S_MA] * wdot
        X += fx
        Z += fz
        M += rz * fx - rx * fz
        pair = strip[k, S_PAIR]
        if pair == 1.0:
            k_first = ry * fz
            n_first = -ry * fx
        elif pair == 2.0:
            K += k_first + ry * fz
            N += n_first - ry * fx
        else:
            K += ry * fz
            N -= ry * fx
        work[W_H + k] = h
        work[ns + k] = ae
        if full:
            diag[D_STRIP_H + k] = h
            diag[D_STRIP_H + ns + k] = cl
    if delay and not eps_done:  # no rear strip: the delay line is inert
        for j in range(4):
            xdot[idl + j] = 0.0
    if full:
        diag[D_TAU_FOIL + 0] = X
        diag[D_TAU_FOIL + 1] = Y
        diag[D_TAU_FOIL + 2] = Z
        diag[D_TAU_FOIL + 3] = K
        diag[D_TAU_FOIL + 4] = M
        diag[D_TAU_FOIL + 5] = N

    # struts
    X1, Y1, Z1, K1, M1, N1 = X, Y, Z, K, M, N
    for s in range(strut.shape[0]):
        rx = strut[s, T_X]
        ry = strut[s, T_Y]
        b = ns + s
        zeta, vn, ve, vd = sea_buf[b, SB_ZETA], sea_buf[b, SB_VN], sea_buf[b, SB_VE], sea_buf[b, SB_VD]
        ztip = strut[s, T_ZTIP]
        length = ztip - strut[s, T_ZROOT]
        hw = pz + R20 * rx + R21 * ry + R22 * ztip + zeta
        if hw < 0.0:
            hw = 0.0
        elif hw > length:
            hw = length
        zcp = ztip - (1.0 - strut[s, T_CPF]) * hw
        vx = uu + q * zcp - rr * ry - (R00 * vn + R10 * ve + R20 * vd)
        vy = vv + rr * rx - p * zcp - (R01 * vn + R11 * ve + R21 * vd)
        vent = aux[s] > 0.5
        fx, fy, be = strut_force(hw, vx, vy, x[I_DELTA + 3], strut[s, T_STEER], vent, strut[s, T_CHORD],
                                 strut[s, T_THICK], strut[s, T_ASPF], strut[s, T_VFAC], strut[s, T_CD0], rho, clmax)
        X += fx
        M += zcp * fx
        pair = strut[s, T_PAIR]
        if pair == 1.0:
            y_first = fy
            k_first = -zcp * fy
            n_first = rx * fy - ry * fx
        elif pair == 2.0:
            Y += y_first + fy
            K += k_first - zcp * fy
            N += n_first + rx * fy - ry * fx
        else:
            Y += fy
            K -= zcp * fy
            N += rx * fy - ry * fx
        work[2 * ns + W_STRUT_BETA + s] = be
        work[2 * ns + W_STRUT_HWET + s] = hw
        if full:
            diag[D_STRUT_HWET + s] = hw
            diag[D_STRUT_Y + s] = fy
    if full:
        diag[D_TAU_STRUT + 0] = X - X1
        diag[D_TAU_STRUT + 1] = Y - Y1
        diag[D_TAU_STRUT + 2] = Z - Z1
        diag[D_TAU_STRUT + 3] = K - K1
        diag[D_TAU_STRUT + 4] = M - M1
        diag[D_TAU_STRUT + 5] = N - N1

    # hull stations
    X1, Y1, Z1, K1, M1, N1 = X, Y, Z, K, M, N
    dmax = -1e300
    cfh = sc[P_HULL_CF]
    damp = sc[P_HULL_DAMP]
    for j in range(hull.shape[0]):
        rx = hull[j, H_X]
        rz = hull[j, H_Z]
        nz = pz + R20 * rx + R22 * rz
        if hull_out_of_reach(nz, zeta_bound, full):
            if nz + zeta_bound > dmax:
                dmax = nz + zeta_bound
            continue
        b = ns + 3 + j
        d = nz + sea_buf[b, SB_ZETA]
        if d > dmax:
            dmax = d
        if d > 0.0:
            if sea_buf[b, SB_FLAG] == 2.0:  # the row was sampled for the elevation only
                hull_row_velocities(sea, i, lines.line_of[b], lines, ln, ctx if held else ln[LN_NOW], sea_buf)
            vn, ve, vd = sea_buf[b, SB_VN], sea_buf[b, SB_VE], sea_buf[b, SB_VD]
            vx = uu + q * rz - (R00 * vn + R10 * ve + R20 * vd)
            vy = vv + rr * rx - p * rz - (R01 * vn + R11 * ve + R21 * vd)
            vz = ww - q * rx - (R02 * vn + R12 * ve + R22 * vd)
            fhs, fx, fy, fz = station_force(d, vx, vy, vz, hull[j, H_DX], hull[j, H_HALFB], hull[j, H_TANB],
                                            rho, g, cfh, damp)
            # hydrostatic force is earth-up: body components R^T (0, 0, -fhs)
            fx -= R20 * fhs
            fy -= R21 * fhs
            fz -= R22 * fhs
            X += fx
            Y += fy
            Z += fz
            K += -rz * fy
            M += rz * fx - rx * fz
            N += rx * fy
    work[2 * ns + W_KEEL] = dmax
    if full:
        diag[D_TAU_HULL + 0] = X - X1
        diag[D_TAU_HULL + 1] = Y - Y1
        diag[D_TAU_HULL + 2] = Z - Z1
        diag[D_TAU_HULL + 3] = K - K1
        diag[D_TAU_HULL + 4] = M - M1
        diag[D_TAU_HULL + 5] = N - N1
        diag[D_KEEL_CLEAR] = -dmax

    # thrust and air drag
    tr = thrust(u[4], uu, sc[P_T_DESIGN], sc[P_U_DESIGN], sc[P_T_SLOPE], sc[P_VNOZZLE] > 0.5)
    fxa = -0.5 * sc[P_RHO_AIR] * sc[P_AIR_CDF] * sc[P_AIR_AF] * abs(uu) * uu
    fya = -0.5 * sc[P_RHO_AIR] * sc[P_AIR_CDS] * sc[P_AIR_AS] * abs(vv) * vv
    za = sc[P_AIR_Z]
    X += tr + fxa
    Y += fya
    K -= za * fya
    M += sc[P_T_Z] * tr + za * fxa
    if full:
        diag[D_TAU_OTHER + 0] = tr + fxa
        diag[D_TAU_OTHER + 1] = fya
        diag[D_TAU_OTHER + 2] = 0.0
        diag[D_TAU_OTHER + 3] = -za * fya
        diag[D_TAU_OTHER + 4] = sc[P_T_Z] * tr + za * fxa
        diag[D_TAU_OTHER + 5] = 0.0
        diag[D_THRUST] = tr

    # gravity (about the CG: no moment)
    mass = sc[P_MASS]
    mg = mass * g
    X += -mg * st
    Y += mg * ct * sf
    Z += mg * ct * cf

    # rigid-body Coriolis about the CG
    ixx, iyy, izz, ixz = sc[P_IXX], sc[P_IYY], sc[P_IZZ], sc[P_IXZ]
    hx = ixx * p - ixz * rr
    hy = iyy * q
    hz = -ixz * p + izz * rr
    f0 = X - mass * (q * ww - rr * vv)
    f1 = Y - mass * (rr * uu - p * ww)
    f2 = Z - mass * (p * vv - q * uu)
    f3 = K - (q * hz - rr * hy)
    f4 = M - (rr * hx - p * hz)
    f5 = N - (p * hy - q * hx)
    mi = model.minv
    for a in range(6):
        xdot[6 + a] = (mi[a, 0] * f0 + mi[a, 1] * f1 + mi[a, 2] * f2
                       + mi[a, 3] * f3 + mi[a, 4] * f4 + mi[a, 5] * f5)

    # kinematics
    xdot[0] = R00 * uu + R01 * vv + R02 * ww
    xdot[1] = R10 * uu + R11 * vv + R12 * ww
    xdot[2] = R20 * uu + R21 * vv + R22 * ww
    xdot[3], xdot[4], xdot[5] = euler_rates_inline(p, q, rr, cf, sf, ct, st)

    # servos
    sv = model.servo
    for a in range(4):
        xdot[I_DELTA + a] = servo_rate(u[a], x[I_DELTA + a], sv[a, 0], sv[a, 1], sv[a, 2])

    if full:
        se = model.sens
        gbz = g * ct * cf
        dvx, dvy, dvz = xdot[6], xdot[7], xdot[8]
        dp, dq, dr = xdot[9], xdot[10], xdot[11]
        diag[D_SENS + 0] = phi
        diag[D_SENS + 1] = th
        diag[D_SENS + 2] = p
        diag[D_SENS + 3] = q
        diag[D_SENS + 4] = rr
        diag[D_SENS + 5] = gbz - dvz - p * vv + q * uu - g
        diag[D_SENS + 6] = accel_reading(se[SENS_STEER], dvx, dvy, dvz, dp, dq, dr, uu, vv, ww, p, q, rr, gbz, g)
        diag[D_SENS + 7] = accel_reading(se[SENS_FWD], dvx, dvy, dvz, dp, dq, dr, uu, vv, ww, p, q, rr, gbz, g)
        diag[D_SENS + 8] = accel_reading(se[SENS_AFT], dvx, dvy, dvz, dp, dq, dr, uu, vv, ww, p, q, rr, gbz, g)
        bx, by, bz = se[SENS_BOW, 0], se[SENS_BOW, 1], se[SENS_BOW, 2]
        nx = px + R00 * bx + R01 * by + R02 * bz
        ny = py + R10 * bx + R11 * by + R12 * bz
        nz = pz + R20 * bx + R21 * by + R22 * bz
        zeta, vn, ve, vd = sea_sample_compiled(sea, i, t, nx, ny, nz, bx, by)
        diag[D_SENS + 9] = -(nz + zeta)
        diag[D_SENS + 10] = uu


derivative_kernel = njit(cache=True, nogil=True)(_derivative)
"""Compiled :func:`_derivative`, called (not inlined) by the core's RK4 loop and :func:`derivative`: about 5 s
less cold compile (40.4 / 39.9 -> 35.7 / 35.1 s to the env's first step), no measured cost in a wave sea, 8 % in
calm water (README, "Unsteady foil terms"); bit-identical results."""


@njit(cache=True, nogil=True)
def derivative(model, sea, i, t, x, u, aux, zeta_bound, xdot, work, diag, full):
    """Compiled :func:`_derivative` with the sea sampled at (t, x), point by point (reference path).

    The core (:func:`~hydrofoil_env.sim.core.advance`, ``evaluate``) samples the strip and hull
    rows by phasor recurrence instead; the two agree to ~1e-12 (a test pins this).
    """
    n_pts = model.strip.shape[0] + 3 + model.hull.shape[0]
    e = np.zeros((1, 1), dtype=np.int64)
    lines = LineSet(np.full(n_pts, -1, dtype=np.int64), e, np.zeros((1, 6)), e.copy(), np.zeros(3))
    derivative_kernel(model, sea, i, t, x, u, aux, zeta_bound, xdot, work, diag, full, False,
                      np.zeros((n_pts, N_SB)), np.zeros(N_CTX), lines, line_scratch(sea, i, n_pts), False)

