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

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from ..craft.layout import D_SENS, N_SENS
from ..craft.model import CraftModel
from ..sea.core_view import calm_view
from ..sim.core import evaluate
from ..sim.trim import TrimResult, jacobians, rigid_body_eigenvalues
from .acs import K_AZF, K_H, K_HDOT, K_IH, K_INIT, K_IR, K_ITH, K_IU, K_QDF, NS_ACS, AcsParams, acs_command, acs_reset

__all__ = ["ClosedLoop", "closed_loop", "sensor_jacobians"]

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
