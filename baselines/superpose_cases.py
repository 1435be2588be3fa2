"""The ``hydrofoil-superpose`` case runner: one comparison (random-sea run, discrete and cross-spectral methods)."""

from __future__ import annotations

import math
import sys
import time
from typing import Any

import numpy as np

from hydrofoil_env.analysis import superposition as sp
from hydrofoil_env.constants import DEG, KNOT, G
from hydrofoil_env.control.acs import TUNINGS, acs_params, with_gains
from hydrofoil_env.craft.model import P_MASS, build_model
from hydrofoil_env.craft.params import CraftParams, ref70
from hydrofoil_env.sea.factory import make_sea, make_spectrum_from_selectors
from hydrofoil_env.sim.trim import trim
from hydrofoil_env.validation import check_choice, check_range

from .acs_policy import AcsPolicy
from .cli_eval import _jsonable
from .evaluate import evaluate, load_controller, metrics_from_trajectory

LINEARISATIONS = ("auto", "statistical", "small-signal")
"""Discrete-method variants (see :func:`superpose`)."""


def _progress(total: int, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, desc="hydrofoil-superpose", unit="stage", file=sys.stderr)


def superpose(controller: str = "acs", *, acs_tuning: str = "default", sea: str = "shaped_noise",
              spectrum: str = "neumann", sea_state: str | int | None = "upper-4", hs: float | None = None,
              heading: float = 0.0, speed: float = 40.0 * KNOT, seed: int = 1, duration: float = 600.0,
              warmup: float = 10.0, dt: float = 0.01, control_dt: float = 0.05, f_hz: np.ndarray | None = None,
              max_amplitude: float = 0.15, max_steepness: float = 1.0 / 40.0, linearity_ratio: float | None = 0.5,
              segment_s: float = 60.0, band_octaves: float = 1.0 / 6.0, coherence_threshold: float = 0.9,
              energy_floor_db: float = 30.0,
              wave_psd: str = "target", settle_s: float | None = None, refine_peaks: int = 0,
              acs_gains: dict[str, float] | None = None, linearisation: str = "auto",
              craft: CraftParams | None = None, progress: bool = False) -> dict[str, Any]:
    """Run the whole comparison (all arguments SI) and return the JSON-able result plus the arrays.

    Args:
        controller: ``acs``, ``none`` or the path of a saved SB3 model.
        acs_tuning: ACS gain set.
        sea: Random sea generator (``shaped_noise``: the paper's; or ``spectral``).
        spectrum: Spectrum name.
        sea_state: Sea-state preset (or None with ``hs``).
        hs: Significant wave height [m].
        heading: Wave heading [rad] (|psi| <= 90 deg for the discrete method).
        speed: Speed [m/s].
        seed: Seed of the random sea.
        duration: Random-sea record [s].
        warmup: Excluded start of the random record [s].
        dt: Physics step [s].
        control_dt: Controller period [s].
        f_hz: Discrete encounter frequencies [Hz] (default 16 log-spaced from 0.1 to 2 Hz).
        max_amplitude: Regular-wave amplitude cap [m].
        max_steepness: Regular-wave steepness cap H / lambda [-].
        linearity_ratio: Amplitude ratio of the linearity-check batch (None = off).
        segment_s: Welch segment [s].
        band_octaves: Analysis bandwidth around each point [octaves].
        coherence_threshold: Coherence threshold of the flags [-].
        energy_floor_db: Points where the wave spectrum is this far below its peak are flagged
            ``low_wave_energy`` and left out of the headline errors [dB].
        wave_psd: ``target`` (the sea's encounter spectrum, the paper's method) or ``measured``.
        settle_s: Transient time of the regular-wave runs [s] (default max(30 s, 3 lowest periods)).
        refine_peaks: Add discrete points at this many peaks per response of the cross-spectral
            prediction below 1 Hz (:func:`~hydrofoil_env.analysis.superposition.peak_frequencies`;
            the fix for the paper's Fig 10 limitation). 0 = the paper's fixed points only.
        acs_gains: ACS gains replaced in the tuning (``controller="acs"`` only), e.g.
            ``{"k_trough": 0.0}`` for a height loop without trough contouring (a broaching case).
            The random run then goes through the same thin runner as the regular-wave runs
            (:func:`~hydrofoil_env.analysis.superposition.fly`) with the sea seeded as
            ``evaluate`` seeds it, because ``evaluate`` takes named tunings only.
        linearisation: ``"statistical"``: the discrete method with the controller's amplitude-
            dependent element statistically linearised for the predicted random-sea RMS
            (:func:`~hydrofoil_env.analysis.superposition.statistical_discrete_method`; the ACS's
            trough contouring); ``"small-signal"``: the paper's method as is; ``"auto"`` (default):
            statistical when the controller offers it (the ACS), else small-signal. With the
            statistical method the JSON also carries the small-signal headline errors.
        craft: The craft of every run (None: REF-70, :func:`~hydrofoil_env.craft.params.ref70`).
        progress: Show a progress bar on stderr.

    Returns:
        dict with ``json`` (the JSON document) and ``discrete``, ``continuous``, ``s_e``,
        ``points`` (the analysis objects, for plots).
    """
    check_choice("wave_psd", wave_psd, ("target", "measured"))
    check_choice("linearisation", linearisation, LINEARISATIONS)
    check_choice("acs_tuning", acs_tuning, TUNINGS)
    check_range("heading", heading, -0.5 * math.pi, 0.5 * math.pi, unit="rad")
    check_range("duration", duration, 4.0 * segment_s, 1e5, unit="s")
    check_range("warmup", warmup, 0.0, duration - 2.0 * segment_s, unit="s")
    f = sp.default_frequencies() if f_hz is None else np.asarray(f_hz, dtype=float)
    if f.ndim != 1 or f.size < 1 or not np.all(np.isfinite(f)) or np.any(f <= 0) or np.any(f > 10.0):
        raise ValueError(f"f_hz must be a 1-D array of encounter frequencies in (0, 10] Hz, got {f_hz!r}")
    started = time.perf_counter()
    bar = _progress(3, progress)
    spec = make_spectrum_from_selectors(spectrum, sea_state=sea_state, hs=hs)
    model = build_model(ref70() if craft is None else craft)  # the craft evaluate() flies
    tr = trim(model, speed=speed)
    if acs_gains:
        if controller != "acs":
            raise ValueError(f"acs_gains needs controller='acs', got {controller!r}")
        ctrl = AcsPolicy(model, trim_result=tr, dt=control_dt,
                         params=with_gains(acs_params(model, tuning=acs_tuning), **acs_gains))
        sea_rng, noise_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(int(seed)).spawn(2))
        sea_obj = make_sea(sea, rng=sea_rng, speed=speed, heading=heading, spectrum=spec, dt=dt)
        trj = sp.fly(model, tr, sea_obj, ctrl, duration, dt=dt, control_dt=control_dt, rng=noise_rng)
        m = _flight_metrics(trj, warmup, ctrl, model)
    else:
        run = evaluate(controller, sea=sea, spectrum=spectrum, sea_state=sea_state, hs=hs, heading=heading,
                       speed=speed, duration=duration, dt=dt, control_dt=control_dt, seed=seed, acs_tuning=acs_tuning,
                       warmup=warmup, **({} if craft is None else {"craft": craft}))
        trj, m = run.trajectory, run.metrics
        ctrl = None if controller == "none" else load_controller(controller, model, tuning=acs_tuning, tr=tr,
                                                                 dt=control_dt, yaw_rate=0.0)
    if bar is not None:
        bar.update(1)
    rec = sp.record_from_trajectory(model, trj).since(warmup)
    cont = sp.continuous_method(rec, segment_s=segment_s)
    s_e = sp.wave_psd(spec, cont, speed=speed, heading=heading, kind=wave_psd)
    added = np.zeros(0)
    if refine_peaks:
        added = sp.peak_frequencies(cont, s_e, n_peaks=refine_peaks, coherence_threshold=coherence_threshold)
        added = np.array([x for x in added if np.min(np.abs(np.log(f / x))) > 0.03])
        f = np.sort(np.concatenate([f, added]))
    amp = sp.sine_amplitudes(f, speed, heading, max_amplitude=max_amplitude, max_steepness=max_steepness)
    can_linearise = callable(getattr(ctrl, "linearised", None))
    if linearisation == "statistical" and not can_linearise:
        raise ValueError(f"linearisation='statistical' needs a controller with a statistically linearised form "
                         f"(the ACS), got controller={controller!r}; use 'small-signal' or 'auto'")
    method = "statistical" if linearisation == "statistical" or (linearisation == "auto" and can_linearise) \
        else "small-signal"
    dkw = dict(amplitude=amp, dt=dt, control_dt=control_dt, linearity_ratio=linearity_ratio, settle_s=settle_s)
    lin = None
    if method == "statistical":
        disc, lin = sp.statistical_discrete_method(model, tr, ctrl, f, spec, speed=speed, heading=heading, **dkw)
    else:
        disc = sp.discrete_method(model, tr, ctrl, f, speed=speed, heading=heading, **dkw)
    if bar is not None:
        bar.update(1)
    points = sp.compare(disc, cont, s_e, band_octaves=band_octaves, coherence_threshold=coherence_threshold,
                        energy_floor_db=energy_floor_db)
    summary = sp.summarise(points, coherence_threshold=coherence_threshold)
    eq16_doc = None
    if sea == "shaped_noise":
        # the cross-spectral H1 check against regular waves of the shaped-noise model itself (eq 16 kinematics)
        model16 = make_sea("shaped_noise", rng=np.random.default_rng(0), speed=speed, heading=heading,
                           spectrum=spec, dt=dt)
        ctrl16 = ctrl if lin is None else lin.controller
        disc16 = sp.discrete_method(model, tr, ctrl16, f, speed=speed, heading=heading, amplitude=amp, dt=dt,
                                    control_dt=control_dt, linearity_ratio=None, settle_s=settle_s,
                                    wave_view=model16.regular_view)
        s16 = sp.summarise(sp.compare(disc16, cont, s_e, band_octaves=band_octaves,
                                      coherence_threshold=coherence_threshold, energy_floor_db=energy_floor_db),
                           coherence_threshold=coherence_threshold)
        eq16_doc = {k: {"max_abs_h1_vs_discrete_db_coherent": v["max_abs_h1_vs_discrete_db_coherent"],
                        "max_abs_error_db_below_1hz": v["max_abs_error_db_below_1hz"],
                        "h1_vs_discrete_db": [p["h1_vs_discrete_db"] for p in v["points"]],
                        "h1_vs_discrete_phase_deg": [p["h1_vs_discrete_phase_deg"] for p in v["points"]]}
                    for k, v in s16.items()}
    lin_doc: dict[str, Any] = {"method": method}
    if lin is not None:
        small = sp.summarise(sp.compare(lin.small_signal, cont, s_e, band_octaves=band_octaves,
                                        coherence_threshold=coherence_threshold, energy_floor_db=energy_floor_db),
                             coherence_threshold=coherence_threshold)
        lp = lin.controller.params
        lin_doc.update({
            "sigma_h_predicted_m": lin.sigma_h, "sigma_h_history_m": list(lin.history), "converged": lin.converged,
            "sigma_h_random_run_m": float(np.std(rec.responses["heave"][0] - rec.elevation[0])),
            "k_trough_lin_per_s2": lp.k_trough_lin, "trough_lin_ref_m": lp.trough_lin_ref,
            "small_signal_max_abs_error_db_below_1hz": {k: v["max_abs_error_db_below_1hz"] for k, v in small.items()},
            "small_signal_max_abs_h1_vs_discrete_db_coherent": {
                k: v["max_abs_h1_vs_discrete_db_coherent"] for k, v in small.items()},
        })
    if bar is not None:
        bar.update(1)
        bar.close()
    lam = [sp.encounter_wave(float(fi), speed, heading)[1] for fi in f]
    doc = {
        "meta": {
            "controller": controller, "acs_tuning": acs_tuning if controller == "acs" else None,
            "acs_gains": dict(acs_gains) if acs_gains else None, "sea": sea,
            "spectrum": spectrum, "sea_state": sea_state, "hs_m": spec.hs, "heading_deg": heading / DEG,
            "speed_kn": speed / KNOT, "seed": seed, "duration_s": duration, "warmup_s": warmup, "dt_s": dt,
            "control_dt_s": control_dt, "segment_s": segment_s, "band_octaves": band_octaves,
            "coherence_threshold": coherence_threshold, "energy_floor_db": energy_floor_db, "wave_psd": wave_psd,
            "linearity_ratio": linearity_ratio, "linearisation": lin_doc,
            "discrete_f_hz": f.tolist(), "refined_f_hz": added.tolist(), "discrete_amplitude_m": amp.tolist(),
            "discrete_wave_length_m": lam,
            "wall_time_s": time.perf_counter() - started,
            "db_reference": "dB re 1 SI unit^2/Hz (m/s^2, rad, m)",
        },
        "random_sea": {
            "rms": cont.rms, "broach_events_per_foil": cont.broach_events.tolist(),
            "terminated": bool(m.get("terminated")), "hull_contacts": int(m.get("hull_contacts", 0)),
            "rms_accel_steering_ftps2": m.get("rms_accel_steering_ftps2"), "rms_pitch_deg": m.get("rms_pitch_deg"),
        },
        "broaching": {
            "random_sea_broached": bool(cont.broach_events.sum() > 0),
            "random_sea_broach_events_per_foil": cont.broach_events.tolist(),
            "regular_broached_f_hz": [float(fi) for fi, b in zip(f, disc.broached, strict=True) if b],
            "flagged_f_hz": {k: [p["f_hz"] for p in v["points"] if p["broached"]] for k, v in summary.items()},
            "random_sea_hull_contacts": int(cont.hull_events),
        },
        "responses": summary,
        "eq16_kinematics": eq16_doc,
    }
    return {"json": _jsonable(doc), "discrete": disc, "continuous": cont, "s_e": s_e, "points": points}


def _flight_metrics(trj, warmup: float, ctrl: AcsPolicy, model) -> dict[str, Any]:
    """The evaluator's metrics (and its ``terminated`` criteria) for runs that do not go through ``evaluate``."""
    mass_g = float(np.asarray(model.scal)[P_MASS]) * G
    return metrics_from_trajectory(trj, warmup=warmup, bow_height_setpoint=ctrl.bow_height,
                                   speed_setpoint=ctrl.speed_setpoint, mass_g=mass_g)


def superpose_cell(kw: dict[str, Any]) -> dict[str, Any]:
    """One grid case: :func:`superpose` with the case's keywords (a sweep task).

    ``kw["full"]`` (default True) keeps the analysis objects for the plots; False returns the
    JSON document only (``{"json": doc}``), which is all a worker needs to send back.
    """
    kw = dict(kw)
    full = kw.pop("full", True)
    res = superpose(**kw)
    return res if full else {"json": res["json"]}
