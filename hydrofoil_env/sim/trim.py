"""Trim solver (level flight at speed and foil depth in calm water) and linearisation on the core.

Trim unknowns (Newton on the core's derivative with a finite-difference Jacobian):

* ``solve="flaps"`` (default): split-foil flaps (port = starboard), single-foil flap and throttle,
  pitch given (default 0);
* ``solve="pitch"``: pitch, single-foil flap and throttle, split-foil flaps given.

Residual: the body accelerations (u_dot, w_dot, q_dot); the others vanish by symmetry. The
depth is the mean calm-water quarter-chord submergence of the front and rear foil rows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..craft.layout import (
    C_PORT,
    C_STBD,
    C_THROTTLE,
    D_KEEL_CLEAR,
    D_STRIP_H,
    I_DELTA,
    I_LIFT,
    IQ,
    ITHETA,
    IU,
    IW,
    IZ,
)
from ..craft.model import (
    P_DESIGN_H,
    P_DESIGN_U,
    P_G,
    P_LAG,
    P_MASS,
    P_SEARS,
    S_FRONT,
    S_REAR,
    S_X,
    S_Z,
    CraftModel,
)
from ..craft.unsteady import DELAY_A
from ..sea.core_view import calm_view
from ..validation import check_choice, check_range
from .core import evaluate
from .state import CoreState, layout

__all__ = ["TrimResult", "jacobians", "level_state", "linearise", "rigid_body_eigenvalues", "trim"]

_LO = np.array([-1.0, -1.0, -1.0, -1.0, 0.0])
_HI = np.array([1.0, 1.0, 1.0, 1.0, 1.0])


@dataclass(frozen=True, slots=True, kw_only=True)
class TrimResult:
    """A trimmed craft (n = 1).

    Attributes:
        state: The trimmed state (actuators at their commands, lift states at their targets).
        command: (5,) trim command [rad, rad, rad, rad, -].
        speed: Speed over ground (= through still water) [m/s].
        depth: Mean foil submergence [m].
        pitch: Pitch angle [rad].
        residual: Relative residual max(|M nu_dot| forces / W, moments / (W l)) [-], l = foil spacing.
        iterations: Newton iterations used.
        keel_clearance: Keel height above the water [m].
        foil_depths: (3,) submergence of each foil's centre strip [m].
    """

    state: CoreState
    command: np.ndarray
    speed: float
    depth: float
    pitch: float
    residual: float
    iterations: int
    keel_clearance: float
    foil_depths: np.ndarray


def _row_depth_offset(model: CraftModel, theta: float) -> float:
    """Mean over the front and rear foil rows of (strip NED z - CG z) at pitch theta."""
    s = model.strip
    front = s[:, S_FRONT] > 0.5
    offs = []
    for mask in (front, ~front):
        xr = s[mask, S_X].mean()
        zr = s[mask, S_Z].mean()
        offs.append(-math.sin(theta) * xr + math.cos(theta) * zr)
    return 0.5 * (offs[0] + offs[1])


def level_state(model: CraftModel, *, speed: float, depth: float, pitch: float = 0.0,
                command: np.ndarray | None = None) -> CoreState:
    """State (n = 1) in level flight at ``speed`` with mean foil submergence ``depth``.

    Actuators sit at ``command`` (default zero); lift states are zero (set by :func:`trim`).
    """
    lay = layout(model)
    x = np.zeros((1, lay.n_state))
    x[0, IZ] = depth - _row_depth_offset(model, pitch)
    x[0, ITHETA] = pitch
    x[0, IU] = speed * math.cos(pitch)
    x[0, IW] = speed * math.sin(pitch)
    if command is not None:
        x[0, I_DELTA:I_DELTA + 4] = np.asarray(command, dtype=float)[:4]
    return CoreState(x, np.zeros((1, lay.n_aux)))


def _no_lag(model: CraftModel) -> CraftModel:
    sc = model.scal.copy()
    sc[P_LAG] = 0.0
    return model._replace(scal=sc)


def _set_delay(model: CraftModel, x: np.ndarray, aux: np.ndarray, u: np.ndarray, sea) -> None:
    """Set the downwash-delay states (if any) of ``x`` to rest at the current front-foil downwash eps.

    At rest xi = (eps / a0, 0, 0, 0); eps is read from the last state's derivative
    d xi_4 / dt = (eps - a0 xi_1 - ...) / tau, evaluated at xi = 0 and at xi = (1 / a0, 0, 0, 0):
    eps = d0 / (d0 - d1). eps depends on the front strips' lift only, so the lift states of the
    front strips must be set first.
    """
    dl = layout(model).delay
    if dl.stop == dl.start:
        return
    d = []
    for e in (0.0, 1.0):
        z = x.copy()
        z[0, dl] = 0.0
        z[0, dl.start] = e / DELAY_A[0]
        d.append(evaluate(model, CoreState(z, aux), u, sea)[0][0, dl.start + 3])
    eps = d[0] / (d[0] - d[1])
    x[0, dl] = 0.0
    x[0, dl.start] = eps / DELAY_A[0]


def _with_lift(model: CraftModel, state: CoreState, command: np.ndarray, sea) -> CoreState:
    """Set the lift states to their quasi-steady targets (no-op physics when the lag is off).

    Sears filter: both lagged angles of each strip are set to its quasi-steady effective angle
    alpha_qs, read from the filter's own derivative dz/dt = r (alpha_qs - z), which is linear in
    the strip's states z: evaluated at z = 0 and z = 1, alpha_qs = zdot(0) / (zdot(0) - zdot(1)).
    With ``"theodorsen_sears"`` the Sears pair is read so at its target (the gust angle) and the
    Theodorsen pair at its own (the motion angle). A front strip's targets depend on no lift state;
    a rear strip's depend on the front strips' states (downwash), so the rear ones are read in a
    second pass with the front states set. The filtered angle is then alpha_qs exactly. The downwash
    delay line, if any, is set at rest at the front foils' downwash (:func:`_set_delay`) once the
    front lift states are set.
    """
    ns = model.strip.shape[0]
    u = np.clip(command, _LO, _HI)
    x = state.x.copy()
    x[0, layout(model).delay] = 0.0  # (a delay line with xi_2 = xi_4 = 0 passes the current downwash)
    if model.scal[P_SEARS] > 0.5:
        lift = layout(model).lift  # (pairs, 2, NS): the Sears pair, then (theodorsen_sears) the Theodorsen pair
        n_pairs = (lift.stop - lift.start) // (2 * ns)
        rear = model.strip[:, S_REAR] > 0.5
        aq = np.zeros((n_pairs, ns))
        for sel in (~rear, rear):
            if sel is rear:  # front states set: the downwash delay at rest before the rear strips are read
                x[0, lift] = np.repeat(aq, 2, axis=0).ravel()
                _set_delay(model, x, state.aux, u, sea)
            xd = []
            for z in (0.0, 1.0):
                zz = x.copy()
                zz[0, lift] = np.repeat(np.where(sel, z, aq), 2, axis=0).ravel()
                xd.append(evaluate(model, CoreState(zz, state.aux), u, sea)[0][0, lift].reshape(n_pairs, 2, ns)[:, 0])
            aq[:, sel] = xd[0][:, sel] / (xd[0][:, sel] - xd[1][:, sel])
        x[0, lift] = np.repeat(aq, 2, axis=0).ravel()
    else:
        _, diag = evaluate(_no_lag(model), CoreState(x, state.aux), u, sea)
        x[0, I_LIFT:I_LIFT + ns] = diag[0, D_STRIP_H + ns:D_STRIP_H + 2 * ns]
        _set_delay(model, x, state.aux, u, sea)
    return CoreState(x, state.aux.copy())


def trim(model: CraftModel, *, speed: float | None = None, depth: float | None = None, pitch: float = 0.0,
         solve: str = "flaps", split_flap: float = 0.0, tol: float = 1e-13, max_iter: int = 60) -> TrimResult:
    """Trim for level flight in calm water.

    Args:
        model: The craft model.
        speed: Speed [m/s] (default: design speed).
        depth: Mean foil submergence [m] (default: design depth).
        pitch: Pitch [rad] when ``solve="flaps"``; initial guess when ``solve="pitch"``.
        solve: ``"flaps"`` or ``"pitch"`` (see module docstring).
        split_flap: Split-foil flap angle [rad] held when ``solve="pitch"``.
        tol: Convergence tolerance on the scaled residual.
        max_iter: Newton iteration limit.

    Returns:
        The :class:`TrimResult`.

    Raises:
        ValueError: for invalid inputs, or if Newton does not converge (e.g. speed too low to fly).
    """
    sc = model.scal
    speed = sc[P_DESIGN_U] if speed is None else check_range("speed", speed, 2.0, 40.0, unit="m/s")
    depth = sc[P_DESIGN_H] if depth is None else check_range("depth", depth, 0.05, 10.0, unit="m")
    check_range("pitch", pitch, -0.3, 0.3, unit="rad")
    check_choice("solve", solve, ("flaps", "pitch"))
    check_range("split_flap", split_flap, -0.3, 0.3, unit="rad")
    sea = calm_view(1)
    g = sc[P_G]
    spacing = float(np.ptp(model.strip[:, S_X])) or 1.0

    def build(v: np.ndarray) -> tuple[CoreState, np.ndarray]:
        if solve == "flaps":
            th = pitch
            cmd = np.array([v[0], v[0], v[1], 0.0, v[2]])
        else:
            th = v[0]
            cmd = np.array([split_flap, split_flap, v[1], 0.0, v[2]])
        st = level_state(model, speed=speed, depth=depth, pitch=th, command=cmd)
        return _with_lift(model, st, cmd, sea), cmd

    def resid(v: np.ndarray) -> np.ndarray:
        st, cmd = build(v)
        xd, _ = evaluate(model, st, np.clip(cmd, _LO, _HI), sea)
        return np.array([xd[0, IU] / g, xd[0, IW] / g, xd[0, IQ] * spacing / g])

    v = np.array([pitch if solve == "pitch" else 0.0, 0.0, 0.7])
    if solve == "flaps":
        v = np.array([0.0, 0.0, 0.7])
    r = resid(v)
    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007
        jac = np.empty((3, 3))
        for j in range(3):
            dv = np.zeros(3)
            dv[j] = 1e-7
            jac[:, j] = (resid(v + dv) - resid(v - dv)) / 2e-7
        try:
            dvn = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            break  # e.g. flaps saturated (clipped) at a speed too low to fly: reported below
        lam = 1.0
        while lam > 1e-3:
            vn = v + lam * dvn
            rn = resid(vn)
            if np.abs(rn).max() < np.abs(r).max() or np.abs(rn).max() < tol:
                break
            lam *= 0.5
        v, r = vn, rn
        if np.abs(r).max() < tol:
            break
    st, cmd = build(v)
    if not np.abs(r).max() < max(tol * 1e3, 1e-10) or not 0.0 <= cmd[C_THROTTLE] <= 1.0:
        raise ValueError(f"trim did not converge at speed={speed} m/s, depth={depth} m "
                         f"(residual {np.abs(r).max():.2e}, throttle {cmd[C_THROTTLE]:.3f})")
    xd, diag = evaluate(model, st, cmd, sea)
    nud = xd[0, 6:12]
    f = model.mass_matrix @ nud
    w = sc[P_MASS] * g
    rel = max(np.abs(f[:3]).max() / w, np.abs(f[3:]).max() / (w * spacing))
    ns = model.strip.shape[0]
    h = diag[0, D_STRIP_H:D_STRIP_H + ns]
    foil = model.foil_of_strip
    depths = np.array([h[foil == k].mean() for k in range(3)])
    assert cmd[C_PORT] == cmd[C_STBD]
    return TrimResult(state=st, command=cmd, speed=float(speed), depth=float(depth), pitch=float(st.x[0, ITHETA]),
                      residual=float(rel), iterations=it, keel_clearance=float(diag[0, D_KEEL_CLEAR]),
                      foil_depths=depths)


def jacobians(model: CraftModel, tr: TrimResult, *, rel_step: float = 1e-6
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Central finite differences of the core's derivative and diagnostics at a trim point (calm water).

    One pass of perturbed evaluations serves both the dynamics (A, B) and every diagnostic channel
    (sensors, forces), so a caller that needs both never evaluates twice.

    Args:
        model: The craft model.
        tr: The trim point.
        rel_step: Perturbation size (scaled by 1 for angles/rates, by the speed for velocities).

    Returns:
        A (NX, NX), B (NX, 5), dDiag/dx (ND, NX), dDiag/du (ND, 5).
    """
    sea = calm_view(1)
    x0 = tr.state.x[0]
    nx = x0.size
    nd = layout(model).n_diag
    a_mat = np.zeros((nx, nx))
    gx = np.zeros((nd, nx))
    for j in range(nx):
        hstep = rel_step * (tr.speed if j in (6, 7, 8) else 1.0)
        xp = x0.copy()
        xm = x0.copy()
        xp[j] += hstep
        xm[j] -= hstep
        fp, dp = evaluate(model, CoreState(xp[None], tr.state.aux), tr.command, sea)
        fm, dm = evaluate(model, CoreState(xm[None], tr.state.aux), tr.command, sea)
        a_mat[:, j] = (fp[0] - fm[0]) / (2 * hstep)
        gx[:, j] = (dp[0] - dm[0]) / (2 * hstep)
    b_mat = np.zeros((nx, 5))
    gu = np.zeros((nd, 5))
    for j in range(5):
        up = np.clip(tr.command + rel_step * np.eye(5)[j], [-1, -1, -1, -1, 0], [1, 1, 1, 1, 1])
        um = np.clip(tr.command - rel_step * np.eye(5)[j], [-1, -1, -1, -1, 0], [1, 1, 1, 1, 1])
        if up[j] == um[j]:
            continue
        fp, dp = evaluate(model, tr.state, up, sea)
        fm, dm = evaluate(model, tr.state, um, sea)
        b_mat[:, j] = (fp[0] - fm[0]) / (up[j] - um[j])
        gu[:, j] = (dp[0] - dm[0]) / (up[j] - um[j])
    return a_mat, b_mat, gx, gu


def linearise(model: CraftModel, tr: TrimResult, *, rel_step: float = 1e-6):
    """Finite-difference Jacobians of the core's derivative at a trim point (calm water).

    Args:
        model: The craft model.
        tr: The trim point.
        rel_step: Perturbation size (scaled by 1 for angles/rates, by the speed for velocities).

    Returns:
        (A (NX, NX), B (NX, 5), eigenvalues of the rigid-body block over
        [z, phi, theta, u, v, w, p, q, r] with the actuators frozen).
    """
    a_mat, b_mat, _, _ = jacobians(model, tr, rel_step=rel_step)
    return a_mat, b_mat, rigid_body_eigenvalues(a_mat)


def rigid_body_eigenvalues(a_mat: np.ndarray) -> np.ndarray:
    """Eigenvalues of the rigid-body block [z, phi, theta, u, v, w, p, q, r] of A [1/s]."""
    idx = [2, 3, 4, 6, 7, 8, 9, 10, 11]
    return np.linalg.eigvals(a_mat[np.ix_(idx, idx)])
