"""The ACS's parameters: named gain sets, the craft's geometry and limits, and how the gains were chosen.

:class:`AcsParams` holds everything the compiled law (:mod:`hydrofoil_env.control.acs`) reads;
:func:`acs_params` builds them for a craft and documents the design study behind the default
tuning; :func:`with_gains` and :func:`trough_equivalent` derive variants; :func:`overtaking_weight`
schedules the crest terms on the wave heading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from ..constants import DEG
from ..validation import check_choice, check_range
from .allocation import FLAP_POWER_REF70, allocation_matrix

_ALLOC_REF70 = tuple(tuple(row) for row in allocation_matrix(FLAP_POWER_REF70).tolist())

TUNINGS = ("default", "paper")
"""Named gain sets of :func:`acs_params`."""


@dataclass(frozen=True, slots=True, kw_only=True)
class AcsParams:
    """Gains, filter constants and limits of the ACS (SI; how each was chosen is in :func:`acs_params`).

    Attributes:
        tuning: Name of the gain set (``"default"`` or ``"paper"``).
        omega_c: Complementary-filter crossover [rad/s]: the height estimate follows the bow sensor
            below it (contouring) and the integrated accelerometer above it (platforming).
        zeta_c: Complementary-filter damping [-].
        k_h: Height-error gain of the heave-acceleration command [1/s^2].
        k_hdot: Height-rate gain of the heave-acceleration command [1/s].
        k_hi: Height-error integral gain [1/s^3].
        k_a: Vertical-acceleration feedback of the heave command [-] (the CG accelerometer reading
            subtracted from the command: disturbance forces are cut by 1 / (1 + k_a)).
        k_trough: Trough-contouring gain [1/s^2]: when the bow sensor reads more than
            ``trough_margin`` above its set-point (a deep trough arriving), the heave command gets
            ``-k_trough (h_meas - h_set - trough_margin)`` so the foils follow the trough instead of
            broaching (the broach-prevention logic of production ACSs, physics.md 1.2).
        trough_margin: Height excess that triggers trough contouring [m].
        k_trough_lin: Linear trough gain [1/s^2]: the heave command gets
            ``-k_trough_lin (h_meas - h_set - trough_lin_ref)`` at every height. 0 in flight; it is
            the statistically linearised trough term of :func:`trough_equivalent` (superposition).
        trough_lin_ref: Reference height excess of the linear trough term [m] (may be negative).
        k_crest: Crest-avoidance gain [1/s^2]: when the bow sensor reads more than ``crest_margin``
            below its set-point (a crest at the bow), the heave command gets
            ``+k_crest (h_set - crest_margin - h_meas)`` straight from the sensor, unfiltered, so
            the craft climbs over the crest instead of platforming into it with the keel.
        crest_margin: Height deficit that triggers crest avoidance in an overtaking sea [m].
        crest_margin_head: The same in a head sea [m]; between the two the margin follows the
            overtaking-sea weight (:func:`overtaking_weight`): margin = w crest_margin +
            (1 - w) crest_margin_head. A large value keeps head seas platforming.
        k_crest_pitch: Crest pitch-up gain [rad/m]: the pitch set-point rises by
            ``k_crest_pitch (h_set - crest_margin - h_meas)`` (at most ``crest_pitch_limit``), so
            the bow lifts over the crest and both foils gain angle of attack.
        crest_pitch_limit: Largest crest pitch-up [rad].
        crest_lp_hz: Corner of the first-order low-pass on the crest deficit [Hz] (0 = none): the
            crest terms answer the slow crests of overtaking (following and quartering) seas, where
            climbing over a crest costs little acceleration (omega_e^2 times its height), and pass
            over the fast crests of head seas, which the craft platforms through.
        pitch_priority: 1 = priority allocation: when the flaps cannot give the heave command
            (a limit), the pitch and roll parts are kept and the heave part scaled down until it
            fits, instead of clipping each flap alone (which turns a saturated climb into a
            bow-down pitch that costs both foils angle of attack); 0 = clip each flap.
        k_theta: Pitch-error gain of the pitch-acceleration command [1/s^2].
        k_q: Pitch-rate gain of the pitch-acceleration command [1/s].
        k_thetai: Pitch-error integral gain [1/s^3].
        k_qdot: Pitch-acceleration feedback of the pitch command [-] (pitch acceleration measured
            as the difference of the forward and aft accelerometers over their spacing; wave
            pitching moments are cut by 1 / (1 + k_qdot)).
        accel_lp_hz: Corner of the first-order low-pass on the two acceleration feedbacks [Hz]
            (0 = none); it cuts the loop gain at the 10 Hz Nyquist frequency of the 20 Hz loop.
        accel_fwd_x: Forward accelerometer position forward of the CG [m].
        accel_aft_x: Aft accelerometer position forward of the CG [m] (negative = aft).
        k_phi: Roll-error gain of the differential flap [rad/rad].
        k_p: Roll-rate gain of the differential flap [rad/(rad/s)].
        k_r: Yaw-rate-error gain of the rudder [rad/(rad/s)].
        k_ri: Yaw-rate-error integral gain of the rudder [rad/rad].
        k_u: Speed-error gain of the throttle [1/(m/s)].
        k_ui: Speed-error integral gain of the throttle [1/m].
        alloc: (2, 2) allocation matrix: [symmetric forward flap, aft flap] [rad] =
            alloc @ [heave acceleration up [m/s^2], pitch acceleration [rad/s^2]].
        theta_c: Pitch setpoint [rad] (trim pitch of the design trim).
        height_bias: Ride-height bias added to the bow-height set-point [m] (negative = fly lower,
            foils deeper): the rough-water operating height that balances the foil-broach margin
            (design submergence 1.9 m) against the keel-clearance margin (2.3 m).
        height_bias_quartering: Further ride-height bias in quartering seas [m] (negative = lower),
            weighted by the quartering-sea weight (:func:`quartering_weight`, the 5th set-point
            column): the troughs of a quartering sea unload the forward struts, and the side force
            of their re-entry at the sideslip built up meanwhile rolls the craft beyond its flap
            authority (study in :func:`acs_params`, step 6).
        sensor_x: Bow height sensor position forward of the CG [m].
        sensor_y: Bow height sensor position starboard of the CG [m].
        sensor_z: Bow height sensor position below the CG [m].
        flap_limit: Flap position limit [rad].
        rudder_limit: Rudder position limit [rad].
        bank_limit: Largest bank command [rad].
        ih_limit: Height-integral authority (clamp on k_hi * integral) [m/s^2].
        ith_limit: Pitch-integral authority (clamp on k_thetai * integral) [rad/s^2].
        ir_limit: Rudder-integral authority (clamp on k_ri * integral) [rad].
        iu_limit: Throttle-integral authority (clamp on k_ui * integral) [-].
    """

    tuning: str = "default"
    omega_c: float = 0.5
    zeta_c: float = 0.9
    k_h: float = 4.0
    k_hdot: float = 0.0
    k_hi: float = 0.8
    k_a: float = 1.0
    k_trough: float = 5.0
    trough_margin: float = 0.8
    k_trough_lin: float = 0.0
    trough_lin_ref: float = 0.0
    k_crest: float = 0.0
    crest_margin: float = 0.5
    crest_margin_head: float = 10.0
    k_crest_pitch: float = 0.0
    crest_pitch_limit: float = 3.0 * DEG
    crest_lp_hz: float = 0.0
    pitch_priority: float = 0.0
    k_theta: float = 25.0
    k_q: float = 4.0
    k_thetai: float = 2.0
    k_qdot: float = 0.0
    accel_lp_hz: float = 0.0
    accel_fwd_x: float = 9.0
    accel_aft_x: float = -9.0
    k_phi: float = 1.5
    k_p: float = 0.2
    k_r: float = 1.5
    k_ri: float = 1.0
    k_u: float = 0.6
    k_ui: float = 0.1
    alloc: tuple[tuple[float, float], tuple[float, float]] = _ALLOC_REF70
    theta_c: float = 0.0
    height_bias: float = -0.4
    height_bias_quartering: float = 0.0
    sensor_x: float = 10.0
    sensor_y: float = 0.0
    sensor_z: float = 0.0
    flap_limit: float = 15.0 * DEG
    rudder_limit: float = 10.0 * DEG
    bank_limit: float = 30.0 * DEG
    ih_limit: float = 3.0
    ith_limit: float = 2.0
    ir_limit: float = 8.0 * DEG
    iu_limit: float = 0.5

    def __post_init__(self) -> None:
        check_choice("AcsParams.tuning", self.tuning, TUNINGS)
        for f in fields(self):
            if f.name in ("tuning", "alloc", "theta_c", "height_bias", "height_bias_quartering", "sensor_x",
                          "sensor_y", "sensor_z", "accel_fwd_x", "accel_aft_x", "trough_lin_ref"):
                continue
            lo_open = f.name in ("omega_c", "zeta_c", "flap_limit", "rudder_limit", "bank_limit")
            check_range(f"AcsParams.{f.name}", getattr(self, f.name), 0.0, 1e4, lo_open=lo_open)
        check_range("AcsParams.theta_c", self.theta_c, -0.3, 0.3, unit="rad")
        check_range("AcsParams.height_bias", self.height_bias, -2.0, 2.0, unit="m")
        check_range("AcsParams.height_bias_quartering", self.height_bias_quartering, -2.0, 2.0, unit="m")
        check_range("AcsParams.trough_lin_ref", self.trough_lin_ref, -20.0, 20.0, unit="m")
        check_range("AcsParams.bank_limit", self.bank_limit, 0.0, 60 * DEG, lo_open=True, unit="rad")
        for name in ("sensor_x", "sensor_y", "sensor_z", "accel_fwd_x", "accel_aft_x"):
            check_range(f"AcsParams.{name}", getattr(self, name), -100.0, 100.0, unit="m")
        if not self.accel_fwd_x > self.accel_aft_x + 1.0:
            raise ValueError(f"AcsParams.accel_fwd_x must lie > 1 m forward of accel_aft_x, got "
                             f"{self.accel_fwd_x} and {self.accel_aft_x}")
        a = np.asarray(self.alloc, dtype=float)
        if a.shape != (2, 2) or not np.isfinite(a).all():
            raise ValueError(f"AcsParams.alloc must be a finite 2 x 2 matrix, got {self.alloc!r}")


# Gain sets. How they were chosen: see acs_params() and hydrofoil_env/control/design.py, which
# recomputes the closed-loop poles on the linearised REF-70 (tests/control/test_design.py).
_GAINS: dict[str, dict[str, float]] = {
    "default": dict(omega_c=0.5, zeta_c=0.9, k_h=4.0, k_hdot=0.0, k_hi=0.8, k_a=1.0, k_trough=5.0,
                    trough_margin=0.8, k_theta=25.0, k_q=4.0, k_thetai=2.0, k_qdot=0.0, accel_lp_hz=0.0,
                    height_bias=-0.4, pitch_priority=1.0, k_crest=3.0, crest_margin=0.1, k_crest_pitch=0.05,
                    height_bias_quartering=-0.2),
    "paper": dict(omega_c=0.5, zeta_c=0.9, k_h=4.0, k_hdot=0.0, k_hi=0.8, k_a=1.0, k_trough=5.0,
                  trough_margin=0.8, k_theta=4.0, k_q=0.0, k_thetai=0.5, k_qdot=0.0, accel_lp_hz=0.0,
                  height_bias=-0.4),
}


def acs_params(model_or_params: object = None, *, tuning: str = "default") -> AcsParams:
    """ACS parameters for a craft.

    Geometry and limits (bow sensor and accelerometer positions, flap and rudder position limits)
    are read from the craft; the flap-power matrix of the allocation is REF-70's (a test pins it to
    ``sim.trim.linearise``); the gains come from the named tuning.

    How the gains were chosen (REF-70, 40 kn; numbers reproduced by ``control/design.py`` and the
    tests):

    1. *Structure and decoupling.* The allocation inverts the flap-power matrix, so the heave and
       pitch loops see ``h'' = a_cmd - d_h h'`` and ``theta'' = alpha_cmd - d_q q`` with the craft's own
       damping d_h = 5.06 1/s and d_q = 8.94 1/s (``linearise``: A[w, w], A[q, q]).
    2. *Pole placement of the two loops* (on the decoupled models of step 1). Heave:
       ``s^3 + (d_h + k_hdot) s^2 + k_h s + k_hi`` with k_h = 4 1/s^2, k_hdot = 0, k_hi = 0.8:
       the foils' damping already over-damps heave (physics.md 1.3), so no rate term is needed.
       Pitch: ``s^3 + (d_q + k_q) s^2 + k_theta s + k_thetai`` with k_theta = 25 1/s^2, k_q = 4 1/s,
       k_thetai = 2 (poles -10.6, -2.3 and -0.08 1/s on the decoupled model: well damped, with the
       pitch bandwidth (2.3 rad/s = 0.36 Hz) inside the 0.3-0.5 Hz encounter band instead of above
       it, so the pitch loop no longer fights every wave pitching moment with flap at the bow's
       expense: 2026-12 retune, from k_theta = 36 (poles -8.9, -3.9, -0.06), which cost 10-12 % RMS
       steering-station acceleration and put the pitch peak at 0.53 Hz; k_theta = 20 is equivalent
       within 2 %, 64-100 is worse); heave poles -4.1, -0.59, -0.33 1/s.
       The ``paper`` tuning lowers the pitch bandwidth to k_theta = 4, k_q = 0, k_thetai = 0.5
       (poles -8.5, -0.23 +- 0.07j 1/s: the craft pitches with the longest waves, as the
       paper's ship evidently did) and keeps everything else (including the height loop of
       step 4). RMS pitch is then 0.70-0.73 deg (paper 1.04) at ~1.3 x the default's
       acceleration; softer still (k_theta 2-3, k_thetai 0.2-0.3) does not raise it: the
       remaining pitch is the craft's own foil-damped response, not the loop's. The sampled-data closed-loop poles
       of the full linearised craft are listed by ``design.closed_loop`` (see the report / tests).
    3. *Disturbance rejection and margins.* The CG-accelerometer feedback k_a cuts wave lift forces
       by 1 / (1 + k_a); the sampled-data closed loop (20 Hz, servo lag, ``design.closed_loop``)
       goes unstable at the 10 Hz Nyquist frequency for k_a ~ 1.8, so k_a = 1.0 keeps a gain
       margin of ~1.8 (5 dB).
    4. *Platforming vs contouring* (2026-12 retune, after the re-wetting fix of the craft,
       ``HydroParams.rewet_alpha``). The trade-off study runs the nonlinear model in the paper's
       sea (upper SS4 Neumann, 40 kn, head sea, shaped noise, 600 s, seeds 1-3, checked on 4-7).
       Crossover: omega_c = 0.5 rad/s (0.08 Hz) stays. The encounter spectrum peaks at 0.29 Hz,
       so the craft platforms through the whole sea and contours only the swell-length content;
       omega_c = 0.7 / 1.0 rad/s contours more of the 0.3 Hz sea, costs 1-8 % acceleration, hardly
       changes the hull contacts and loses flight on seeds 2 and 4 of 1-5. Height gain k_h = 4
       (6: no better, loses seed 4) and k_a = 1 (1.3: 5 % less acceleration, but with
       k_trough = 3 it loses seed 2) stay. Trough contouring is halved,
       k_trough = 10 -> 5 1/s^2 beyond 0.8 m: with k_trough = 0-3 the forward foils broach in
       the deepest trough of seed 4 and the run is lost (k_trough = 0 at -0.3/-0.35 m also loses
       seeds 1 and 2; at -0.45 m and below it flies seeds 1-3 but the spectrum peak moves to
       0.9-1.1 Hz), so it cannot be removed; 5 keeps the flight while the loop is linear
       for every bow excursion below 0.8 m and the nonlinear term is half as strong. Ride height:
       height_bias = -0.4 m (was -0.3 m): with the weaker trough term, -0.3/-0.35 m loses flight
       on seeds 1, 2 or 4; -0.45/-0.5 m saves < 2 % acceleration and adds hull contacts. The
       chosen point flies seeds 1-6 with RMS steering-station acceleration 3.7-3.9 ft/s^2
       (paper 3.54), 2 sigma 0.23-0.24 g, spectrum peak 0.30-0.50 Hz, no broach; seed 7 loses
       flight with the old and the new gains alike. The keel still touches the highest crests
       4-15 times per 600 s (similar to the old gains): Hs 2.5 m crests against 2.3 - 0.4 m
       keel clearance cannot be avoided by platforming, and contouring them (higher omega_c)
       loses flight first.
    6. *Overtaking seas* (2026-12, issue 14). In quartering and following seas the default of
       steps 1-5 lost 7 of 75 flights (SS 2-4, held-out seeds 5000-5004, 300 s, spectral sea,
       40 kn; all SS4 at 135 and 180 deg, keel slams). Traced: the craft overtakes long crests it
       platforms into, and a saturated climb clipped each flap alone, which turned it into a
       bow-down pitch that cost both foils angle of attack. Two changes fly all 75
       (``benchmarks/acs_envelope.py``, results/envelope/):
       *priority allocation* (``pitch_priority`` = 1: the pitch and roll parts of the flap
       commands are kept and the heave part scaled to fit; it acts only at a limit, so head, bow
       and beam seas fly bit-identically) and *crest avoidance* (``k_crest`` = 3 1/s^2 of climb
       and ``k_crest_pitch`` = 0.05 rad/m of bow-up pitch, at most 3 deg, per metre of bow deficit
       beyond ``crest_margin`` = 0.1 m). The study (seeds 1000-1003, SS4, 0/135/180 deg): pitch
       priority alone 8 of 8 following/quartering runs lost; climb alone (k_crest 5-20) 6-8 of 8;
       climb + priority 3 of 8; + bow-up pitch 0.03 rad/m 2 of 8, 0.05 rad/m with k_crest 3-10
       0 of 8. The same terms in head seas triple the RMS acceleration (SS4: 0.93 -> 2.9 m/s^2 at
       margin 0, 1.0-1.4 m/s^2 at 0.5-1.0 m margins, each losing following-sea flights), and
       low-passing the deficit (0.1-0.3 Hz) to spare the fast head-sea crests loses the following
       seas' crests too. So the margin is scheduled on the operator's wave-heading setting
       (:func:`overtaking_weight`, the 4th set-point column): ``crest_margin`` from 120 deg,
       ``crest_margin_head`` = 10 m (off) up to 90 deg. A head-sea margin of 1.0 m halves the
       paper case's hull contacts (seeds 11-14: 5.8 -> 3.5 per 600 s) at +15 % RMS
       acceleration, and flying higher with it (height_bias -0.2 to -0.1 m) loses 2-4 of 4
       flights to broach-then-slam: not taken.
       *Quartering-sea ride height* (2026-12, after the encounter-binned spectral sea of issue 18
       and the 5-s sea ramp-in). With the new sea the default lost 1 of 8 SS4 quartering flights
       on the tuning seeds 1000-1007 (135 deg, seed 1001, hull slam at 33 s). Traced: a trough
       unloads the forward struts (wetted 2.6 -> 0.4 m) and both forward foils come up to
       0.6 m; without strut side force the craft drifts sideways (sway 0.6 -> 1.4 m/s in 1 s);
       the re-entering struts then meet that sideslip with 240 kN of side force 4 m below the CG,
       a roll moment of 1000 kN m against the differential flaps' 900 kN m at their limits, and
       the craft rolls 23 deg onto the next crest. No descent or roll gain helps (a descent
       brake on the height-rate estimate, k 1-4 1/s beyond 1 m/s, never acts, since the
       estimate is relative to the falling surface; beyond 0.5 m/s it acts and still loses the
       flight; k_phi 3 / k_p 0.4 loses it too); flying lower does. Study (SS4, tuning
       seeds 1000-1007, 300 s, height_bias -0.4 / -0.5 / -0.6 / -0.7 m): 135 deg loses 1 / 0 /
       0 / 0 of 8 (0.3 / 0 / 0.2 / 0.2 hull contacts per 600 s); 150 deg 0 / 0 / 1 / 1 of 8
       (0.2 / 1.2 / 4.2 / 3.2); 180 deg 0 / 0 / 0 / 1 of 8 (0.8 / 1.2 / 2.2 / 4.8); 120 deg
       0 of 8 at every height. So the lower ride is scheduled on the wave heading
       (:func:`quartering_weight`: 1 at 135 deg, 0 from 30 deg either side) with
       ``height_bias_quartering`` = -0.2 m, the middle of the heights that fly 135 deg
       (-0.5 to -0.7 m), and every other heading keeps -0.4 m. Held-out seeds 5000-5004 then
       lose 0 of 75 (SS2-4 x 0/45/90/135/180 deg; ``benchmarks/acs_envelope.py``). What remains
       (tuning seeds 1000-1011, SS4): 1 of 12 lost at 165 deg, a following-sea trough after a
       crest brings the forward foils to 0.2 m and the bow drops onto the next crest; k_trough
       10 or omega_c 0.7 / 1.0 rad/s move such a loss between seeds and headings (1-2 of 24-36
       runs each, 120-180 deg) without removing it, so neither was taken.
    7. Roll (k_phi = 1.5, k_p = 0.2 against a differential-flap roll power of 9.1 1/s^2 per rad and
       roll damping 10.7 1/s), yaw rate (k_r = 1.5, k_ri = 1 against a rudder yaw power of
       4.1 1/s^2 per rad and yaw damping 2.9 1/s) and speed (k_u = 0.6, k_ui = 0.1 against
       0.87 m/s^2 per unit throttle) are classical PD/PI loops placed at least a decade below the
       servo bandwidth.

    Resulting sampled-data closed-loop poles (``design.closed_loop``, 20 Hz, continuous
    equivalents [1/s]), default tuning: heave -1.19 +- 0.57j; pitch/heave -2.36, -13.8 +- 5.4j;
    roll/rudder -11.4 +- 8.4j, -14.2, -18.8; sway/yaw -0.41, -0.91 +- 0.87j; speed and
    integrators -0.09, -0.18, -0.24 +- 0.20j, -0.49 +- 0.23j (the open-loop craft has a lateral
    divergence at +0.91 1/s). Paper tuning: heave -1.17 +- 0.82j, pitch -8.15, -25.5 and a slower
    height/pitch pair -0.15 +- 0.11j, the rest as default (the ride-height bias and the trough
    term do not enter the linearisation). Gain margins of the acceleration feedbacks: k_a and
    k_qdot go unstable between 1.85 and 1.90 (a 10 Hz oscillation of the sampled loop).

    Args:
        model_or_params: A :class:`~hydrofoil_env.craft.params.CraftParams`, a
            :class:`~hydrofoil_env.craft.model.CraftModel`, or ``None`` for REF-70.
        tuning: ``"default"`` (well-damped pitch loop) or ``"paper"`` (softer pitch loop).

    Returns:
        The parameters.

    Raises:
        ValueError: for an unknown tuning or an unsupported craft object.
    """
    check_choice("tuning", tuning, TUNINGS)
    sensor = (10.0, 0.0, 0.0)
    acc_x = (9.0, -9.0)
    flap_lim = 15.0 * DEG
    rud_lim = 10.0 * DEG
    power = FLAP_POWER_REF70
    if model_or_params is not None:
        if hasattr(model_or_params, "sensors") and hasattr(model_or_params, "servos"):  # CraftParams
            sensor = tuple(float(v) for v in model_or_params.sensors.bow_sensor)
            acc_x = (float(model_or_params.sensors.fwd_station[0]), float(model_or_params.sensors.aft_station[0]))
            flap_lim = float(min(s.position_limit for s in model_or_params.servos[:3]))
            rud_lim = float(model_or_params.servos[3].position_limit)
        elif hasattr(model_or_params, "sens") and hasattr(model_or_params, "servo"):  # CraftModel
            sensor = tuple(float(v) for v in np.asarray(model_or_params.sens)[0])
            acc_x = (float(np.asarray(model_or_params.sens)[2, 0]), float(np.asarray(model_or_params.sens)[3, 0]))
            servo = np.asarray(model_or_params.servo)
            flap_lim = float(servo[:3, 2].min())
            rud_lim = float(servo[3, 2])
        else:
            raise ValueError(f"model_or_params must be a CraftParams, a CraftModel or None, "
                             f"got {type(model_or_params).__name__}")
    alloc = allocation_matrix(power)
    return AcsParams(tuning=tuning, alloc=tuple(map(tuple, alloc.tolist())), sensor_x=sensor[0],
                     sensor_y=sensor[1], sensor_z=sensor[2], accel_fwd_x=acc_x[0], accel_aft_x=acc_x[1],
                     flap_limit=flap_lim, rudder_limit=rud_lim,
                     **_GAINS[tuning])


def with_gains(p: AcsParams, **gains: float) -> AcsParams:
    """A copy of ``p`` with some gains replaced (validated)."""
    return replace(p, **gains)


def trough_equivalent(p: AcsParams, sigma_h: float, mean_h: float = 0.0) -> AcsParams:
    """``p`` with the trough ramp replaced by its statistically linearised equivalent.

    Random-input describing function (Booton 1954; Gelb & Vander Velde 1968, ch. 2) of the ramp
    f(e) = k_trough max(e - m, 0) for a Gaussian height excess e = h_meas - h_set with mean mu and
    standard deviation sigma: the least-squares linear fit f ~ N0 + N1 (e - mu) has
    N1 = E[f'(e)] = k_trough Q(z) and N0 = E[f] = k_trough (sigma phi(z) - (m - mu) Q(z)),
    z = (m - mu) / sigma (phi, Q: standard normal density and upper tail). It becomes the linear
    term ``k_trough_lin (e - trough_lin_ref)`` with k_trough_lin = N1 and
    trough_lin_ref = mu - N0 / N1; ``k_trough`` is set to 0. An existing linear term is kept and
    the new one added (the ramp is then linearised on top of it).

    Args:
        p: ACS parameters.
        sigma_h: Standard deviation of the height excess [m] (> 0): the RMS of the CG height above
            the surface under the bow sensor about its mean.
        mean_h: Mean height excess [m] (0 with the height integrator: it holds the mean on the set-point).

    Returns:
        The linearised parameters (``p`` itself when ``k_trough`` is 0).
    """
    s = check_range("sigma_h", sigma_h, 0.0, 20.0, lo_open=True, unit="m")
    mu = check_range("mean_h", mean_h, -20.0, 20.0, unit="m")
    if p.k_trough == 0.0:
        return p
    z = (p.trough_margin - mu) / s
    q = 0.5 * math.erfc(z / math.sqrt(2.0))
    n1 = p.k_trough * q
    n0 = p.k_trough * (s * math.exp(-0.5 * z * z) / math.sqrt(2.0 * math.pi) - (p.trough_margin - mu) * q)
    if n1 <= 0.0:  # the ramp is never reached (q underflows): nothing to linearise
        return replace(p, k_trough=0.0)
    k_old = p.k_trough_lin
    k_new = k_old + n1
    # k_old (e - r_old) + n1 (e - r1) = k_new (e - r_new)
    ref = (k_old * p.trough_lin_ref + n1 * (mu - n0 / n1)) / k_new
    return replace(p, k_trough=0.0, k_trough_lin=k_new, trough_lin_ref=ref)


OVERTAKING_HEADINGS = (90.0 * DEG, 120.0 * DEG)
"""|Wave heading| [rad] where the crest terms fade in (0 at the first, full from the second)."""


def _abs_heading(heading: np.ndarray | float) -> np.ndarray:
    """|wave heading| wrapped to [0, pi] [rad]: the heading weights are port/starboard symmetric."""
    return np.abs((np.asarray(heading, dtype=float) + math.pi) % (2.0 * math.pi) - math.pi)


def overtaking_weight(heading: np.ndarray | float) -> np.ndarray:
    """Weight in [0, 1] of the crest-avoidance terms for a wave heading [rad] (0 head, pi following).

    The operator's sea-direction setting, as crews set a ride mode: 0 in head, bow and beam seas
    (|heading| <= 90 deg), where the craft platforms through crests it meets fast; 1 in quartering
    and following seas (|heading| >= 120 deg), where it overtakes long, slowly encountered crests
    that it must climb over; linear between. The trade-off study is in :func:`acs_params` (step 6).
    """
    h = _abs_heading(heading)
    lo, hi = OVERTAKING_HEADINGS
    return np.clip((h - lo) / (hi - lo), 0.0, 1.0)


QUARTERING_HEADING = 135.0 * DEG
"""|Wave heading| [rad] of full quartering-sea weight."""
QUARTERING_HALF_WIDTH = 30.0 * DEG
"""Half-width [rad] of the quartering-sea weight's triangle about :data:`QUARTERING_HEADING`."""


def quartering_weight(heading: np.ndarray | float) -> np.ndarray:
    """Weight in [0, 1] of the quartering-sea ride height for a wave heading [rad] (0 head, pi following).

    The operator's sea-direction setting, as for :func:`overtaking_weight`: 1 at 135 deg, falling
    linearly to 0 at 105 and 165 deg (0 in head, bow, beam and following seas). In a quartering
    sea the craft flies lower by ``AcsParams.height_bias_quartering``; the study is in
    :func:`acs_params` (step 6).
    """
    h = _abs_heading(heading)
    return np.clip(1.0 - np.abs(h - QUARTERING_HEADING) / QUARTERING_HALF_WIDTH, 0.0, 1.0)
