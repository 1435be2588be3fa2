"""Linear analysis and design of the ACS on the linearised craft (sampled-data, exact ZOH).

The closed loop analysed is exactly the one ``simulate(..., command=callable, control_dt=dt)``
flies: the plant (``sim.trim.linearise`` at the design trim, actuator lags included) is
discretised with a zero-order hold over the controller period; the sensors are sampled at the
start of each period with the previous command still applied (``y_k = C x_k + D u_{k-1}``); the
controller is :func:`~hydrofoil_env.control.acs.acs_command` itself, linearised by central finite
differences about the trimmed steady state (the law is linear away from its limits). The
closed-loop poles are reported as discrete eigenvalues ``z`` and as their continuous equivalents
``s = ln(z) / dt`` [1/s].

States excluded because they are neutral by construction (eigenvalue exactly 1, no effect on the
loop): x, y, psi (calm water is homogeneous and the law does not read heading), the inert
unsteady-lift states (lift lag off), and the controller's trim/flag/last-command columns.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.linalg import expm

from ..craft.layout import C_THROTTLE, D_SENS, I_DELTA, IP, IR, IU, IW, N_SENS
from ..craft.model import P_DW_DELAY, P_LAG, P_SEARS, P_SENSOR_LAG, P_WAVE_INERTIA, CraftModel, build_model
from ..craft.params import CraftParams
from ..sea.core_view import calm_view
from ..sim.core import evaluate
from ..sim.trim import TrimResult, jacobians, rigid_body_eigenvalues, trim
from ..validation import check_choice
from .acs import (
    K_AZF,
    K_H,
    K_HDOT,
    K_IH,
    K_INIT,
    K_IR,
    K_ITH,
    K_IU,
    K_QDF,
    NS_ACS,
    TUNINGS,
    AcsParams,
    acs_command,
    acs_params,
    acs_reset,
)
from .allocation import FLAP_POWER_REF70, allocation_matrix, flap_power_from_linearisation

__all__ = ["CONTROL_POWER_REF70", "SCALED_GAINS", "ClosedLoop", "ControlPower", "acs_for_craft", "closed_loop",
           "control_power", "design_acs", "designed_gains", "is_ref70", "quasi_steady_lift", "sensor_jacobians",
           "DESIGNED_GAINS"]

_PLANT = [2, 3, 4, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]  # z, phi, theta, u..r, 4 actuators
_PLANT_NAMES = ("z", "phi", "theta", "u", "v", "w", "p", "q", "r", "d_port", "d_stbd", "d_single", "d_rudder")
_CTRL = [K_H, K_HDOT, K_IH, K_ITH, K_IR, K_IU, K_AZF, K_QDF]
_CTRL_NAMES = ("h_hat", "hdot_hat", "int_h", "int_theta", "int_r", "int_u", "az_lp", "qdot_lp")


def sensor_jacobians(model: CraftModel, tr: TrimResult, *, step: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """Jacobians of the 11 clean sensor readings w.r.t. the state and the command at a calm-water trim.

    Returns:
        C (11, NX) and D (11, 5).
    """
    _, _, gx, gu = jacobians(model, tr, rel_step=step)
    return gx[D_SENS:D_SENS + N_SENS], gu[D_SENS:D_SENS + N_SENS]


@dataclass(frozen=True, slots=True, kw_only=True)
class ClosedLoop:
    """Sampled-data closed loop of the linearised craft and the ACS.

    Attributes:
        phi: (N, N) closed-loop transition matrix over one controller period.
        z: (N,) discrete poles.
        s: (N,) continuous-equivalent poles ln(z) / dt [1/s].
        names: Names of the N closed-loop states.
        dt: Controller period [s].
        open_loop: (9,) continuous open-loop rigid-body eigenvalues (actuators frozen) [1/s].
    """

    phi: np.ndarray
    z: np.ndarray
    s: np.ndarray
    names: tuple[str, ...]
    dt: float
    open_loop: np.ndarray

    @property
    def stable(self) -> bool:
        """All discrete poles strictly inside the unit circle (1e-9 margin)."""
        return bool(np.all(np.abs(self.z) < 1.0 - 1e-9))

    @property
    def spectral_radius(self) -> float:
        """Largest |z|."""
        return float(np.abs(self.z).max())


def closed_loop(model: CraftModel, tr: TrimResult, p: AcsParams, *, dt: float = 0.05,
                step: float = 1e-6) -> ClosedLoop:
    """Closed-loop poles of the ACS on the linearised craft at trim (see module docstring).

    Args:
        model: Craft model.
        tr: Design trim (calm water).
        p: ACS parameters.
        dt: Controller period [s].
        step: Finite-difference step of the controller linearisation.

    Returns:
        The :class:`ClosedLoop`.
    """
    a_full, b_full, gx, gu = jacobians(model, tr)
    eig_ol = rigid_body_eigenvalues(a_full)
    c_full, d_full = gx[D_SENS:D_SENS + N_SENS], gu[D_SENS:D_SENS + N_SENS]
    a = a_full[np.ix_(_PLANT, _PLANT)]
    b = b_full[_PLANT]
    c = c_full[:, _PLANT]
    d = d_full
    npl, nu = a.shape[0], b.shape[1]
    aug = np.zeros((npl + nu, npl + nu))
    aug[:npl, :npl] = a * dt
    aug[:npl, npl:] = b * dt
    e = expm(aug)
    ad, bd = e[:npl, :npl], e[:npl, npl:]

    _, d0 = evaluate(model, tr.state, tr.command, calm_view(1))
    y0 = d0[0, D_SENS:D_SENS + N_SENS]
    sp = np.array([y0[9] - p.height_bias, 0.0, tr.speed])  # linearise about the biased ride height
    s0 = acs_reset(p, tr.command)
    _, s0 = acs_command(p, s0, y0[None], sp, dt)  # the first call initialises the filter at the trim reading
    if not s0[0, K_INIT] > 0.5 or np.abs(s0[0, [K_IH, K_ITH, K_IR, K_IU]]).max() > 1e-9:
        raise RuntimeError("the ACS is not at rest at the trim point")
    nc = len(_CTRL)

    def ctl(sv: np.ndarray, yv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s = s0.copy()
        s[0, _CTRL] = sv
        u, sn = acs_command(p, s, yv[None], sp, dt)
        return u[0], sn[0, _CTRL]

    u0, sc0 = ctl(s0[0, _CTRL], y0)
    du_ds = np.zeros((nu, nc))
    dsn_ds = np.zeros((nc, nc))
    for j in range(nc):
        sp_, sm_ = s0[0, _CTRL].copy(), s0[0, _CTRL].copy()
        sp_[j] += step
        sm_[j] -= step
        (up, snp), (um, snm) = ctl(sp_, y0), ctl(sm_, y0)
        du_ds[:, j] = (up - um) / (2 * step)
        dsn_ds[:, j] = (snp - snm) / (2 * step)
    du_dy = np.zeros((nu, N_SENS))
    dsn_dy = np.zeros((nc, N_SENS))
    for j in range(N_SENS):
        yp, ym = y0.copy(), y0.copy()
        yp[j] += step
        ym[j] -= step
        (up, snp), (um, snm) = ctl(s0[0, _CTRL], yp), ctl(s0[0, _CTRL], ym)
        du_dy[:, j] = (up - um) / (2 * step)
        dsn_dy[:, j] = (snp - snm) / (2 * step)

    # closed-loop state [x_k, u_{k-1}, s_k]; y_k = C x_k + D u_{k-1}; u_k = Ks s_k + Ky y_k
    n = npl + nu + nc
    ku_x = du_dy @ c
    ku_u = du_dy @ d
    ku_s = du_ds
    phi = np.zeros((n, n))
    phi[:npl, :npl] = ad + bd @ ku_x
    phi[:npl, npl:npl + nu] = bd @ ku_u
    phi[:npl, npl + nu:] = bd @ ku_s
    phi[npl:npl + nu, :npl] = ku_x
    phi[npl:npl + nu, npl:npl + nu] = ku_u
    phi[npl:npl + nu, npl + nu:] = ku_s
    phi[npl + nu:, :npl] = dsn_dy @ c
    phi[npl + nu:, npl:npl + nu] = dsn_dy @ d
    phi[npl + nu:, npl + nu:] = dsn_ds
    z = np.linalg.eigvals(phi)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.log(z.astype(complex)) / dt
    names = _PLANT_NAMES + tuple(f"u_prev_{k}" for k in range(nu)) + _CTRL_NAMES
    assert NS_ACS > max(_CTRL)
    return ClosedLoop(phi=phi, z=z, s=s, names=names, dt=dt, open_loop=np.asarray(eig_ol))


@dataclass(frozen=True, slots=True, kw_only=True)
class ControlPower:
    """Control power (and heave damping) of a craft at its design trim (from ``sim.trim.jacobians``' A and B).

    Attributes:
        flap: (2, 2) heave/pitch flap-power matrix (:mod:`~hydrofoil_env.control.allocation`)
            [[m/s^2/rad, m/s^2/rad], [1/s^2, 1/s^2]].
        roll: Roll acceleration per radian of differential forward flap (port +delta, starboard
            -delta), dp/dt per delta_diff [1/s^2].
        yaw: Yaw acceleration per radian of rudder, dr/dt per delta_r [1/s^2].
        throttle: Surge acceleration per unit throttle, du/dt per throttle [m/s^2].
        heave_damping: The craft's own heave damping d_h = -A[w, w] [1/s].
    """

    flap: tuple[tuple[float, float], tuple[float, float]]
    roll: float
    yaw: float
    throttle: float
    heave_damping: float


CONTROL_POWER_REF70 = ControlPower(flap=FLAP_POWER_REF70, roll=9.1285, yaw=4.1329, throttle=0.87173,
                                   heave_damping=5.0603)
"""REF-70's control power at 40 kn, 1.9 m (``sim.trim.linearise``; a test pins it to a fresh
linearisation): the plant the gains of :func:`~hydrofoil_env.control.acs.acs_params` were placed
against (its docstring, step 7: 9.1 1/s^2, 4.1 1/s^2, 0.87 m/s^2; step 1: d_h = 5.06 1/s)."""

SCALED_GAINS = {"roll": ("k_phi", "k_p"), "yaw": ("k_r", "k_ri"), "throttle": ("k_u", "k_ui")}
"""The gains :func:`design_acs` scales, per control-power channel of :class:`ControlPower`."""

DESIGNED_GAINS = (*(g for loop in SCALED_GAINS.values() for g in loop), "k_hdot")
"""Every gain :func:`design_acs` sets: the scaled ones and the heave-damping make-up."""


def designed_gains(p: AcsParams) -> dict:
    """What :func:`design_acs` set in ``p``: the allocation, :data:`DESIGNED_GAINS` and the trim pitch theta_c."""
    return {"alloc": [list(row) for row in p.alloc], **{g: float(getattr(p, g)) for g in DESIGNED_GAINS},
            "theta_c": float(p.theta_c)}


def control_power(model: CraftModel, tr: TrimResult, *, a_mat: np.ndarray | None = None,
                  b_mat: np.ndarray | None = None) -> ControlPower:
    """Control power of a craft at a calm-water trim (see :class:`ControlPower`).

    Args:
        model: Craft model.
        tr: The trim point.
        a_mat: (NX, NX) A of ``jacobians(model, tr)`` if already computed (with ``b_mat``).
        b_mat: (NX, 5) B of the same.

    Returns:
        The :class:`ControlPower`.
    """
    if a_mat is None or b_mat is None:
        a_mat, b_mat, _, _ = jacobians(model, tr)
    a = np.asarray(a_mat, dtype=float)
    flap = flap_power_from_linearisation(a)
    return ControlPower(flap=(tuple(flap[0].tolist()), tuple(flap[1].tolist())),
                        roll=float(a[IP, I_DELTA] - a[IP, I_DELTA + 1]), yaw=float(a[IR, I_DELTA + 3]),
                        throttle=float(np.asarray(b_mat)[IU, C_THROTTLE]), heave_damping=float(-a[IW, IW]))


def design_acs(model: CraftModel | object, *, tuning: str = "default", speed: float | None = None,
               trim_result: TrimResult | None = None) -> AcsParams:
    """ACS parameters designed for a craft's own linearisation (REF-70's loop dynamics kept).

    The law of :func:`~hydrofoil_env.control.acs.acs_params` is a dynamic inversion for heave
    and pitch and classical PD/PI loops for roll, yaw rate and speed (its docstring). For another
    craft the same closed-loop poles are kept by matching what each loop's gains multiply:

    1. *Heave and pitch*: the allocation inverts **this craft's** 2 x 2 flap-power matrix (trim at
       ``speed``, ``sim.trim.jacobians``), so the loops again see commanded accelerations and the
       heave/pitch gains stay REF-70's: k_h, k_hi, k_theta, k_q, k_thetai (acceleration per
       error), the acceleration feedbacks k_a and k_qdot (dimensionless), the trough and crest
       terms k_trough, k_trough_lin, k_crest (acceleration per metre) and k_crest_pitch (a pitch
       set-point per metre) are all in commanded-acceleration units and unchanged. The heave loop
       of the design model (``acs_params`` step 2) is ``s^3 + (d_h + k_hdot) s^2 + k_h s + k_hi``,
       so the craft's own heave damping d_h is made up to REF-70's with the rate gain:
       ``k_hdot = k_hdot_REF70 + d_h,REF70 - d_h`` (at least 0: a craft with more damping than
       REF-70 keeps k_hdot = 0 and a slower heave pole). Pitch damping is **not** compensated
       through k_q: the fast pitch root sits against the servo lag and the sample delay, and
       compensating it (heavier variant, d_q 8.41 against 8.98 1/s) moves the -13.8 +- 5.4j pair
       to -13.3 +- 6.7j, further off than REF-70's gains (-13.6 +- 4.1j); the allocation alone
       leaves it at -13.4 +- 4.8j.
    2. *Roll, yaw rate, speed*: their gains are actuator deflection per error, so each loop's gain
       product (control power x gain) is REF-70's when the gains are multiplied by
       ``CONTROL_POWER_REF70.<channel> / power.<channel>``: k_phi and k_p by the differential-flap
       roll power ratio, k_r and k_ri by the rudder yaw power ratio, k_u and k_ui by the throttle
       power ratio (:data:`SCALED_GAINS`). The P and I (or D) gains of a loop share one factor, so
       the loop's zero stays where REF-70's is. The craft's own damping (roll, yaw, surge) is not
       compensated, so those poles move with it.
    3. *Not scaled*: the integrator authorities (ih/ith_limit are in acceleration, ir_limit in
       rudder radians, iu_limit in throttle: actuator travel, not loop gain), the limits and
       stations (read from the craft by ``acs_params``), the complementary filter (omega_c,
       zeta_c: a sea/sensor choice) and the ride-height bias. ``theta_c`` is the trim pitch.

    The design uses the craft's quasi-steady lift (:func:`quasi_steady_lift`): the unsteady-hydrodynamics
    options (``HydroParams.lift_lag_chords``, ``unsteady_lift``, ``downwash_delay``, ``wave_inertia``)
    are modelling choices with the same trim and steady control power, while a linearisation
    through their states would read the instantaneous flap power only (0 with the lag, 0.39 of it
    with the Sears filter).

    For REF-70 the result equals ``acs_params(ref70)`` but for the rounding of
    ``FLAP_POWER_REF70`` and :data:`CONTROL_POWER_REF70` (ratios within 1e-4 of 1).

    Args:
        model: A :class:`~hydrofoil_env.craft.model.CraftModel` or a
            :class:`~hydrofoil_env.craft.params.CraftParams`.
        tuning: The REF-70 gain set to start from (``"default"`` or ``"paper"``).
        speed: Design speed [m/s] (None: the craft's design speed); trimmed at the design depth.
        trim_result: A precomputed trim (replaces ``speed``).

    Returns:
        The designed :class:`~hydrofoil_env.control.acs.AcsParams` (``tuning`` keeps the gain set's name).

    Raises:
        ValueError: for an unknown tuning, a craft that does not trim, or a control surface
            without power of the right sign (the loop cannot be closed by scaling).
    """
    check_choice("tuning", tuning, TUNINGS)
    m = model if isinstance(model, CraftModel) else build_model(model)
    mq = quasi_steady_lift(m)
    if trim_result is not None and mq is not m:  # the trim point of the quasi-steady model (same trim)
        trim_result = trim(mq, speed=trim_result.speed, depth=trim_result.depth)
    m = mq
    tr = trim_result if trim_result is not None else trim(m, speed=speed)
    power = control_power(m, tr)
    base = acs_params(m, tuning=tuning)
    ref = CONTROL_POWER_REF70
    gains: dict[str, float] = {}
    for channel, names in SCALED_GAINS.items():
        own, r = getattr(power, channel), getattr(ref, channel)
        if not own > 1e-3 * r:
            raise ValueError(f"the craft's {channel} control power is {own:.4g} (REF-70: {r:.4g}): "
                             f"{', '.join(names)} cannot be designed by scaling")
        for name in names:
            gains[name] = getattr(base, name) * (r / own)
    gains["k_hdot"] = max(base.k_hdot + ref.heave_damping - power.heave_damping, 0.0)
    alloc = allocation_matrix(power.flap)
    return replace(base, alloc=tuple(map(tuple, alloc.tolist())), theta_c=float(tr.pitch), **gains)


_REF70_MODEL: list[CraftModel] = []  # REF-70's model arrays, built once for is_ref70
_SENSOR_QUALITY = ("height_noise", "gyro_noise", "rate_noise", "accel_noise", "speed_noise", "lag")
_LIFT_OPTIONS = (P_LAG, P_SEARS, P_DW_DELAY, P_WAVE_INERTIA)  # unsteady-hydrodynamics switches (options, not the craft)


def quasi_steady_lift(model: CraftModel) -> CraftModel:
    """``model`` with the unsteady-lift, downwash-delay and wave-inertia options off (the same object if they are)."""
    if not any(model.scal[j] != 0.0 for j in _LIFT_OPTIONS):
        return model
    sc = model.scal.copy()
    sc[list(_LIFT_OPTIONS)] = 0.0
    return model._replace(scal=sc)


def is_ref70(craft: object) -> bool:
    """True for REF-70: None, a CraftParams equal to ``ref70()`` or a CraftModel with REF-70's arrays.

    Sensor noise and lag are not part of the comparison: they are the quality of the instruments,
    not the craft the gains were tuned for (so ``sensor_noise=True`` flies REF-70's gains); nor are
    the unsteady-hydrodynamics options (``HydroParams.lift_lag_chords``, ``unsteady_lift``,
    ``downwash_delay``, ``wave_inertia``): a modelling choice for the same craft, with the same trim.
    """
    from ..craft.params import ref70

    if craft is None:
        return True
    if isinstance(craft, CraftModel):
        if not _REF70_MODEL:
            _REF70_MODEL.append(build_model(ref70()))
        ref = _REF70_MODEL[0]
        for name, a, b in zip(CraftModel._fields, craft, ref, strict=True):
            if name == "sensor_noise":
                continue
            if name == "scal":
                drop = [P_SENSOR_LAG, *_LIFT_OPTIONS]
                a, b = np.delete(a, drop), np.delete(b, drop)
            if not np.array_equal(a, b):
                return False
        return True
    if isinstance(craft, CraftParams):
        return _without_options(craft) == _without_options(ref70())
    return False


def _without_options(craft: CraftParams) -> CraftParams:
    """``craft`` with noise-free sensors and every unsteady-hydrodynamics option off (compared by is_ref70)."""
    return replace(craft, sensors=replace(craft.sensors, **dict.fromkeys(_SENSOR_QUALITY, 0.0)),
                   hydro=replace(craft.hydro, lift_lag_chords=0.0, unsteady_lift="quasi_steady",
                                 downwash_delay=False, wave_inertia=False))


def acs_for_craft(model: CraftModel, *, tuning: str = "default",
                  trim_result: TrimResult | None = None) -> tuple[AcsParams, str]:
    """The ACS a craft flies, and which of the two it is.

    ``(acs_params(model), "ref70")`` for REF-70 (its tuned gains, bit for bit), else
    ``(design_acs(model), "designed")``. Every face that builds the ACS for a craft (the
    evaluator's ``AcsPolicy``, the env's residual mode) calls this one rule.
    """
    if is_ref70(model):
        return acs_params(model, tuning=tuning), "ref70"
    return design_acs(model, tuning=tuning, trim_result=trim_result), "designed"
