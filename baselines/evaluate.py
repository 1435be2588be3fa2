"""One evaluation function for every controller: ``acs``, ``none`` (trim held) and a saved SB3 model.

:func:`evaluate` builds the sea (:func:`hydrofoil_env.sea.factory.make_sea`), trims the craft at
the requested speed, wraps the controller as ``simulate``'s command callable (a policy with the SB3
``predict`` protocol, called every ``control_dt`` = 0.05 s with the measured sensors), flies it
with :func:`hydrofoil_env.sim.simulate` and reduces the trajectory to the metrics of
:data:`METRIC_KEYS` with the signal tools of :mod:`hydrofoil_env.analysis.metrics`.

Timing: the ACS runs at a fixed 20 Hz (``control_dt = 0.05 s``), the environment's default agent
rate, so the environment's residual mode with a zero action reproduces ``--controller acs``.

Each run starts at calm-water trim with the sea ramped in over ``sea_ramp_s`` (default 5 s,
:data:`~hydrofoil_env.sea.core_view.SEA_RAMP_S`, as the env's episodes), so no run is decided at t = 0.
Statistics are taken from ``warmup`` to the end of foilborne flight (default warm-up 10 s, so the start from calm
trim and the ramp do not enter). Peak frequencies are those of the Welch spectra (60 s Hann segments) of the
recorded series, i.e. in the encounter domain.

A run ends where the Gymnasium environment would end the episode: the one crash rule of
:mod:`hydrofoil_env.sim.termination` (capsize: |roll| > 30 deg or |pitch - trim| > 15 deg; hull slam:
keel more than 0.5 m under the surface or hull force above the weight; flight lost: speed below 60 %
of the set-point or a foil's mean submergence below -0.25 m; or a non-finite state). Each run records
``terminated``, ``terminated_at_s``, ``termination_cause`` and ``foilborne_s``, and every statistic,
event count and peak covers the foilborne time only (warm-up to the crash): a crashed craft is a
crash, not a ride. A brief keel touch on a crest counts in ``hull_contacts`` but does not end a run.

Sensors: the one sensor model of the env (:mod:`hydrofoil_env.craft.sensor_noise`, counter-based
noise keyed per run; the key is drawn from the seed's noise stream as the env draws it at a reset),
so a craft with noisy sensors is measured here as in training (REF-70's defaults are noise-free).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hydrofoil_env.analysis.metrics import msi_pct, peak_frequency_hz, rms
from hydrofoil_env.constants import DEG, FOOT, KNOT, G
from hydrofoil_env.control.acs import TUNINGS, AcsParams
from hydrofoil_env.control.design import acs_for_craft, designed_gains
from hydrofoil_env.craft.model import P_MASS, CraftModel, build_model, foil_terms
from hydrofoil_env.craft.params import CraftParams, hydro_record, ref70, with_hydro
from hydrofoil_env.craft.sensors import sensor_index, surface_under_bow_sensor
from hydrofoil_env.sea.core_view import SEA_RAMP_S
from hydrofoil_env.sea.factory import GENERATORS, make_sea, make_spectrum_from_selectors
from hydrofoil_env.sim.core import PHYSICS_DT, SEA_SAMPLINGS
from hydrofoil_env.sim.simulate import Trajectory, simulate
from hydrofoil_env.sim.termination import first_crash
from hydrofoil_env.sim.trim import trim
from hydrofoil_env.validation import check_choice, check_range

from .acs_policy import AcsPolicy, TrimPolicy

_BOW = sensor_index("bow_height")
__all__ = ["METRIC_KEYS", "EvalResult", "evaluate", "load_controller", "metrics_from_trajectory"]

METRIC_KEYS = (
    "controller", "acs_tuning", "sea", "spectrum", "sea_state", "hs_m", "wind_speed_kn", "heading_deg", "speed_kn",
    "duration_s", "seed", "rms_accel_steering_mps2", "rms_accel_steering_ftps2", "sig_accel_steering_g",
    "max_accel_steering_g", "accel_peak_hz", "rms_accel_fwd_mps2", "rms_accel_aft_mps2", "rms_pitch_deg",
    "pitch_peak_hz", "rms_roll_deg", "rms_heave_m", "rms_height_error_m", "broaches", "hull_contacts",
    "heading_change_deg", "surface_saturation_pct", "msi_2h_pct", "terminated", "terminated_at_s",
    "termination_cause", "foilborne_s",
)
"""Keys every run's JSON object carries (the issue's list)."""

CONTROLLERS = ("acs", "none")
"""Built-in controllers; anything else is taken as the path of a saved SB3 model."""

def _onsets(flags: np.ndarray) -> np.ndarray:
    """Rising edges of a (T, ...) bool record per column (the core's event counting)."""
    f = np.asarray(flags, dtype=bool)
    return (f[1:] & ~f[:-1]).sum(axis=0)


@dataclass(frozen=True, slots=True, kw_only=True)
class EvalResult:
    """One evaluated run.

    Attributes:
        metrics: The JSON-able metrics (:data:`METRIC_KEYS` and a few extras).
        trajectory: The recorded :class:`~hydrofoil_env.sim.simulate.Trajectory` (n = 1).
        bow_height_setpoint: ACS height set-point [m].
        warmup: Start of the statistics window [s].
        sea_elevation_bow: (T,) surface elevation under the bow sensor [m] (from the sensor and the pose).
    """

    metrics: dict[str, Any]
    trajectory: Trajectory
    bow_height_setpoint: float
    warmup: float
    sea_elevation_bow: np.ndarray = field(repr=False)


def load_controller(controller: str, model: CraftModel, *, tuning: str, tr, dt: float,
                    yaw_rate: float | Callable[[float], float], sb3_control: str = "direct",
                    residual_scale: float = 0.25, acs_params: AcsParams | None = None, heading: float = 0.0) -> Any:
    """A policy with the SB3 predict protocol for ``controller`` (``acs``, ``none`` or a model path).

    ``sb3_control`` and ``residual_scale`` say how a saved model's action is applied (as in its training env);
    ``acs_params`` replaces the named ACS tuning and ``heading`` [rad] is the wave heading the operator
    sets (``acs`` only).

    Raises:
        ValueError: for a path that does not exist.
        NotImplementedError: for an SB3 model (see the message).
    """
    if controller == "acs":
        return AcsPolicy(model, tuning=tuning, trim_result=tr, dt=dt, yaw_rate=yaw_rate, params=acs_params,
                         heading=heading)
    if controller == "none":
        return TrimPolicy(model, trim_result=tr)
    if not os.path.exists(controller) and not os.path.exists(controller + ".zip"):
        raise ValueError(f"controller must be one of {', '.join(CONTROLLERS)} or the path of a saved SB3 model, "
                         f"got {controller!r} (no such file)")
    from .sb3_policy import SB3SensorPolicy

    return SB3SensorPolicy(controller, model, tr, dt=dt, control=sb3_control, residual_scale=residual_scale,
                           acs_tuning=tuning, heading=heading)


def metrics_from_trajectory(trj: Trajectory, *, warmup: float, bow_height_setpoint: float,
                            speed_setpoint: float, mass_g: float, theta0: float | None = None) -> dict[str, Any]:
    """Seakeeping metrics of craft 0 of a trajectory over its foilborne time after ``warmup`` (module docstring).

    Args:
        theta0: Trim pitch [rad] of the crash rule (default: the recorded initial pitch).
    """
    dt = trj.dt
    k_crash, cause = first_crash(trj, theta0=float(trj.eta[0, 0, 4]) if theta0 is None else theta0,
                                 speed_set=speed_setpoint, weight=mass_g)
    k_end = trj.t.size if k_crash is None else k_crash  # first instant not counted
    foilborne = float(trj.t[k_end - 1 if k_crash is None else k_crash] - trj.t[0])  # until the crash instant
    end = {"terminated": k_crash is not None, "terminated_at_s": None if k_crash is None else float(trj.t[k_crash]),
           "termination_cause": cause, "foilborne_s": foilborne}
    k0 = int(round(warmup / dt))
    if k_crash is None:  # a short run: at least 64 samples
        k0 = min(k0, max(0, k_end - 64))
    if k_end - k0 < 64:  # crashed before the warm-up ended (or just after): no ride to take statistics of
        return {**{k: None for k in _STAT_KEYS}, "broaches": 0, "hull_contacts": 0, **end}
    s = trj.sensors[0, k0:k_end]
    az = s[:, 6]
    th = s[:, 1]
    azr = rms(az)
    f_acc = peak_frequency_hz(az, dt)
    psi = np.unwrap(trj.eta[0, :k_end, 5])
    return {
        "rms_accel_steering_mps2": azr,
        "rms_accel_steering_ftps2": azr / FOOT,
        "sig_accel_steering_g": 2.0 * azr / G,
        "max_accel_steering_g": float(np.abs(az - az.mean()).max()) / G,
        "accel_peak_hz": f_acc,
        "rms_accel_fwd_mps2": rms(s[:, 7]),
        "rms_accel_aft_mps2": rms(s[:, 8]),
        "rms_accel_cg_mps2": rms(s[:, 5]),
        "rms_pitch_deg": rms(th) / DEG,
        "pitch_peak_hz": peak_frequency_hz(th, dt),
        "mean_pitch_deg": float(th.mean()) / DEG,
        "rms_roll_deg": float(np.sqrt(np.mean(s[:, 0] ** 2))) / DEG,
        "rms_heave_m": rms(trj.eta[0, k0:k_end, 2]),
        "rms_height_error_m": float(np.sqrt(np.mean((s[:, 9] - bow_height_setpoint) ** 2))),
        "min_foil_depth_m": float(trj.foil_min_depth[0, k0:k_end].min()),
        "min_keel_clearance_m": float(trj.keel_clearance[0, k0:k_end].min()),
        "broaches": int(_onsets(trj.broached[0, :k_end]).sum()),
        "hull_contacts": int(_onsets(trj.hull_contact[0, :k_end])),
        "heading_change_deg": float(psi[-1] - psi[0]) / DEG,
        "surface_saturation_pct": 100.0 * float(trj.saturated[0, k0:k_end, :4].any(axis=1).mean()),
        "msi_2h_pct": msi_pct(azr, f_acc),
        "mean_speed_kn": float(trj.nu[0, k0:k_end, 0].mean()) / KNOT,
        **end,
    }


_STAT_KEYS = ("rms_accel_steering_mps2", "rms_accel_steering_ftps2", "sig_accel_steering_g", "max_accel_steering_g",
              "accel_peak_hz", "rms_accel_fwd_mps2", "rms_accel_aft_mps2", "rms_accel_cg_mps2", "rms_pitch_deg",
              "pitch_peak_hz", "mean_pitch_deg", "rms_roll_deg", "rms_heave_m", "rms_height_error_m",
              "min_foil_depth_m", "min_keel_clearance_m", "heading_change_deg", "surface_saturation_pct",
              "msi_2h_pct", "mean_speed_kn")


def evaluate(controller: str = "acs", *, sea: str = "shaped_noise", spectrum: str = "neumann",
             sea_state: int | str | None = None, hs: float | None = None, wind_speed: float | None = None,
             tp: float | None = None, wave_height: float | None = None, wave_length: float | None = None,
             heading: float = 0.0, speed: float = 40.0 * KNOT, duration: float = 600.0, dt: float = PHYSICS_DT,
             control_dt: float = 0.05, seed: int = 1, acs_tuning: str = "default", turn_rate: float | None = None,
             turn_start: float = 10.0, warmup: float = 10.0, craft: CraftParams | CraftModel | None = None,
             n_components: int = 200, sensor_noise_seed: bool = True, sb3_control: str = "direct",
             residual_scale: float = 0.25, acs: AcsParams | None = None,
             sea_sampling: str = "step", sea_ramp_s: float = SEA_RAMP_S,
             hydro: Mapping[str, Any] | None = None) -> EvalResult:
    """Fly one controller through one sea and measure it (all arguments SI).

    Args:
        controller: ``"acs"``, ``"none"`` (trim controls held) or the path of a saved SB3 model.
        sea: Generator: ``calm``, ``regular``, ``shaped_noise`` or ``spectral``.
        spectrum: Spectrum name for the random seas.
        sea_state: Sea-state preset (default ``"upper-4"`` when no other selector is given).
        hs: Significant wave height [m] (instead of ``sea_state``).
        wind_speed: Neumann wind speed [m/s] (instead of ``sea_state``).
        tp: Modal period [s] for two-parameter spectra.
        wave_height: Regular wave height [m].
        wave_length: Regular wave length [m].
        heading: Wave heading relative to the course [rad] (0 = head sea).
        speed: Speed (trim and set-point) [m/s].
        duration: Flight time [s].
        dt: Physics step [s].
        control_dt: Controller period [s] (0.05 = 20 Hz).
        seed: Seed of the sea and of the sensor noise (independent streams).
        acs_tuning: ``"default"`` or ``"paper"``.
        turn_rate: Helm yaw-rate command [rad/s] held from ``turn_start`` on (None = straight).
        turn_start: Time the helm is put over [s].
        warmup: Start of the statistics window [s].
        craft: Craft (default REF-70). The ACS of any other craft flies the gains and flap allocation
            designed for it (:func:`hydrofoil_env.control.design.design_acs`, at this trim); the run
            records ``acs_design``: ``"ref70"``, ``"designed"`` or ``"custom"`` (``acs`` given).
        n_components: Components of the spectral sea.
        sensor_noise_seed: Draw sensor noise from the seeded stream (no effect when the craft's
            sensor noise is zero, the REF-70 default).
        sb3_control: A saved model's action mode, ``"direct"`` or ``"residual"`` (as in its training env).
        residual_scale: A residual model's scale (fraction of each limit per unit action, env default 0.25).
        acs: Explicit ACS parameters (replace ``acs_tuning``; for design studies).
        sea_sampling: How often the sea is sampled (:data:`hydrofoil_env.sim.core.SEA_SAMPLINGS`:
            ``"step"`` every RK4 step, ``"stage"`` every RK4 stage, ``"call"`` once per controller period).
        sea_ramp_s: The sea grows from calm to full over this many seconds from t = 0
            (:data:`~hydrofoil_env.sea.core_view.SEA_RAMP_S`, as the env's episodes; 0 = the full sea
            from the start, the craft at calm-water trim).
        hydro: Foil-model options replaced on ``craft``'s (:class:`~hydrofoil_env.craft.params.HydroParams`
            fields, e.g. ``{"wave_inertia": False}``; not with a built CraftModel). The run records
            the foil model flown as ``foil_terms`` (:func:`~hydrofoil_env.craft.model.foil_terms`).

    A saved model is checked against its metadata first (:mod:`baselines.policy_io`; nothing is
    unpickled before): a file that is not a model is a ``ValueError``, and settings here that differ
    from the ones it was trained with (control, residual scale, ``dt``, ``control_dt``,
    ``n_components``, ``sea_sampling``, ACS tuning, foil-model options) give a
    ``PolicyEnvMismatchWarning`` listing them.

    Returns:
        The :class:`EvalResult`.

    Raises:
        ValueError: naming the bad argument.
    """
    check_choice("sea", sea, GENERATORS)
    check_choice("acs_tuning", acs_tuning, TUNINGS)
    check_choice("sea_sampling", sea_sampling, SEA_SAMPLINGS)
    check_range("duration", duration, 1.0, 1e5, unit="s")
    check_range("dt", dt, 1e-4, 0.05, unit="s")
    check_range("control_dt", control_dt, dt, 1.0, unit="s")
    check_range("speed", speed, 5.0, 30.0, unit="m/s")
    check_range("heading", heading, -2 * math.pi, 2 * math.pi, unit="rad")
    check_range("warmup", warmup, 0.0, duration, unit="s")
    check_range("sea_ramp_s", sea_ramp_s, 0.0, 600.0, unit="s")
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    steps = control_dt / dt
    if abs(steps - round(steps)) > 1e-9:
        raise ValueError(f"control_dt = {control_dt:g} s must be a whole number of physics steps dt = {dt:g} s")
    if turn_rate is not None:
        check_range("turn_rate", turn_rate, -0.5, 0.5, unit="rad/s")
        check_range("turn_start", turn_start, 0.0, duration, hi_open=True, unit="s")
        if sea == "shaped_noise":
            raise ValueError("turn_rate needs sea 'spectral', 'regular' or 'calm': the shaped_noise sea is "
                             "valid on a straight course at constant speed only (paper eq 16)")
    if sea == "regular":
        if wave_height is None or wave_length is None:
            raise ValueError("the regular sea needs wave_height and wave_length")
        check_range("wave_height", wave_height, 0.0, 20.0, lo_open=True, unit="m")
        check_range("wave_length", wave_length, 1.0, 2000.0, unit="m")
    if not isinstance(controller, str):
        raise ValueError(f"controller must be a string, got {controller!r}")
    if controller not in CONTROLLERS and not (os.path.exists(controller) or os.path.exists(controller + ".zip")):
        raise ValueError(f"controller must be one of {', '.join(CONTROLLERS)} or the path of a saved SB3 model, "
                         f"got {controller!r} (no such file)")
    if isinstance(craft, CraftModel):
        if hydro is not None:
            raise ValueError("hydro: give the foil-model options with a CraftParams craft, not a built CraftModel")
        model, params = craft, None
    else:
        params = with_hydro(ref70() if craft is None else craft, hydro)
        model = build_model(params)
    tr = trim(model, speed=speed)
    ss = np.random.SeedSequence(int(seed))
    sea_rng, noise_rng = (np.random.default_rng(s) for s in ss.spawn(2))
    spec = None
    if sea in ("shaped_noise", "spectral"):
        spec = make_spectrum_from_selectors(spectrum, sea_state=sea_state, hs=hs, wind_speed=wind_speed, tp=tp)
    sea_obj = make_sea(sea, rng=sea_rng, speed=speed, heading=heading, spectrum=spec, wave_height=wave_height,
                       wave_length=wave_length, dt=dt, n_components=n_components)
    yaw: float | Callable[[float], float] = 0.0
    if turn_rate is not None:
        r_c = float(turn_rate)

        def yaw(t: float) -> float:
            return r_c if t >= turn_start else 0.0

    acs_design = None
    if controller == "acs":  # a craft other than REF-70 flies gains designed for it (control.design.design_acs)
        acs_design = "custom"
        if acs is None:
            acs, acs_design = acs_for_craft(model, tuning=acs_tuning, trim_result=tr)
    policy = load_controller(controller, model, tuning=acs_tuning, tr=tr, dt=control_dt, yaw_rate=yaw,
                             sb3_control=sb3_control, residual_scale=residual_scale, acs_params=acs, heading=heading)
    info = getattr(policy, "info", None)
    if info is not None:  # a saved model: flown as it was trained?
        from .policy_io import warn_mismatch

        warn_mismatch(info, {"control": sb3_control, "residual_scale": residual_scale, "physics_dt": dt,
                             "agent_hz": 1.0 / control_dt, "n_components": n_components,
                             "sea_sampling": sea_sampling, "acs_tuning": acs_tuning,
                             **({} if params is None else {"hydro": hydro_record(params.hydro)})}, where="evaluator")
    holder: dict[str, Any] = {"state": None}

    def command(t: float, measured: np.ndarray, core) -> np.ndarray:
        u, holder["state"] = policy.command(t, measured, core.x, holder["state"])
        return u

    cmd_arg = None if controller == "none" else command
    trj = simulate(model, sea_obj, cmd_arg, duration, dt, initial=tr, control_dt=control_dt,
                   rng=noise_rng if sensor_noise_seed else None, sea_sampling=sea_sampling, sea_ramp_s=sea_ramp_s)
    h_set = getattr(policy, "bow_height", None)
    if h_set is None:
        from .acs_policy import trim_bow_height

        h_set = trim_bow_height(model, tr)
    m = metrics_from_trajectory(trj, warmup=warmup, bow_height_setpoint=h_set, speed_setpoint=tr.speed,
                                mass_g=float(model.scal[P_MASS]) * G, theta0=tr.pitch)
    meta = {
        "controller": controller,
        "acs_tuning": ((acs.tuning + " (custom)" if acs_design == "custom" else acs.tuning) if acs is not None
                       else acs_tuning) if controller == "acs" else None,
        "acs_design": acs_design,
        **({"acs_gains": designed_gains(acs)} if acs_design == "designed" else {}),
        "sea": sea,
        "spectrum": spec.kind if spec is not None else None,
        "sea_state": (None if spec is None else (sea_state if sea_state is not None
                                                 else ("upper-4" if hs is None and wind_speed is None else None))),
        "hs_m": spec.hs if spec is not None else None,
        "wind_speed_kn": (spec.wind_speed / KNOT) if spec is not None and spec.kind == "neumann" else None,
        "wave_height_ft": None if wave_height is None else wave_height / FOOT,
        "wave_length_ft": None if wave_length is None else wave_length / FOOT,
        "heading_deg": round(heading / DEG, 9),  # the degrees asked for (30, not 29.999999999999996)
        "speed_kn": round(speed / KNOT, 9),
        "duration_s": float(trj.t[-1] - trj.t[0]),
        "seed": int(seed),
        "turn_rate_dps": None if turn_rate is None else turn_rate / DEG,
        "warmup_s": warmup,
        "dt_s": dt,
        "control_dt_s": control_dt,
        "n_components": n_components if sea == "spectral" else None,
        "sea_sampling": sea_sampling,
        "sea_ramp_s": float(sea_ramp_s),
        "foil_terms": foil_terms(model),
    }
    if turn_rate is not None:
        k1 = int(round(turn_start / dt))
        m["max_bank_deg"] = float(np.abs(trj.eta[0, k1:, 3]).max()) / DEG
        m["mean_bank_deg"] = float(trj.eta[0, k1:, 3].mean()) / DEG
        m["rms_rudder_deg"] = float(np.sqrt(np.mean(trj.delta[0, k1:, 3] ** 2))) / DEG
        m["max_rudder_deg"] = float(np.abs(trj.delta[0, k1:, 3]).max()) / DEG
        m["rudder_range_deg"] = float(np.ptp(trj.delta[0, k1:, 3])) / DEG
    metrics = {**meta, **m}
    return EvalResult(metrics=metrics, trajectory=trj, bow_height_setpoint=float(h_set), warmup=warmup,
                      sea_elevation_bow=surface_under_bow_sensor(model, trj.eta[0], trj.sensors[0, :, _BOW]))
