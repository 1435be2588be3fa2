"""Flat float64 arrays of a craft for the numba core: ``build_model(params) -> CraftModel``.

The model is a :class:`CraftModel` NamedTuple of C-contiguous float64 arrays (strips, struts,
hull stations, scalars, mass matrix and its inverse, sensor stations). Column indices are module
constants (``S_*``, ``T_*``, ``H_*``, ``P_*``). Strips are ordered front foil first (the rear foil's
downwash is computed from the front strips in the same pass), and mirror-image strips (and struts)
are adjacent, flagged in ``S_PAIR`` / ``T_PAIR`` (1 = first of a pair, 2 = its mirror, 0 =
unpaired): the core sums the antisymmetric loads (Y, K, N) pair by pair, so symmetric flight stays
exactly symmetric (the open-loop roll-sway mode is unstable and would otherwise grow round-off).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..constants import NU_SEAWATER, RHO_AIR, RHO_SEAWATER, G
from .params import CraftParams

__all__ = ["CraftModel", "build_model", "foil_terms", "helmbold", "profile_cd0"]

# strip columns
S_X, S_Y, S_Z, S_CHORD, S_WIDTH, S_FOIL, S_ACT, S_A, S_INC, S_TAU = range(10)
S_CD0, S_INDK, S_BSPAN, S_REAR, S_FRONT, S_MA, S_PAIR, S_ICHORD, S_HB16, S_IA = range(10, 20)
N_S_COLS = 20
# strut columns
(T_X, T_Y, T_ZROOT, T_ZTIP, T_CHORD, T_THICK, T_ASPF, T_CPF, T_VBETA, T_REWET, T_VFAC, T_STEER,
 T_CD0, T_ZSAMPLE, T_PAIR) = range(15)
N_T_COLS = 15
# hull-station columns
H_X, H_Z, H_DX, H_HALFB, H_TANB = range(5)
N_H_COLS = 5
# scalars
(P_MASS, P_G, P_RHO, P_RHO_AIR, P_CLMAX, P_DOWNWASH, P_FROUDE, P_WAVEDRAG, P_FLAPDRAG, P_VENT_IN,
 P_REWET_H, P_REWET_A, P_VENT_LIFT, P_PROX, P_EMERGE, P_LAG, P_T_DESIGN, P_U_DESIGN, P_T_SLOPE,
 P_T_X, P_T_Z, P_VNOZZLE, P_AIR_AF, P_AIR_AS, P_AIR_CDF, P_AIR_CDS, P_AIR_Z, P_HULL_CF, P_HULL_DAMP,
 P_IXX, P_IYY, P_IZZ, P_IXZ, P_DESIGN_U, P_DESIGN_H, P_SENSOR_LAG, P_SEARS, P_DW_DELAY, P_DW_LENGTH,
 P_WAVE_INERTIA) = range(40)
N_P = 40
# servo columns
V_TAU, V_RATE, V_LIM = range(3)
# sensor stations (rows of ``sens``)
SENS_BOW, SENS_STEER, SENS_FWD, SENS_AFT = range(4)


class CraftModel(NamedTuple):
    """Arrays of one craft design for the numba core (shared by all n craft of a batch).

    Attributes:
        strip: (NS, 20) foil strips: quarter-chord position [m], chord, width [m], foil index,
            actuator index, lift slope [1/rad], incidence [rad], flap effectiveness, C_D0,
            1/(pi e A), effective span [m], rear-foil flag, front-foil flag, 2-D added mass [kg],
            mirror-pair flag, and the reciprocals 1/chord, 16/span, 1/lift slope.
        strut: (3, 14) struts (see ``T_*``).
        hull: (NH, 5) keel stations: x, keel z, length dx [m], half-beam [m], tan(deadrise).
        scal: (40,) scalars (see ``P_*``; ``P_SEARS`` = 1 selects the Sears lift filter, 2 NS lift states,
            2 the Sears gust and Theodorsen motion filters, 4 NS lift states; ``P_DW_DELAY`` = 1 the
            downwash transport delay over ``P_DW_LENGTH`` [m], 4 more states; ``P_WAVE_INERTIA`` = 1 the
            wave inertia force, no state).
        servo: (4, 3) servo time constant [s], rate limit [rad/s], position limit [rad].
        sens: (4, 3) sensor stations: bow height sensor, steering station, forward, aft [m].
        mass_matrix: (6, 6) rigid-body + added mass about the CG [kg, kg m, kg m^2].
        minv: (6, 6) its inverse.
        foil_of_strip: (NS,) foil index of each strip (float copy of a column, for Python use).
        sensor_noise: (11,) noise rms of each sensor channel (``SENSOR_NAMES`` order) [SI].
    """

    strip: np.ndarray
    strut: np.ndarray
    hull: np.ndarray
    scal: np.ndarray
    servo: np.ndarray
    sens: np.ndarray
    mass_matrix: np.ndarray
    minv: np.ndarray
    foil_of_strip: np.ndarray
    sensor_noise: np.ndarray


def helmbold(aspect_ratio: float) -> float:
    """Helmbold lift slope 2 pi A / (2 + sqrt(A^2 + 4)) [1/rad] (physics.md 2.1)."""
    return 2.0 * math.pi * aspect_ratio / (2.0 + math.sqrt(aspect_ratio**2 + 4.0))


def profile_cd0(speed: float, chord: float, thickness_ratio: float) -> float:
    """ITTC-57 friction line with Hoerner form factor, 2 C_f (1 + 2 t/c + 60 (t/c)^4) (physics.md 2.4)."""
    re = max(speed * chord / NU_SEAWATER, 1e5)
    cf = 0.075 / (math.log10(re) - 2.0) ** 2
    return 2.0 * cf * (1.0 + 2.0 * thickness_ratio + 60.0 * thickness_ratio**4)


def _pair_rows(rows: np.ndarray, cy: int, cpair: int, ignore: tuple[int, ...] = ()) -> np.ndarray:
    """Reorder rows so each one is followed by its mirror image (y -> -y, exact), keeping the order otherwise."""
    skip = [cy, cpair, *ignore]
    out = []
    used = np.zeros(len(rows), dtype=bool)
    for a in range(len(rows)):
        if used[a]:
            continue
        used[a] = True
        ra = rows[a].copy()
        mirror = -1
        if ra[cy] != 0.0:
            for b in range(len(rows)):
                rb = rows[b]
                if (not used[b] and abs(rb[cy] + ra[cy]) < 1e-9
                        and np.array_equal(np.delete(rb, skip), np.delete(ra, skip))):
                    mirror = b
                    break
        if mirror < 0:
            ra[cpair] = 0.0
            out.append(ra)
        else:
            used[mirror] = True
            rb = rows[mirror].copy()
            rb[cy] = -ra[cy]
            ra[cpair] = 1.0
            rb[cpair] = 2.0
            out.extend([ra, rb])
    return np.ascontiguousarray(out, dtype=float)


def _gvec(n: np.ndarray, r: np.ndarray) -> np.ndarray:
    return np.concatenate([n, np.cross(r, n)])


def build_model(params: CraftParams) -> CraftModel:
    """Precompute the flat arrays of ``params`` for the numba core.

    Args:
        params: The craft.

    Returns:
        The model (arrays are fresh copies; the params are not referenced afterwards).

    Raises:
        ValueError: if the craft does not have three foils (split port, split starboard, single)
            and three struts.
    """
    if not isinstance(params, CraftParams):
        raise ValueError(f"params must be a CraftParams, got {type(params).__name__}")
    if len(params.foils) != 3 or sorted(f.actuator for f in params.foils) != [0, 1, 2]:
        raise ValueError("CraftParams.foils must be three foils driven by actuators 0, 1 and 2")
    if len(params.struts) != 3:
        raise ValueError("CraftParams.struts must hold three struts")
    rho = RHO_SEAWATER
    u_d = params.design_speed
    hy = params.hydro
    # front foil(s) first: strips of the foils with the largest x
    order = sorted(range(3), key=lambda k: -params.foils[k].x)
    x_front = max(f.x for f in params.foils)
    rows = []
    for k in order:
        f = params.foils[k]
        a = f.lift_slope
        ar = f.aspect_ratio
        bspan = f.span if f.effective_span is None else f.effective_span
        cd0 = profile_cd0(u_d, f.chord, f.thickness_ratio)
        w = f.span / f.n_strips
        front = 1.0 if abs(f.x - x_front) < 1e-9 else 0.0
        for j in range(f.n_strips):
            y = f.y - 0.5 * f.span + (j + 0.5) * w
            ma = rho * math.pi * f.chord**2 / 4.0 * w
            rows.append([f.x, y, f.z, f.chord, w, k, f.actuator, a, f.incidence, f.flap_effectiveness, cd0,
                         1.0 / (math.pi * f.oswald * ar), bspan, 1.0 - front, front, ma, 0.0,
                         1.0 / f.chord, 16.0 / bspan, 1.0 / a])
    strip = _pair_rows(np.asarray(rows, dtype=float), S_Y, S_PAIR, (S_FOIL, S_ACT))

    trows = []
    for s in params.struts:
        depth = min(params.design_depth, s.z_tip - s.z_root)
        zs = s.z_tip - s.cp_fraction * depth
        steer = 0.0
        if s.steerable:
            # rudder + = positive (bow-to-starboard) yaw moment, whichever end the strut is at
            steer = 1.0 if s.x < 0.0 else -1.0
        trows.append([s.x, s.y, s.z_root, s.z_tip, s.chord, s.thickness_ratio, s.aspect_factor, s.cp_fraction,
                      s.vent_sideslip, s.rewet_ratio, s.vent_factor, steer,
                      profile_cd0(u_d, s.chord, s.thickness_ratio), zs, 0.0])
    strut = _pair_rows(np.asarray(trows, dtype=float), T_Y, T_PAIR)

    h = params.hull
    nh = h.n_stations
    dx = h.length / nh
    hrows = []
    for j in range(nh):
        x = h.x_bow - (j + 0.5) * dx
        frac_from_bow = (h.x_bow - x) / h.length  # 0 at bow, 1 at stern
        taper = min(1.0, math.sqrt(max(frac_from_bow, 0.0) / 0.3))
        halfb = 0.5 * h.beam * max(taper, 0.15)
        deadrise = h.deadrise_fwd + (h.deadrise_aft - h.deadrise_fwd) * frac_from_bow
        hrows.append([x, h.keel_z, dx, halfb, math.tan(deadrise)])
    hull = np.ascontiguousarray(hrows, dtype=float)

    m = params.mass
    mrb = np.zeros((6, 6))
    mrb[0, 0] = mrb[1, 1] = mrb[2, 2] = m.mass
    mrb[3:, 3:] = [[m.ixx, 0.0, -m.ixz], [0.0, m.iyy, 0.0], [-m.ixz, 0.0, m.izz]]
    ma = np.zeros((6, 6))
    ez = np.array([0.0, 0.0, 1.0])
    ey = np.array([0.0, 1.0, 0.0])
    for row in strip:
        g = _gvec(ez, row[[S_X, S_Y, S_Z]])
        ma += row[S_MA] * np.outer(g, g)
    for s, row in zip(params.struts, strut, strict=True):
        depth = min(params.design_depth, s.z_tip - s.z_root)
        g = _gvec(ey, row[[T_X, T_Y, T_ZSAMPLE]])
        ma += rho * math.pi * s.chord**2 / 4.0 * depth * np.outer(g, g)
    mass_matrix = mrb + ma
    lon, lat = [0, 2, 4], [1, 3, 5]
    if not mass_matrix[np.ix_(lon, lat)].any():
        # exactly decoupled (symmetric craft): invert the blocks so the inverse keeps exact zeros
        minv = np.zeros((6, 6))
        minv[np.ix_(lon, lon)] = np.linalg.inv(mass_matrix[np.ix_(lon, lon)])
        minv[np.ix_(lat, lat)] = np.linalg.inv(mass_matrix[np.ix_(lat, lat)])
    else:
        minv = np.linalg.inv(mass_matrix)

    pr = params.propulsion
    air = params.air
    scal = np.zeros(N_P)
    scal[P_MASS] = m.mass
    scal[P_G] = G
    scal[P_RHO] = rho
    scal[P_RHO_AIR] = RHO_AIR
    scal[P_CLMAX] = hy.cl_max
    scal[P_DOWNWASH] = hy.downwash
    scal[P_FROUDE] = 1.0 if hy.froude_factor else 0.0
    scal[P_WAVEDRAG] = 1.0 if hy.wave_drag else 0.0
    scal[P_FLAPDRAG] = hy.flap_drag
    scal[P_VENT_IN] = hy.vent_inception
    scal[P_REWET_H] = hy.rewet_depth
    scal[P_REWET_A] = hy.rewet_alpha
    scal[P_VENT_LIFT] = hy.vent_lift_factor
    scal[P_PROX] = hy.proximity_depth
    scal[P_EMERGE] = hy.emergence_depth
    scal[P_LAG] = hy.lift_lag_chords
    scal[P_T_DESIGN] = pr.thrust_design
    scal[P_U_DESIGN] = pr.design_speed
    scal[P_T_SLOPE] = pr.slope
    scal[P_T_X] = pr.x
    scal[P_T_Z] = pr.z
    scal[P_VNOZZLE] = 1.0 if pr.variable_nozzle else 0.0
    scal[P_AIR_AF] = air.frontal_area
    scal[P_AIR_AS] = air.side_area
    scal[P_AIR_CDF] = air.cd_front
    scal[P_AIR_CDS] = air.cd_side
    scal[P_AIR_Z] = air.z
    scal[P_HULL_CF] = h.friction_coeff
    scal[P_HULL_DAMP] = h.damping
    scal[P_IXX], scal[P_IYY], scal[P_IZZ], scal[P_IXZ] = m.ixx, m.iyy, m.izz, m.ixz
    scal[P_DESIGN_U] = params.design_speed
    scal[P_DESIGN_H] = params.design_depth
    scal[P_SENSOR_LAG] = params.sensors.lag
    scal[P_SEARS] = {"sears": 1.0, "theodorsen_sears": 2.0}.get(hy.lift_model, 0.0)
    scal[P_DW_DELAY] = 1.0 if hy.downwash_delay else 0.0
    scal[P_WAVE_INERTIA] = 1.0 if hy.wave_inertia else 0.0
    rear = strip[:, S_REAR] > 0.5
    if rear.any() and (~rear).any():
        scal[P_DW_LENGTH] = float(strip[~rear, S_X].mean() - strip[rear, S_X].mean())
    servo = np.ascontiguousarray([[s.time_constant, s.rate_limit, s.position_limit] for s in params.servos],
                                 dtype=float)
    se = params.sensors
    sens = np.ascontiguousarray([se.bow_sensor, se.steering_station, se.fwd_station, se.aft_station], dtype=float)
    noise = np.array([se.gyro_noise] * 2 + [se.rate_noise] * 3 + [se.accel_noise] * 4
                     + [se.height_noise, se.speed_noise], dtype=float)
    return CraftModel(strip, strut, hull, scal, servo, sens, mass_matrix, minv,
                      strip[:, S_FOIL].copy(), noise)


def foil_terms(model: CraftModel) -> str:
    """The foil model a built craft flies, as a label: the lift model, then ``+downwash_delay``, ``+wave_inertia``.

    E.g. ``"quasi_steady+downwash_delay+wave_inertia"`` (the default) or ``"quasi_steady"``.
    """
    sc = model.scal
    lift = {1.0: "sears", 2.0: "theodorsen_sears"}.get(float(sc[P_SEARS]),
                                                       "lag" if sc[P_LAG] > 0.0 else "quasi_steady")
    return lift + ("+downwash_delay" if sc[P_DW_DELAY] else "") + ("+wave_inertia" if sc[P_WAVE_INERTIA] else "")
