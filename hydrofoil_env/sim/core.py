"""The batched simulation core: fixed-step RK4 of craft + actuators in the sea, looped inside numba.

``step`` is one RK4 step for n craft; ``advance`` does ``n_steps`` of them in one call (the loop
runs inside numba, so the Python overhead is paid once per call). Per step and craft:

1. k1 = f(x_n) (this also fills the scratch with strip submergence, alpha_eff, strut sideslip,
   wetted depths and keel immersion);
2. the discrete flags are updated from that scratch (ventilation hysteresis of strips and struts,
   broach / hull-contact events, actuator saturation); if a ventilation flag changed, k1 is
   re-evaluated with the new flags. Flags never change inside the RK4 stages;
3. k2, k3, k4 and x_{n+1} = x_n + dt/6 (k1 + 2 k2 + 2 k3 + k4).

Sea sampling (``sea_sampling``): ``"stage"`` (default) samples the sea at every stage's time and
point positions, so RK4 stays 4th order. ``"step"`` samples it once per step, at the midpoint time
t + dt/2 and the point positions predicted from the step-start state (x_p + v_p dt/2), and holds
elevation and orbital velocity for the four stages while the body kinematics (point depths, body
velocities) stay exact per stage: 4x fewer sea samples, a forcing error O(dt^2) (the scheme is 2nd
order in waves). Paper case (upper sea state 4, 40 kn head sea, ACS, 60 s, dt = 0.01 s): the RMS
difference from ``"stage"`` is 0.07 % of the RMS steering-station acceleration and 0.02 % of the RMS
pitch (``benchmarks/sea_sampling_accuracy.py``). ``"call"`` holds one sample for all ``n_steps`` of a
call (midpoint of the call, positions predicted from its start state): the environment's default, one
sample per 20 Hz agent step instead of one per RK4 step; with ``n_steps = 1`` it is ``"step"``.
Recorded and final diagnostics are always evaluated with the sea sampled at their instant (as
:func:`evaluate`).

Sea rows: with a component sea of N >= 8 components the foil strips (one row per foil span) and
the hull stations (one keel row) are sampled by phasor recurrence along each straight row
(:func:`~hydrofoil_env.craft.dynamics.point_lines`,
:func:`~hydrofoil_env.sea.spectral.components_line_row`): two sin/cos/exp passes per row instead
of one per point, equal to point-by-point sampling to ~1e-12 of the amplitude sum.

Commands are held constant over a call (zero-order hold). Each craft is integrated independently,
so a batch of n gives bit-identical results to n single runs. Large batches are split into one
contiguous chunk per core and run in threads (the kernel releases the GIL); it is the same compiled
per-craft code, so the results do not depend on the split (no ``prange``: that would compile the
whole core a second time).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numpy as np
from numba import njit

from ..caches import IdentityMemo, register
from ..craft.actuators import servo_saturated
from ..craft.dynamics import _FAST_ROW_MIN, LineSet, derivative_kernel, hold_context, line_scratch, point_lines
from ..craft.layout import (
    A_BROACH_COUNT,
    A_BROACH_NOW,
    A_HULL_COUNT,
    A_HULL_NOW,
    A_SAT_COUNT,
    A_SAT_NOW,
    A_STRIP_VENT,
    A_STRIP_VENT_COUNT,
    A_STRUT_VENT,
    A_STRUT_VENT_COUNT,
    I_DELTA,
    N_FIXED_DIAG,
    N_FIXED_WORK,
    W_H,
    W_KEEL,
    W_STRUT_BETA,
    W_STRUT_HWET,
    n_diag,
)
from ..craft.model import (
    P_REWET_A,
    P_REWET_H,
    P_VENT_IN,
    S_CHORD,
    S_FOIL,
    T_REWET,
    T_VBETA,
    CraftModel,
)
from ..craft.sampling import CTX_KMAX, LN_NOW, N_CTX, N_SB, SB_FLAG
from ..sea.core_view import MODE_COMPONENTS, SeaView
from ..validation import check_range
from .state import CoreState, layout, validate_command, validate_state

_CPUS = os.cpu_count() or 1  # os.cpu_count() costs ~6 us per call

__all__ = ["PHYSICS_DT", "SEA_SAMPLINGS", "Advanced", "Records", "advance", "advance_final", "evaluate", "sea_bound",
           "step"]

PHYSICS_DT = 0.025
"""The default physics (RK4) step [s] of ``simulate``, the environment and ``hydrofoil-eval``.

2 RK4 steps per 20 Hz agent / ACS step. Closed-loop accuracy (``benchmarks/physics_dt_accuracy.py``,
JSON in ``benchmarks/results/speed/``: ACS, 40 kn, spectral Neumann seas, seeds 1-3, 120 s, held sea
``"step"``, against dt = 0.005 s with the sea exact per stage): upper sea state 4 head sea, the RMS
steering-station acceleration changes by +0.31 % (dt = 0.01: +0.06 %), RMS pitch by -0.004 %, RMS
bow-height error by -0.06 %; the 20 Hz time series differ by 1.1 % (acceleration) and 0.13 %
(pitch) of their RMS; 30 deg bow sea: +0.34 % RMS acceleration. dt = 0.05 s: +2.1 %. In upper sea
state 5 (hull contacts every few seconds, RMS acceleration ~9.8 m/s^2) the flight is chaotic: a
1e-6 m/s change of the initial heave velocity alone moves the time series by 22 %, and a rounding
change of 1e-13 m in the sea sampling moved the reference RMS acceleration by 1.8 %; there every
step size lands within a few % (dt = 0.01: -3.3 %, 0.025: -1.8 %, 0.05: -4.4 %). Every run stayed
finite and foilborne up to dt = 0.05 s (servo lag 0.04 s, hull contacts).
"""


@njit(cache=True, nogil=True)
def update_flags(model, x, u, aux, work):
    """Once-per-step update of the discrete flags from the scratch of the last evaluation.

    Returns:
        True if a ventilation flag changed (the derivative must be re-evaluated).
    """
    strip = model.strip
    strut = model.strut
    sc = model.scal
    ns = strip.shape[0]
    changed = False
    vin = sc[P_VENT_IN]
    rwh = sc[P_REWET_H]
    rwa = sc[P_REWET_A]
    b0 = False
    b1 = False
    b2 = False
    for k in range(ns):
        r = work[W_H + k] / strip[k, S_CHORD]
        ae = work[ns + k]
        f = int(strip[k, S_FOIL])
        if aux[A_STRIP_VENT + k] < 0.5:
            if r < vin:
                aux[A_STRIP_VENT + k] = 1.0
                aux[A_STRIP_VENT_COUNT + f] += 1.0
                changed = True
        elif r > rwh and abs(ae) < rwa:
            aux[A_STRIP_VENT + k] = 0.0
            changed = True
        if work[W_H + k] < 0.0:
            if f == 0:
                b0 = True
            elif f == 1:
                b1 = True
            else:
                b2 = True
    for f in range(3):
        now = b0 if f == 0 else (b1 if f == 1 else b2)
        if now and aux[A_BROACH_NOW + f] < 0.5:
            aux[A_BROACH_COUNT + f] += 1.0
        aux[A_BROACH_NOW + f] = 1.0 if now else 0.0
    for s in range(strut.shape[0]):
        be = abs(work[2 * ns + W_STRUT_BETA + s])
        hw = work[2 * ns + W_STRUT_HWET + s]
        vb = strut[s, T_VBETA]
        if aux[A_STRUT_VENT + s] < 0.5:
            if be > vb and hw > 0.0:
                aux[A_STRUT_VENT + s] = 1.0
                aux[A_STRUT_VENT_COUNT + s] += 1.0
                changed = True
        elif be < strut[s, T_REWET] * vb:
            aux[A_STRUT_VENT + s] = 0.0
            changed = True
    contact = work[2 * ns + W_KEEL] > 0.0
    if contact and aux[A_HULL_NOW] < 0.5:
        aux[A_HULL_COUNT] += 1.0
    aux[A_HULL_NOW] = 1.0 if contact else 0.0
    sv = model.servo
    for a in range(4):
        s = servo_saturated(u[a], x[I_DELTA + a], sv[a, 0], sv[a, 1], sv[a, 2])
        aux[A_SAT_NOW + a] = s
        aux[A_SAT_COUNT + a] += s
    return changed


@njit(cache=True, nogil=True)
def advance_one(model, sea, i, x, u, aux, t0, dt, n_steps, zb, rec_x, rec_aux, rec_diag, record, held, final,
                t_fin, fin_xdot, fin_diag, lines, hold_call):
    """Advance craft ``i`` by ``n_steps`` RK4 steps in place (``x``, ``aux``), optionally recording.

    When ``record`` is set, ``rec_x[s]``, ``rec_aux[s]`` and ``rec_diag[s]`` receive the state,
    flags and diagnostics at the *start* of step s (time t0 + s dt). ``held`` selects
    ``sea_sampling="step"``: the sea of every point is sampled once per step (midpoint time, position
    predicted from the step-start state) and held for the four stages; the recorded diagnostics
    are still evaluated with the sea sampled at (t0 + s dt, x) (one extra evaluation per recorded
    step), so they are what :func:`evaluate` returns for that state and flags. With ``final`` the
    derivative and diagnostics of the end state at time ``t_fin`` (sea sampled exactly, flags
    untouched, as :func:`evaluate`) go to ``fin_xdot`` and ``fin_diag``; ``n_steps = 0`` with
    ``final`` is :func:`evaluate`.
    """
    nx = x.shape[0]
    ns = model.strip.shape[0]
    ks = np.empty((5, nx))
    xs = np.empty(nx)
    work = np.empty(2 * ns + N_FIXED_WORK)
    diag = np.empty(N_FIXED_DIAG + 2 * ns)
    n_pts = ns + 3 + model.hull.shape[0]
    hold = np.zeros((n_pts, N_SB))
    ln = line_scratch(sea, i, n_pts)
    use_lines = sea.mode == MODE_COMPONENTS and sea.amp.shape[1] >= _FAST_ROW_MIN and lines.rows[0, 0] > 0
    ctx = np.zeros(N_CTX)
    ctx[CTX_KMAX] = ln[LN_NOW][CTX_KMAX]  # k_max of the rows' sampler
    h = 0.5 * dt
    # one call site for the derivative kernel (one compiled body, called): stages 0-3, stage 0
    # again if a flag changed, (held sea, recording) stage 4 = the diagnostics at the step start with the
    # sea sampled, and (``final``, after the last step) stage 5 = the end-state evaluation
    for s in range(n_steps + 1):
        last = s == n_steps
        if last and not final:
            break
        t = t0 + s * dt
        if not last and held and (s == 0 or not hold_call):
            hold_context(x, t, dt * n_steps if hold_call else dt, ctx)
            for j in range(n_pts):
                hold[j, SB_FLAG] = 0.0
        stage = 5 if last else 0
        checked = False
        while True:
            if stage == 5:  # end-state evaluation: derivative into fin_xdot, diagnostics into fin_diag
                for j in range(nx):
                    xs[j] = x[j]
                ts = t_fin
                full = True
                hs = False
                ox = fin_xdot
                od = fin_diag
            elif stage == 0 or stage == 4:
                for j in range(nx):
                    xs[j] = x[j]
                ts = t
                full = record if stage == 4 or not held else False
                hs = held and stage == 0
                ox = ks[stage]
                od = diag
            else:
                c = h if stage < 3 else dt
                for j in range(nx):
                    xs[j] = x[j] + c * ks[stage - 1, j]
                ts = t + c
                full = False
                hs = held
                ox = ks[stage]
                od = diag
            derivative_kernel(model, sea, i, ts, xs, u, aux, zb, ox, work, od, full, hs, hold, ctx, lines, ln,
                              use_lines)
            if stage == 5:
                break
            if stage == 0:
                if not checked:
                    checked = True
                    if update_flags(model, x, u, aux, work):
                        continue
                if record:
                    if held:
                        stage = 4
                        continue
                    _record(rec_x, rec_aux, rec_diag, s, x, aux, diag)
            elif stage == 4:
                _record(rec_x, rec_aux, rec_diag, s, x, aux, diag)
                stage = 1
                continue
            stage += 1
            if stage == 4:
                break
        if last:
            break
        for j in range(nx):
            x[j] = x[j] + (dt / 6.0) * (ks[0, j] + 2.0 * ks[1, j] + 2.0 * ks[2, j] + ks[3, j])


@njit(inline="always")
def _record(rec_x, rec_aux, rec_diag, s, x, aux, diag):
    """Row s of the records (element loops: a slice assignment compiles numba's shape-error formatting)."""
    for j in range(x.shape[0]):
        rec_x[s, j] = x[j]
    for j in range(aux.shape[0]):
        rec_aux[s, j] = aux[j]
    for j in range(diag.shape[0]):
        rec_diag[s, j] = diag[j]


@njit(cache=True, nogil=True)
def _advance_serial(model, sea, x, u, aux, t, dt, n_steps, zb, rec_x, rec_aux, rec_diag, record, held, final,
                    t_fin, fin_xdot, fin_diag, lines, hold_call):
    for i in range(x.shape[0]):
        advance_one(model, sea, i, x[i], u[i], aux[i], t[i], dt, n_steps, zb[i], rec_x[i], rec_aux[i],
                    rec_diag[i], record, held, final, t_fin[i], fin_xdot[i], fin_diag[i], lines, hold_call)


@njit(cache=True, nogil=True)
def _advance_flat(m, s, ln, x, u, aux, t, dt, n_steps, zb, rec_x, rec_aux, rec_diag, record, held, final, t_fin,
                  fin_xdot, fin_diag, hold_call):
    """:func:`_advance_serial` (its own loop: one wrapper to compile) on plain tuples of the model, sea, lines.

    Numba types a plain tuple of arrays in C but a NamedTuple through Python (~5 us per call for the
    three), so the Python side passes ``tuple(model)`` etc. and they are rebuilt here.
    """
    model, sea, lines = CraftModel(*m), SeaView(*s), LineSet(*ln)
    for i in range(x.shape[0]):
        advance_one(model, sea, i, x[i], u[i], aux[i], t[i], dt, n_steps, zb[i], rec_x[i], rec_aux[i],
                    rec_diag[i], record, held, final, t_fin[i], fin_xdot[i], fin_diag[i], lines, hold_call)


def _run(model, sea, x, u, aux, tt, dt, n_steps, zb, rec_x, rec_aux, rec_diag, record, parallel, held=False,
         final=False, t_fin=None, fin_xdot=None, fin_diag=None, hold_call=False) -> None:
    """Run the kernel on all craft, split into one contiguous chunk per core for n >= 16."""
    n = x.shape[0]
    if t_fin is None:
        t_fin = tt
        fin_xdot = fin_diag = np.empty((n, 0))
    if _runs_serial(n, parallel):
        m, ln = _flat_model(model)
        _advance_flat(m, _flat_sea(sea), ln, x, u, aux, tt, dt, n_steps, zb, rec_x, rec_aux, rec_diag, record, held,
                      final, t_fin, fin_xdot, fin_diag, hold_call)
        return
    lines = point_lines(model)
    workers = min(_CPUS, n)
    edges = np.linspace(0, n, workers + 1).astype(int)

    def chunk(a: int, b: int) -> None:
        _advance_serial(model, _slice_view(sea, a, b), x[a:b], u[a:b], aux[a:b], tt[a:b], dt, n_steps, zb[a:b],
                        rec_x[a:b], rec_aux[a:b], rec_diag[a:b], record, held, final, t_fin[a:b], fin_xdot[a:b],
                        fin_diag[a:b], lines, hold_call)

    pool = _POOL.get(workers)
    futures = [pool.submit(chunk, int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]
    for f in futures:
        f.result()


_FLAT_MODELS = IdentityMemo("sim.core._FLAT_MODELS", 16)
"""model -> (tuple(model), tuple(point_lines(model))) for :func:`_advance_flat`.

Owner: this module. Lifetime: until 16 other models have been flown since, or
:func:`~hydrofoil_env.caches.clear_caches`; an entry keeps its model alive. The tuples hold the
model's own arrays, so in-place changes to them are seen."""
_FLAT_SEAS = IdentityMemo("sim.core._FLAT_SEAS", 4)
"""sea view -> tuple(view) for :func:`_advance_flat` (a view is immutable).

Owner: this module. Lifetime: the last 4 views flown (views can be large, n x N components, and
an entry keeps its view alive), or until :func:`~hydrofoil_env.caches.clear_caches`."""


def _flat_model(model: CraftModel) -> tuple[tuple, tuple]:
    """(tuple(model), tuple(point_lines(model))) for :func:`_advance_flat`, cached per model object."""
    hit = _FLAT_MODELS.lookup(model)
    if hit is None:
        hit = _FLAT_MODELS.store((model,), (tuple(model), tuple(point_lines(model))))
    return hit


def _flat_sea(sea: SeaView) -> tuple:
    """tuple(sea) for :func:`_advance_flat`, cached for the last few view objects."""
    hit = _FLAT_SEAS.lookup(sea)
    if hit is None:
        hit = _FLAT_SEAS.store((sea,), tuple(sea))
    return hit


def _runs_serial(n: int, parallel: bool | None = None) -> bool:
    """Whether the core runs n craft in the calling thread (``parallel`` as :func:`advance`; default n < 16)."""
    if parallel is None:
        parallel = n >= 16
    return not parallel or min(_CPUS, n) < 2


class _CorePool:
    """The core's one persistent thread pool for the chunks of a batch (thread start-up is ~0.1 ms per call).

    Owner: this module (``_POOL``). Lifetime: the process; grown to the largest worker count asked
    for, forgotten in a forked child (its threads do not exist there), shut down by
    :func:`~hydrofoil_env.caches.clear_caches` (not while another thread runs the core).
    """

    def __init__(self) -> None:
        self._executor: ThreadPoolExecutor | None = None
        self._workers = 0
        register(self)

    def get(self, workers: int) -> ThreadPoolExecutor:
        """A pool of at least ``workers`` threads (a smaller one is shut down and replaced)."""
        if self._executor is None or self._workers < workers:
            self.clear()
            self._executor = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="hydrofoil-core")
            self._workers = workers
        return self._executor

    def clear(self) -> None:
        """Shut the pool down (running chunks finish)."""
        if self._executor is not None:
            self._executor.shutdown(wait=False)
        self.forget()

    def forget(self) -> None:
        """Drop the pool without shutting it down (after a fork)."""
        self._executor, self._workers = None, 0


_POOL = _CorePool()
os.register_at_fork(after_in_child=_POOL.forget)


def _writeable(sea: SeaView) -> SeaView:
    """The view with read-only or non-contiguous fields copied.

    Numba types such arrays differently, so they would compile the whole core a second time.
    """
    if all(not isinstance(f, np.ndarray) or (f.flags.writeable and f.flags.c_contiguous and f.dtype == float)
           for f in sea):
        return sea
    return SeaView(*(np.array(f, dtype=float, order="C") if isinstance(f, np.ndarray) else f for f in sea))


def _slice_view(sea: SeaView, a: int, b: int) -> SeaView:
    """The view of craft a..b-1 (C-contiguous row slices, same numba types)."""
    return SeaView(*(f[a:b] if isinstance(f, np.ndarray) else f for f in sea))


def sea_bound(sea: SeaView) -> np.ndarray:
    """Upper bound of the surface elevation per craft [m] (sum of amplitudes, or table maximum)."""
    if sea.mode == MODE_COMPONENTS:
        return np.abs(sea.amp).sum(axis=1) + 1e-9
    return np.abs(sea.table[:, :, 0]).max(axis=1) + 1e-9


def _check_sea(sea: SeaView, n: int) -> None:
    if not isinstance(sea, SeaView):
        raise ValueError(f"sea must be a SeaView (use the sea's core_view()), got {type(sea).__name__}")
    if sea.amp.shape[0] != n or sea.table.shape[0] != n:
        raise ValueError(f"sea view is for {sea.amp.shape[0]} craft, the state for {n}")


def _times(t: float | np.ndarray, n: int) -> np.ndarray:
    if isinstance(t, np.ndarray) and t.shape == (n,) and t.dtype == np.float64:
        tt = t.copy()  # fast path (the env's per-row times): same values as the general one
    else:
        tt = np.array(np.broadcast_to(np.asarray(t, dtype=float), (n,)), dtype=float, order="C")
    if not np.isfinite(tt).all():
        raise ValueError(f"t must be finite, got {t!r}")
    return tt


SEA_SAMPLINGS = ("stage", "step", "call")
"""Sea sampling of the RK4 step: ``"stage"`` samples the sea at every stage's time and point
positions (exact forcing, RK4 stays 4th order); ``"step"`` samples it once per step, at the midpoint
time t + dt/2 and the point positions predicted from the step-start state (x_p + v_p dt/2), and
holds it for the four stages while the body kinematics stay exact per stage (submergence =
z_point(stage) + zeta_held): 4x fewer sea samples, forcing error O(dt^2). ``"call"`` is ``"step"``
with one sample held over all n steps of an :func:`advance` call (midpoint t + n dt / 2, positions
x_p + v_p n dt / 2): the env's 20 Hz agent step; forcing error O((n dt)^2). Accuracy of ``"call"``
with two 0.025-s steps (``benchmarks/physics_dt_accuracy.py --samplings step call``, ACS, 40 kn,
upper sea state 4, 3 seeds x 120 s, against dt = 0.005 s ``"stage"``): RMS steering-station
acceleration +1.08 % head sea, +1.07 % 30 deg bow sea (``"step"``: +0.31 %, +0.34 %); RMS pitch
-0.03 %, RMS bow-height error -0.2 %."""


def _held(sea_sampling: str) -> tuple[bool, bool]:
    """(held, hold_call) of a ``sea_sampling``; ValueError for an unknown one."""
    if sea_sampling == "stage":
        return False, False
    if sea_sampling == "step":
        return True, False
    if sea_sampling == "call":
        return True, True
    raise ValueError(f"sea_sampling must be one of {SEA_SAMPLINGS}, got {sea_sampling!r}")


class Records(NamedTuple):
    """Per-step records of :func:`advance` with ``record``: row s is the start of step s (time t + s dt)."""

    x: np.ndarray  # (n, n_steps, NX) state
    aux: np.ndarray  # (n, n_steps, NA) flags
    diag: np.ndarray  # (n, n_steps, ND) diagnostics (sea sampled at that instant, as evaluate)


class Advanced(NamedTuple):
    """What :func:`advance` returns, whatever its flags: the fields not asked for are ``None``."""

    state: CoreState  # the new state of the n craft
    records: Records | None  # with ``record``
    final_diag: np.ndarray | None  # with ``final_diag``: (n, ND) diagnostics of the end state


def advance(model: CraftModel, state: CoreState, command: np.ndarray, sea: SeaView, t: float | np.ndarray,
            dt: float, n_steps: int, *, record: bool = False, zeta_bound: np.ndarray | None = None,
            parallel: bool | None = None, validate: bool = True, sea_sampling: str = "stage",
            final_diag: bool = False, t_final: float | np.ndarray | None = None) -> Advanced:
    """Advance n craft by ``n_steps`` fixed RK4 steps with the command held.

    Args:
        model: The craft model.
        state: State of n craft (not modified).
        command: (5,) or (n, 5) command: actuator commands [rad] and throttle [0, 1].
        sea: The sea view for n craft.
        t: Start time [s] (scalar or (n,)).
        dt: Physics step [s].
        n_steps: Number of steps (>= 0).
        record: Also return the per-step :class:`Records` (x, aux, diag) at the start of each step
            (the diagnostics always with the sea sampled at that instant, as :func:`evaluate`).
        zeta_bound: Optional precomputed :func:`sea_bound` (saves work when called repeatedly).
        parallel: Split the batch over the cores in threads (default: n >= 16).
        validate: Check state and command (cheap; turn off only in trusted inner loops).
        sea_sampling: ``"stage"`` (default, exact sea at every RK4 stage), ``"step"`` (sea sampled
            once per step and held) or ``"call"`` (once per call), see :data:`SEA_SAMPLINGS`.
        final_diag: Also return the diagnostics (n, ND) of the end state, from the same kernel call;
            equal to ``evaluate(model, new_state, command, sea, t_final)[1]``.
        t_final: Time of the end-state diagnostics [s] (scalar or (n,); default ``t + n_steps dt``).

    Returns:
        :class:`Advanced` ``(state, records, final_diag)``: the new :class:`CoreState`, the
        :class:`Records` if ``record`` (else ``None``) and the end-state diagnostics if
        ``final_diag`` (else ``None``).
    """
    held, hold_call = _held(sea_sampling)
    if validate:
        state = validate_state(model, state)
        n = state.x.shape[0]
        u = validate_command(command, n)
        _check_sea(sea, n)
        check_range("dt", dt, 0.0, 1.0, lo_open=True, unit="s")
        if not isinstance(n_steps, (int, np.integer)) or n_steps < 0:
            raise ValueError(f"n_steps must be a non-negative integer, got {n_steps!r}")
        x = state.x.copy()
        aux = state.aux.copy()
    else:
        n = state.x.shape[0]
        u = np.array(np.broadcast_to(np.asarray(command, dtype=float), (n, 5)), dtype=float, order="C")
        x = state.x.copy()
        aux = state.aux.copy()
    tt = _times(t, n)
    sea = _writeable(sea)
    zb = sea_bound(sea) if zeta_bound is None else np.array(zeta_bound, dtype=float, order="C")
    lay = layout(model)
    m = int(n_steps) if record else 0
    rec_x = np.empty((n, m, lay.n_state))
    rec_aux = np.empty((n, m, lay.n_aux))
    rec_diag = np.empty((n, m, lay.n_diag))
    fin_diag = None
    if final_diag:
        t_fin = tt + int(n_steps) * float(dt) if t_final is None else _times(t_final, n)
        fin_xdot = np.empty((n, lay.n_state))
        fin_diag = np.empty((n, lay.n_diag))
        _run(model, sea, x, u, aux, tt, float(dt), int(n_steps), zb, rec_x, rec_aux, rec_diag, bool(record),
             parallel, held, True, t_fin, fin_xdot, fin_diag, hold_call)
    else:
        _run(model, sea, x, u, aux, tt, float(dt), int(n_steps), zb, rec_x, rec_aux, rec_diag, bool(record),
             parallel, held, hold_call=hold_call)
    return Advanced(CoreState(x, aux), Records(rec_x, rec_aux, rec_diag) if record else None, fin_diag)


def advance_final(model: CraftModel, x: np.ndarray, aux: np.ndarray, u: np.ndarray, sea: SeaView, t: np.ndarray,
                  dt: float, n_steps: int, zeta_bound: np.ndarray, t_final: np.ndarray, *,
                  sea_sampling: str = "step") -> np.ndarray:
    """Trusted in-place form of ``advance(..., validate=False, final_diag=True)`` for inner loops.

    The caller guarantees what :func:`advance` would check or copy: ``x`` (n, NX), ``aux`` (n, NA),
    ``u`` (n, 5), ``t``, ``t_final`` and ``zeta_bound`` (n,) are C-contiguous float64 and finite,
    and ``sea`` is a C-contiguous writeable view for n craft. ``x`` and ``aux`` are advanced in
    place (the same kernel call as ``advance``, so the results are bit-identical to it).

    Returns:
        (n, ND) diagnostics of the end state at ``t_final``.
    """
    n = x.shape[0]
    fin_xdot = np.empty((n, x.shape[1]))
    fin_diag = np.empty((n, n_diag(model.strip.shape[0])))  # (layout() costs ~0.5 us per call)
    e = np.empty((n, 0, 0))
    held, hold_call = _held(sea_sampling)
    _run(model, sea, x, u, aux, t, float(dt), int(n_steps), zeta_bound, e, e, e, False, None, held, True, t_final,
         fin_xdot, fin_diag, hold_call)
    return fin_diag


def step(model: CraftModel, state: CoreState, command: np.ndarray, sea: SeaView, t: float | np.ndarray,
         dt: float, *, sea_sampling: str = "stage") -> CoreState:
    """One RK4 step of n craft (see :func:`advance`): the new state."""
    return advance(model, state, command, sea, t, dt, 1, sea_sampling=sea_sampling).state


def evaluate(model: CraftModel, state: CoreState, command: np.ndarray, sea: SeaView,
             t: float | np.ndarray = 0.0, *, zeta_bound: np.ndarray | None = None):
    """State derivative and diagnostics (forces, sensors, submergence) of n craft at one instant.

    The sea is sampled at t and the state's points (there is no step to hold it over).

    Returns:
        (xdot (n, NX), diag (n, ND)).
    """
    state = validate_state(model, state)
    n = state.x.shape[0]
    u = validate_command(command, n)
    _check_sea(sea, n)
    sea = _writeable(sea)
    lay = layout(model)
    xdot = np.zeros((n, lay.n_state))
    diag = np.zeros((n, lay.n_diag))
    zb = sea_bound(sea) if zeta_bound is None else np.array(zeta_bound, dtype=float, order="C")
    e = np.empty((n, 0, 0))
    tt = _times(t, n)
    _run(model, sea, state.x.copy(), u, state.aux.copy(), tt, 0.0, 0, zb, e, e, e, False, None, False, True, tt,
         xdot, diag)
    return xdot, diag
