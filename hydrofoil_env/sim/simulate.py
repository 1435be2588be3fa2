"""``simulate(...)``: fly n craft for a duration and return a :class:`Trajectory` (no Gymnasium needed)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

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
    N_CMD,
    N_SENS,
)
from ..craft.model import S_Y, CraftModel, build_model
from ..craft.params import CraftParams
from ..craft.sensor_noise import draw_noise_keys
from ..craft.sensors import SensorFilter, sensor_index
from ..sea.core_view import SeaView, with_ramp
from ..validation import check_choice, check_range
from .core import PHYSICS_DT, SEA_SAMPLINGS, advance, evaluate, sea_bound
from .state import CoreState, layout, validate_command, validate_state
from .trim import TrimResult, trim

__all__ = ["Trajectory", "simulate"]

CommandFn = Callable[[float, np.ndarray, CoreState], np.ndarray]


@dataclass(frozen=True, slots=True, kw_only=True)
class Trajectory:
    """Time series of n craft at T = n_steps + 1 instants (the start of every step and the end).

    Attributes:
        t: (T,) time [s].
        x: (n, T, NX) full state (``sim.state`` layout).
        command: (n, T, 5) command held from each instant [rad, -].
        sensors: (n, T, 11) clean sensor readings (``SENSOR_NAMES``) [SI].
        measured: (n, T, 11) readings with seeded noise and lag (= ``sensors`` without them).
        tau_foil, tau_strut, tau_hull, tau_other: (n, T, 6) force/moment about the CG [N, N m]
            from foils, struts, hull contact, thrust + air.
        thrust: (n, T) waterjet thrust [N].
        strip_depth: (n, T, NS) strip submergence under the local surface [m].
        strip_cl: (n, T, NS) strip lift coefficient [-].
        foil_depth: (n, T, 3) mean submergence of each foil's strips [m].
        foil_min_depth: (n, T, 3) smallest strip submergence of each foil [m].
        strut_wetted: (n, T, 3) strut wetted depth [m].
        strut_side_force: (n, T, 3) strut side force [N].
        keel_clearance: (n, T) smallest keel height above the local surface [m] (< 0 = contact).
        broached: (n, T, 3) foil has a strip out of the water.
        hull_contact: (n, T) keel touching the water.
        saturated: (n, T, 4) actuator at a rate or position limit.
        strip_ventilated: (n, T, NS) strip ventilation flag.
        strut_ventilated: (n, T, 3) strut ventilation flag.
        broach_events: (n, 3) number of broach onsets per foil.
        hull_contact_events: (n,) number of hull-contact onsets.
        strut_vent_events: (n, 3) number of strut ventilation onsets.
        strip_vent_events: (n, 3) number of strip ventilation onsets per foil.
        saturated_steps: (n, 4) number of steps each actuator was saturated.
        strip_y: (NS,) spanwise strip positions [m]; strip_foil: (NS,) foil index of each strip.
        final_state: State after the last step.
        dt: Physics step [s].
    """

    t: np.ndarray
    x: np.ndarray
    command: np.ndarray
    sensors: np.ndarray
    measured: np.ndarray
    tau_foil: np.ndarray
    tau_strut: np.ndarray
    tau_hull: np.ndarray
    tau_other: np.ndarray
    thrust: np.ndarray
    strip_depth: np.ndarray
    strip_cl: np.ndarray
    foil_depth: np.ndarray
    foil_min_depth: np.ndarray
    strut_wetted: np.ndarray
    strut_side_force: np.ndarray
    keel_clearance: np.ndarray
    broached: np.ndarray
    hull_contact: np.ndarray
    saturated: np.ndarray
    strip_ventilated: np.ndarray
    strut_ventilated: np.ndarray
    broach_events: np.ndarray
    hull_contact_events: np.ndarray
    strut_vent_events: np.ndarray
    strip_vent_events: np.ndarray
    saturated_steps: np.ndarray
    strip_y: np.ndarray
    strip_foil: np.ndarray
    final_state: CoreState
    dt: float

    @property
    def eta(self) -> np.ndarray:
        """(n, T, 6) [x, y, z, phi, theta, psi] [m, rad]."""
        return self.x[:, :, 0:6]

    @property
    def nu(self) -> np.ndarray:
        """(n, T, 6) [u, v, w, p, q, r] [m/s, rad/s]."""
        return self.x[:, :, 6:12]

    @property
    def delta(self) -> np.ndarray:
        """(n, T, 4) actuator positions [rad]."""
        return self.x[:, :, 12:16]

    def sensor(self, name: str, *, measured: bool = False) -> np.ndarray:
        """(n, T) series of sensor ``name`` (see ``SENSOR_NAMES``)."""
        j = sensor_index(name)
        return (self.measured if measured else self.sensors)[:, :, j]


def _resolve_sea(sea: object, t_end: float) -> SeaView:
    if isinstance(sea, SeaView):
        return sea
    if hasattr(sea, "core_view_until"):
        return sea.core_view_until(t_end)  # type: ignore[no-any-return,attr-defined]
    if hasattr(sea, "core_view"):
        return sea.core_view()  # type: ignore[no-any-return,attr-defined]
    raise ValueError(f"sea must be a SeaView or have core_view()/core_view_until(), got {type(sea).__name__}")


def _noise_keys(rng: np.random.Generator | None, noise_key: int | np.ndarray | None, n: int) -> np.ndarray | None:
    """(n,) uint64 sensor-noise keys from ``rng`` or ``noise_key`` (validated), or None (no noise)."""
    if noise_key is None:
        if rng is None:
            return None
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator or None, got {type(rng).__name__}")
        return draw_noise_keys(rng, n)
    if rng is not None:
        raise ValueError("give rng or noise_key, not both")
    k = np.asarray(noise_key)
    if k.dtype.kind not in "iu" or k.ndim > 1 or (k.ndim == 1 and k.shape[0] != n):
        raise ValueError(f"noise_key must be an integer or {n} integers (one per craft), got {noise_key!r}")
    if (k < 0).any():
        raise ValueError(f"noise_key must be in [0, 2^64), got {noise_key!r}")
    return np.broadcast_to(k.astype(np.uint64), (n,)).copy()


def simulate(craft: CraftParams | CraftModel, sea: object, command: np.ndarray | CommandFn | None,
             duration: float, dt: float = PHYSICS_DT, *, initial: CoreState | TrimResult | None = None,
             t0: float = 0.0, control_dt: float | None = None, rng: np.random.Generator | None = None,
             noise_key: int | np.ndarray | None = None, parallel: bool | None = None,
             sea_sampling: str = "step", sea_ramp_s: float | None = None) -> Trajectory:
    """Fly n craft through a sea and record everything.

    Args:
        craft: Parameters or a built model.
        sea: A :class:`SeaView` or a sea object with ``core_view_until(t_end)`` / ``core_view()``;
            its n sets the batch size.
        command: (5,) or (n, 5) held command; (n_steps, 5) or (n_steps, n, 5) schedule (one row per
            physics step); a callable ``command(t, measured_sensors (n, 11), state) -> (n, 5)``
            called every ``control_dt``; or ``None`` = the trim command of ``initial``.
        duration: Simulated time [s] (rounded to whole steps).
        dt: Physics step [s] (default :data:`~hydrofoil_env.sim.core.PHYSICS_DT`).
        initial: Start state (n = 1 broadcast to the sea's n); default: trim at design speed/depth.
        t0: Start time [s].
        control_dt: Controller period [s] for a callable command (default ``dt``; rounded to steps).
        rng: Seeded generator the rows' sensor-noise keys are drawn from (one draw per craft, as the
            environment draws its key at a reset); ``None`` and no ``noise_key`` = no noise.
        noise_key: The rows' sensor-noise keys instead of ``rng``: an int for all craft or (n,) ints
            in [0, 2^64) (the environment's ``batch.noise_key`` reproduces its noise exactly; the
            noise model is :mod:`~hydrofoil_env.craft.sensor_noise`, sample k = the k-th measurement).
        parallel: Passed to :func:`~hydrofoil_env.sim.core.advance`.
        sea_sampling: ``"step"`` (default: the sea sampled once per RK4 step and held, 4x fewer sea
            samples in the integration; the paper case differs from ``"stage"`` by < 0.1 % of the RMS
            motions) or ``"stage"`` (exact sea at every RK4 stage, 4th order); see
            :data:`~hydrofoil_env.sim.core.SEA_SAMPLINGS`. The recorded sensors and diagnostics are
            evaluated with the sea at each instant either way.
        sea_ramp_s: Ramp the sea in from calm over this many seconds from ``t0``
            (:func:`~hydrofoil_env.sea.core_view.ramp_factor`; 0 = the full sea from the start);
            ``None`` keeps the ramp of the sea's view (none unless it was given one).

    Returns:
        The :class:`Trajectory`.
    """
    model = craft if isinstance(craft, CraftModel) else build_model(craft)
    check_choice("sea_sampling", sea_sampling, SEA_SAMPLINGS)
    check_range("duration", duration, 0.0, 1e6, unit="s")
    check_range("dt", dt, 0.0, 1.0, lo_open=True, unit="s")
    t0 = check_range("t0", t0)
    n_steps = int(round(duration / dt))
    view = _resolve_sea(sea, t0 + n_steps * dt + dt)
    if sea_ramp_s is not None:
        view = with_ramp(view, sea_ramp_s, t0)
    n = view.amp.shape[0]
    tr = None
    if initial is None:
        tr = trim(model)
        initial = tr
    if isinstance(initial, TrimResult):
        tr = initial
        initial = initial.state
    st = validate_state(model, initial)
    if st.x.shape[0] == 1 and n > 1:
        st = CoreState(np.repeat(st.x, n, axis=0), np.repeat(st.aux, n, axis=0))
    if st.x.shape[0] != n:
        raise ValueError(f"initial state has {st.x.shape[0]} craft, the sea {n}")
    if command is None:
        if tr is None:
            raise ValueError("command=None needs initial=None or a TrimResult (to hold its trim command)")
        command = tr.command
    zb = sea_bound(view)
    lay = layout(model)
    T = n_steps + 1
    xs = np.empty((n, T, lay.n_state))
    auxs = np.empty((n, T, lay.n_aux))
    diags = np.empty((n, T, lay.n_diag))
    cmds = np.empty((n, T, N_CMD))
    filt = SensorFilter(model, _noise_keys(rng, noise_key, n), dt)
    measured = np.empty((n, T, N_SENS))

    u_last = validate_command(tr.command if tr is not None else np.array([0, 0, 0, 0, 0.5]), n)

    def run(k0: int, k1: int, u: np.ndarray) -> None:
        nonlocal st, u_last
        u_last = u
        if k1 <= k0:
            return
        st, rec, _ = advance(model, st, u, view, t0 + k0 * dt, dt, k1 - k0, record=True, zeta_bound=zb,
                             parallel=parallel, validate=False, sea_sampling=sea_sampling)
        xs[:, k0:k1] = rec.x
        auxs[:, k0:k1] = rec.aux
        diags[:, k0:k1] = rec.diag
        cmds[:, k0:k1] = u[:, None, :]

    live = callable(command)
    if live:
        every = max(1, int(round((control_dt or dt) / dt)))
        for k0 in range(0, n_steps, every):
            k1 = min(k0 + every, n_steps)
            _, d0 = evaluate(model, st, u_last, view, t0 + k0 * dt, zeta_bound=zb)
            meas = filt(d0[:, D_SENS:D_SENS + N_SENS])
            measured[:, k0:k1] = meas[:, None, :]
            run(k0, k1, validate_command(command(t0 + k0 * dt, meas, st), n))  # type: ignore[operator]
    else:
        c = np.asarray(command, dtype=float)
        if c.ndim == 3 or (c.ndim == 2 and c.shape[0] == n_steps and c.shape[0] != n and n_steps > 0):
            sched = c if c.ndim == 3 else np.repeat(c[:, None, :], n, axis=1)
            if sched.shape[0] != n_steps:
                raise ValueError(f"command schedule must have {n_steps} rows (one per step), got {sched.shape[0]}")
            for k in range(n_steps):
                run(k, k + 1, validate_command(sched[k], n))
        else:
            u0 = validate_command(c, n)
            run(0, n_steps, u0)
            u_last = u0
    _, dfin = evaluate(model, st, u_last, view, t0 + n_steps * dt, zeta_bound=zb)
    xs[:, n_steps] = st.x
    auxs[:, n_steps] = st.aux
    diags[:, n_steps] = dfin
    cmds[:, n_steps] = u_last
    if live:
        measured[:, n_steps] = filt(dfin[:, D_SENS:D_SENS + N_SENS])
    else:
        for k in range(T):
            measured[:, k] = filt(diags[:, k, D_SENS:D_SENS + N_SENS])

    ns = lay.n_strips
    hs = diags[:, :, D_STRIP_H:D_STRIP_H + ns]
    foil = model.foil_of_strip.astype(int)
    fdepth = np.stack([hs[:, :, foil == k].mean(axis=2) for k in range(3)], axis=2)
    fmin = np.stack([hs[:, :, foil == k].min(axis=2) for k in range(3)], axis=2)
    fin = st.aux
    return Trajectory(
        t=t0 + dt * np.arange(T),
        x=xs,
        command=cmds,
        sensors=diags[:, :, D_SENS:D_SENS + N_SENS].copy(),
        measured=measured,
        tau_foil=diags[:, :, D_TAU_FOIL:D_TAU_FOIL + 6].copy(),
        tau_strut=diags[:, :, D_TAU_STRUT:D_TAU_STRUT + 6].copy(),
        tau_hull=diags[:, :, D_TAU_HULL:D_TAU_HULL + 6].copy(),
        tau_other=diags[:, :, D_TAU_OTHER:D_TAU_OTHER + 6].copy(),
        thrust=diags[:, :, D_THRUST].copy(),
        strip_depth=hs.copy(),
        strip_cl=diags[:, :, D_STRIP_H + ns:D_STRIP_H + 2 * ns].copy(),
        foil_depth=fdepth,
        foil_min_depth=fmin,
        strut_wetted=diags[:, :, D_STRUT_HWET:D_STRUT_HWET + 3].copy(),
        strut_side_force=diags[:, :, D_STRUT_Y:D_STRUT_Y + 3].copy(),
        keel_clearance=diags[:, :, D_KEEL_CLEAR].copy(),
        broached=auxs[:, :, A_BROACH_NOW:A_BROACH_NOW + 3] > 0.5,
        hull_contact=auxs[:, :, A_HULL_NOW] > 0.5,
        saturated=auxs[:, :, A_SAT_NOW:A_SAT_NOW + 4] > 0.5,
        strip_ventilated=auxs[:, :, A_STRIP_VENT:A_STRIP_VENT + ns] > 0.5,
        strut_ventilated=auxs[:, :, A_STRUT_VENT:A_STRUT_VENT + 3] > 0.5,
        broach_events=fin[:, A_BROACH_COUNT:A_BROACH_COUNT + 3].astype(int),
        hull_contact_events=fin[:, A_HULL_COUNT].astype(int),
        strut_vent_events=fin[:, A_STRUT_VENT_COUNT:A_STRUT_VENT_COUNT + 3].astype(int),
        strip_vent_events=fin[:, A_STRIP_VENT_COUNT:A_STRIP_VENT_COUNT + 3].astype(int),
        saturated_steps=fin[:, A_SAT_COUNT:A_SAT_COUNT + 4].astype(int),
        strip_y=model.strip[:, S_Y].copy(),
        strip_foil=foil,
        final_state=st,
        dt=float(dt),
    )

