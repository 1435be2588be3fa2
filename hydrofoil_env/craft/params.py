"""Craft parameters: frozen, validated dataclasses in SI, and the REF-70 reference sets.

Frames (DESIGN.md, STYLE.md): body axes at the centre of gravity (CG), x forward, y starboard,
z down. Every position below is a body-frame offset from the CG [m] (z positive *below* the CG).

Sign conventions pinned by the tests:

* flap + = trailing edge down = more lift;
* rudder + = positive (bow-to-starboard) yaw moment; on the aft steerable strut that is the
  trailing edge swung to starboard;
* theta + = bow up, phi + = starboard down.

Actuator order (the command vector and the actuator states): 0 = port flap of the split foil,
1 = starboard flap of the split foil, 2 = flap of the single foil, 3 = rudder (steerable strut).
On REF-70 (conventional) the split foil is forward; on the canard variant it is aft.

Numbers come from ``reference/physics.md`` sections 1.4 and 2. Everything tagged **[E]** there is
an engineering estimate, not a sourced value, and is marked "(estimate)" below.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from ..constants import DEG, KNOT, LONG_TON
from ..validation import check_choice, check_positive, check_range
from .unsteady import UNSTEADY_LIFT_MODELS

__all__ = [
    "HYDRO_MODEL_CHOICES",
    "AirParams",
    "CraftParams",
    "FoilParams",
    "HullParams",
    "HydroParams",
    "MassParams",
    "PropulsionParams",
    "SensorParams",
    "ServoParams",
    "StrutParams",
    "check_hydro_keys",
    "hydro_option_type",
    "hydro_record",
    "ref70",
    "ref70_canard",
    "with_hydro",
]


def _finite(name: str, value: float) -> float:
    return check_range(name, value)


@dataclass(frozen=True, slots=True, kw_only=True)
class MassParams:
    """Rigid-body mass properties about the CG.

    Attributes:
        mass: Craft mass [kg]; REF-70 70 long tons (long ton assumed: estimate).
        ixx: Roll moment of inertia [kg m^2] (estimate: radius 0.35 B).
        iyy: Pitch moment of inertia [kg m^2] (estimate: radius 0.25 L).
        izz: Yaw moment of inertia [kg m^2] (estimate: radius 0.27 L).
        ixz: Roll-yaw product of inertia [kg m^2] (estimate: 0).
    """

    mass: float
    ixx: float
    iyy: float
    izz: float
    ixz: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mass", "ixx", "iyy", "izz"):
            check_positive(f"MassParams.{name}", getattr(self, name))
        check_range("MassParams.ixz", self.ixz, -0.99 * math.sqrt(self.ixx * self.izz),
                    0.99 * math.sqrt(self.ixx * self.izz), unit="kg m^2")


@dataclass(frozen=True, slots=True, kw_only=True)
class FoilParams:
    """One fully submerged lifting foil (or one half of a split foil), modelled as spanwise strips.

    Attributes:
        name: Label used in trajectories and error messages.
        x: Quarter-chord position forward of the CG [m].
        y: Spanwise centre, starboard of the CG [m].
        z: Quarter-chord depth below the CG [m].
        span: Span of this foil (or half) [m] (estimate).
        chord: Chord [m] (estimate).
        effective_span: Span that sets the aspect ratio of the lift slope [m]; for a split foil the
            full span of both halves (they act as one wing). ``None`` = ``span``.
        incidence: Zero-lift-line incidence relative to body x [rad] (estimate; chosen so that the
            trim flap angles are small).
        flap_effectiveness: tau = d(alpha_0)/d(delta) [-] (0.61 thin-airfoil x 0.85 viscous, estimate).
        thickness_ratio: Section t/c [-] (estimate).
        oswald: Span efficiency e for induced drag [-] (estimate).
        n_strips: Number of spanwise strips (>= 5).
        actuator: Index of the flap actuator driving this foil (0, 1 or 2).
    """

    name: str
    x: float
    y: float
    z: float
    span: float
    chord: float
    effective_span: float | None = None
    incidence: float = 0.0
    flap_effectiveness: float = 0.52
    thickness_ratio: float = 0.12
    oswald: float = 0.9
    n_strips: int = 5
    actuator: int = 0

    def __post_init__(self) -> None:
        p = f"FoilParams({self.name!r})"
        for name in ("x", "y"):
            _finite(f"{p}.{name}", getattr(self, name))
        check_range(f"{p}.z", self.z, 0.0, 50.0, lo_open=True, unit="m")
        check_positive(f"{p}.span", self.span, "m")
        check_positive(f"{p}.chord", self.chord, "m")
        if self.effective_span is not None:
            check_range(f"{p}.effective_span", self.effective_span, self.span, 1e3, unit="m")
        check_range(f"{p}.incidence", self.incidence, -15 * DEG, 15 * DEG, unit="rad")
        check_range(f"{p}.flap_effectiveness", self.flap_effectiveness, 0.0, 1.0)
        check_range(f"{p}.thickness_ratio", self.thickness_ratio, 0.0, 0.3)
        check_range(f"{p}.oswald", self.oswald, 0.3, 1.0, lo_open=True)
        if not isinstance(self.n_strips, int) or not 5 <= self.n_strips <= 64:
            raise ValueError(f"{p}.n_strips must be an integer in [5, 64], got {self.n_strips!r}")
        if self.actuator not in (0, 1, 2):
            raise ValueError(f"{p}.actuator must be 0, 1 or 2 (a flap), got {self.actuator!r}")

    @property
    def area(self) -> float:
        """Planform area [m^2]."""
        return self.span * self.chord

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio used for the lift slope and induced drag [-]."""
        b = self.span if self.effective_span is None else self.effective_span
        return b / self.chord

    @property
    def lift_slope(self) -> float:
        """Helmbold finite-span lift slope 2 pi A / (2 + sqrt(A^2 + 4)) [1/rad] (physics.md 2.1)."""
        a = self.aspect_ratio
        return 2.0 * math.pi * a / (2.0 + math.sqrt(a * a + 4.0))


@dataclass(frozen=True, slots=True, kw_only=True)
class StrutParams:
    """A surface-piercing vertical strut; a steerable one is the rudder (actuator 3).

    Attributes:
        name: Label.
        x: Quarter-chord position forward of the CG [m].
        y: Position starboard of the CG [m].
        z_root: Depth below the CG where the strut meets the hull [m].
        z_tip: Depth below the CG where the strut meets the foil [m].
        chord: Chord [m] (estimate).
        thickness_ratio: t/c [-] (estimate).
        aspect_factor: A_eff = aspect_factor * h_wet / chord (foil end plate; 1.0-1.5, estimate).
        cp_fraction: Centre of pressure below the surface as a fraction of wetted depth (estimate).
        vent_sideslip: Ventilation inception sideslip [rad] (6-10 deg at 40 kn, estimate).
        rewet_ratio: Re-wets below rewet_ratio * vent_sideslip [-] (estimate).
        vent_factor: Side-force fraction left when ventilated [-] (estimate).
        steerable: True for the rudder strut.
    """

    name: str
    x: float
    y: float
    z_root: float
    z_tip: float
    chord: float
    thickness_ratio: float = 0.12
    aspect_factor: float = 1.25
    cp_fraction: float = 0.45
    vent_sideslip: float = 8.0 * DEG
    rewet_ratio: float = 0.5
    vent_factor: float = 0.3
    steerable: bool = False

    def __post_init__(self) -> None:
        p = f"StrutParams({self.name!r})"
        for name in ("x", "y", "z_root"):
            _finite(f"{p}.{name}", getattr(self, name))
        check_range(f"{p}.z_tip", self.z_tip, self.z_root, 60.0, lo_open=True, unit="m")
        check_positive(f"{p}.chord", self.chord, "m")
        check_range(f"{p}.thickness_ratio", self.thickness_ratio, 0.0, 0.3)
        check_range(f"{p}.aspect_factor", self.aspect_factor, 0.5, 2.0)
        check_range(f"{p}.cp_fraction", self.cp_fraction, 0.1, 0.9)
        check_range(f"{p}.vent_sideslip", self.vent_sideslip, 0.0, 45 * DEG, lo_open=True, unit="rad")
        check_range(f"{p}.rewet_ratio", self.rewet_ratio, 0.0, 1.0)
        check_range(f"{p}.vent_factor", self.vent_factor, 0.0, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class HullParams:
    """Hull contact (slam) strip model over keel stations (physics.md 2.7).

    Attributes:
        length: Keel length [m] (PGH-1 LOA 22.7 m).
        beam: Maximum beam [m] (PGH-1 6.55 m).
        keel_z: Keel depth below the CG [m] (CG 2.0 m above the keel, estimate).
        x_bow: Forward end of the keel relative to the CG [m] (estimate).
        n_stations: Number of strips along the keel.
        deadrise_fwd: Deadrise at the bow [rad] (15-20 deg, estimate).
        deadrise_aft: Deadrise at the stern [rad] (10 deg, estimate).
        friction_coeff: Drag coefficient on the wetted girth (friction + spray + speed loss) [-] (estimate).
        damping: Linear heave damping per wetted metre of keel [N s/m^2] (estimate, stops bouncing).
    """

    length: float = 22.7
    beam: float = 6.55
    keel_z: float = 2.0
    x_bow: float = 11.0
    n_stations: int = 10
    deadrise_fwd: float = 20.0 * DEG
    deadrise_aft: float = 10.0 * DEG
    friction_coeff: float = 0.02
    damping: float = 2.0e4

    def __post_init__(self) -> None:
        check_positive("HullParams.length", self.length, "m")
        check_positive("HullParams.beam", self.beam, "m")
        _finite("HullParams.keel_z", self.keel_z)
        _finite("HullParams.x_bow", self.x_bow)
        if not isinstance(self.n_stations, int) or not 2 <= self.n_stations <= 64:
            raise ValueError(f"HullParams.n_stations must be an integer in [2, 64], got {self.n_stations!r}")
        check_range("HullParams.deadrise_fwd", self.deadrise_fwd, 1 * DEG, 45 * DEG, unit="rad")
        check_range("HullParams.deadrise_aft", self.deadrise_aft, 1 * DEG, 45 * DEG, unit="rad")
        check_range("HullParams.friction_coeff", self.friction_coeff, 0.0, 1.0)
        check_range("HullParams.damping", self.damping, 0.0, 1e8, unit="N s/m^2")


@dataclass(frozen=True, slots=True, kw_only=True)
class PropulsionParams:
    """Waterjet thrust T = throttle * T_max(U) along body x.

    Fixed nozzle: T_max = thrust_design * (1 - slope (U/U_d - 1)) / 1, floored at 0.
    Variable-area nozzle (the paper file's first paragraph: +15 % thrust at 43 % overspeed):
    T_max *= 1 + 0.81 (U/U_d - 1)^2, i.e. equal at design speed and better off design.

    Attributes:
        thrust_design: Full-throttle thrust at the design speed [N] (60-65 kN, estimate).
        design_speed: Speed of the thrust curve's design point [m/s].
        slope: Relative thrust loss per unit U/U_d [-] (estimate).
        x: Thrust point forward of the CG [m] (estimate).
        z: Thrust point below the CG [m] (estimate: inlet/nozzle line near the keel).
        variable_nozzle: Use the variable-area nozzle thrust curve.
    """

    thrust_design: float = 62.0e3
    design_speed: float = 40.0 * KNOT
    slope: float = 0.4
    x: float = -9.0
    z: float = 2.0
    variable_nozzle: bool = False

    def __post_init__(self) -> None:
        check_positive("PropulsionParams.thrust_design", self.thrust_design, "N")
        check_positive("PropulsionParams.design_speed", self.design_speed, "m/s")
        check_range("PropulsionParams.slope", self.slope, 0.0, 0.99)
        _finite("PropulsionParams.x", self.x)
        _finite("PropulsionParams.z", self.z)


@dataclass(frozen=True, slots=True, kw_only=True)
class ServoParams:
    """Electro-hydraulic servo: first-order lag with rate and position limits (estimates).

    Attributes:
        time_constant: Lag time constant [s].
        rate_limit: Maximum rate [rad/s].
        position_limit: Maximum |deflection| [rad].
    """

    time_constant: float = 0.04
    rate_limit: float = 40.0 * DEG
    position_limit: float = 15.0 * DEG

    def __post_init__(self) -> None:
        check_range("ServoParams.time_constant", self.time_constant, 1e-3, 10.0, unit="s")
        check_positive("ServoParams.rate_limit", self.rate_limit, "rad/s")
        check_range("ServoParams.position_limit", self.position_limit, 0.0, 45 * DEG, lo_open=True, unit="rad")


def _default_servos() -> tuple[ServoParams, ServoParams, ServoParams, ServoParams]:
    flap = ServoParams()
    return (flap, flap, flap, ServoParams(time_constant=0.04, rate_limit=15 * DEG, position_limit=10 * DEG))


@dataclass(frozen=True, slots=True, kw_only=True)
class SensorParams:
    """Sensor stations and noise/lag (estimates, physics.md 1.4).

    Attributes:
        bow_sensor: Bow height sensor position (x, y, z) [m].
        steering_station: Steering-station accelerometer (x, y, z) [m] (x +5, z -3: estimate).
        fwd_station: Forward accelerometer (x, y, z) [m].
        aft_station: Aft accelerometer (x, y, z) [m].
        height_noise: Bow height noise rms [m] (2-3 cm).
        gyro_noise: Vertical-gyro noise rms [rad].
        rate_noise: Rate-gyro noise rms [rad/s].
        accel_noise: Accelerometer noise rms [m/s^2].
        speed_noise: Speed-log noise rms [m/s].
        lag: First-order lag applied to every sensor [s] (0 = none).
    """

    bow_sensor: tuple[float, float, float] = (10.0, 0.0, 0.0)
    steering_station: tuple[float, float, float] = (5.0, 0.0, -3.0)
    fwd_station: tuple[float, float, float] = (9.0, 0.0, 0.0)
    aft_station: tuple[float, float, float] = (-9.0, 0.0, 0.0)
    height_noise: float = 0.0
    gyro_noise: float = 0.0
    rate_noise: float = 0.0
    accel_noise: float = 0.0
    speed_noise: float = 0.0
    lag: float = 0.0

    def __post_init__(self) -> None:
        for name in ("bow_sensor", "steering_station", "fwd_station", "aft_station"):
            v = getattr(self, name)
            if len(v) != 3:
                raise ValueError(f"SensorParams.{name} must be (x, y, z) [m], got {v!r}")
            for k, c in enumerate(v):
                _finite(f"SensorParams.{name}[{k}]", c)
        for name in ("height_noise", "gyro_noise", "rate_noise", "accel_noise", "speed_noise", "lag"):
            check_range(f"SensorParams.{name}", getattr(self, name), 0.0, 1e3)


@dataclass(frozen=True, slots=True, kw_only=True)
class HydroParams:
    """Foil hydrodynamic model options (physics.md 2.1-2.6; all estimates).

    Attributes:
        cl_max: Lift-coefficient cap |C_L| <= cl_max [-] (0.8-1.0).
        downwash: d(epsilon)/d(alpha) of the front foil at the rear foil [-] (0.3-0.5; quasi-steady
            unless ``downwash_delay``). Acts on the single foil only in the conventional layout, on the
            split foil in the canard layout.
        froude_factor: Apply the finite-Froude (Hough & Moran) depth factor on top of the
            high-Froude image factor.
        wave_drag: Include the 2-D submerged-vortex wave drag.
        flap_drag: Flap drag coefficient per (delta / 10 deg)^2 [-].
        vent_inception: A wetted strip ventilates when h/c falls below this [-].
        rewet_depth: A ventilated strip re-wets when h/c exceeds this [-] ...
        rewet_alpha: ... and |alpha_eff| is below this [rad]. alpha_eff is measured from the
            zero-lift line and includes incidence and flap (about 4.1-4.9 deg at trim lift), so
            physics.md's "alpha below about 4 deg" (a flow angle) is read here as 6.5 deg: a
            loaded foil pushed back below one chord re-attaches, an over-loaded one does not.
        vent_lift_factor: Ventilated lift / wetted lift (Tulin pi/2 alpha vs 2 pi alpha) [-].
        proximity_depth: Wetted strips blend to the ventilated lift below this h/c [-].
        emergence_depth: Lift ramps to zero as h/c goes from this to 0 (strip leaving the water) [-].
        lift_lag_chords: Unsteady-lift lag tau = lift_lag_chords * c / U (0 = quasi-steady; 2 is
            the first-order estimate of physics.md 2.1). A value > 0 selects the lag also with
            ``unsteady_lift="quasi_steady"`` (the older spelling, kept).
        unsteady_lift: Unsteady circulatory lift of each strip: ``"quasi_steady"`` (default; the
            lag if ``lift_lag_chords`` > 0), ``"lag"`` (the first-order lag of C_L, needs
            ``lift_lag_chords`` > 0) or ``"sears"`` (a 2-state rational fit of the Sears function
            filtering each strip's effective angle of attack, :mod:`hydrofoil_env.craft.unsteady`;
            needs ``lift_lag_chords`` = 0; NS more states) or ``"theodorsen_sears"`` (the Sears fit on
            the orbital gust's part of the angle, R. T. Jones' Theodorsen fit on the rest: body motion,
            flap, downwash; needs ``lift_lag_chords`` = 0; 3 NS more states).
        downwash_delay: Delay the front foils' downwash at the rear strips by the transport time
            l / U (4th-order Pade, 4 states per craft, :data:`hydrofoil_env.craft.unsteady.DELAY_A`;
            default); False = quasi-steady downwash (the default before metadata format 2).
        wave_inertia: Add each strip's added mass times the orbital flow's normal acceleration along
            its path (no state; the strip rows are sampled twice, :mod:`hydrofoil_env.craft.unsteady`;
            default); False = none (the default before metadata format 2).

    The defaults are the physically complete set but for the unsteady circulatory lift, which
    stays quasi-steady: with it the paper's ACS (designed, as the paper's, on quasi-steady foils)
    ends 5 of the paper case's 6 flights (``benchmarks/fidelity_terms.py``; README, "Unsteady foil
    terms").
    """

    cl_max: float = 0.9
    downwash: float = 0.3
    froude_factor: bool = True
    wave_drag: bool = True
    flap_drag: float = 0.015
    vent_inception: float = 0.1
    rewet_depth: float = 1.0
    rewet_alpha: float = 6.5 * DEG
    vent_lift_factor: float = 0.25
    proximity_depth: float = 0.5
    emergence_depth: float = 0.1
    lift_lag_chords: float = 0.0
    unsteady_lift: str = "quasi_steady"
    downwash_delay: bool = True
    wave_inertia: bool = True

    def __post_init__(self) -> None:
        check_range("HydroParams.cl_max", self.cl_max, 0.1, 3.0)
        check_range("HydroParams.downwash", self.downwash, 0.0, 0.9)
        check_range("HydroParams.flap_drag", self.flap_drag, 0.0, 1.0)
        check_range("HydroParams.vent_inception", self.vent_inception, 0.0, 1.0)
        check_range("HydroParams.rewet_depth", self.rewet_depth, self.vent_inception, 5.0)
        check_range("HydroParams.rewet_alpha", self.rewet_alpha, 0.0, 30 * DEG, unit="rad")
        check_range("HydroParams.vent_lift_factor", self.vent_lift_factor, 0.0, 1.0)
        check_range("HydroParams.proximity_depth", self.proximity_depth, 0.0, 5.0)
        check_range("HydroParams.emergence_depth", self.emergence_depth, 1e-3, 1.0)
        check_range("HydroParams.lift_lag_chords", self.lift_lag_chords, 0.0, 20.0)
        check_choice("HydroParams.unsteady_lift", self.unsteady_lift, UNSTEADY_LIFT_MODELS)
        for name in ("froude_factor", "wave_drag", "downwash_delay", "wave_inertia"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"HydroParams.{name} must be True or False, got {getattr(self, name)!r}")
        if self.unsteady_lift == "lag" and self.lift_lag_chords == 0.0:
            raise ValueError("HydroParams.unsteady_lift='lag' needs HydroParams.lift_lag_chords > 0")
        if self.unsteady_lift in ("sears", "theodorsen_sears") and self.lift_lag_chords != 0.0:
            raise ValueError(f"HydroParams.unsteady_lift={self.unsteady_lift!r} replaces the lag: "
                             f"HydroParams.lift_lag_chords must be 0, got {self.lift_lag_chords!r}")

    @property
    def lift_model(self) -> str:
        """The unsteady-lift model in effect: ``"quasi_steady"``, ``"lag"``, ``"sears"`` or ``"theodorsen_sears"``."""
        if self.unsteady_lift in ("sears", "theodorsen_sears"):
            return self.unsteady_lift
        return "lag" if self.lift_lag_chords > 0.0 else "quasi_steady"


@dataclass(frozen=True, slots=True, kw_only=True)
class AirParams:
    """Aerodynamic drag of the hull and superstructure (estimates).

    Attributes:
        frontal_area: Frontal area [m^2].
        side_area: Lateral area [m^2].
        cd_front: Frontal drag coefficient [-].
        cd_side: Lateral drag coefficient [-].
        z: Centre of pressure below the CG [m] (negative = above).
    """

    frontal_area: float = 20.0
    side_area: float = 60.0
    cd_front: float = 0.6
    cd_side: float = 0.9
    z: float = -1.5

    def __post_init__(self) -> None:
        for name in ("frontal_area", "side_area", "cd_front", "cd_side"):
            check_range(f"AirParams.{name}", getattr(self, name), 0.0, 1e4)
        _finite("AirParams.z", self.z)


@dataclass(frozen=True, slots=True, kw_only=True)
class CraftParams:
    """A complete craft.

    Attributes:
        name: Label.
        mass: Rigid-body mass properties.
        foils: The foils (a split foil is two entries with actuators 0 and 1).
        struts: The struts (exactly one steerable: the rudder).
        hull: Hull contact model.
        propulsion: Waterjet.
        servos: The four servos (port flap, starboard flap, single-foil flap, rudder).
        sensors: Sensor stations and noise.
        hydro: Foil model options.
        air: Air drag.
        design_speed: Design foilborne speed [m/s] (40 kn).
        design_depth: Design calm-water foil submergence h0 [m] (1.9 m, estimate).
    """

    name: str
    mass: MassParams
    foils: tuple[FoilParams, ...]
    struts: tuple[StrutParams, ...]
    hull: HullParams = field(default_factory=HullParams)
    propulsion: PropulsionParams = field(default_factory=PropulsionParams)
    servos: tuple[ServoParams, ServoParams, ServoParams, ServoParams] = field(default_factory=_default_servos)
    sensors: SensorParams = field(default_factory=SensorParams)
    hydro: HydroParams = field(default_factory=HydroParams)
    air: AirParams = field(default_factory=AirParams)
    design_speed: float = 40.0 * KNOT
    design_depth: float = 1.9

    def __post_init__(self) -> None:
        if not self.foils or not all(isinstance(f, FoilParams) for f in self.foils):
            raise ValueError("CraftParams.foils must be a non-empty tuple of FoilParams")
        if not all(isinstance(s, StrutParams) for s in self.struts):
            raise ValueError("CraftParams.struts must be a tuple of StrutParams")
        if sum(1 for s in self.struts if s.steerable) != 1:
            raise ValueError("CraftParams.struts must contain exactly one steerable strut (the rudder)")
        if len(self.servos) != 4 or not all(isinstance(s, ServoParams) for s in self.servos):
            raise ValueError("CraftParams.servos must be four ServoParams (port flap, stbd flap, flap, rudder)")
        check_range("CraftParams.design_speed", self.design_speed, 1.0, 60.0, unit="m/s")
        check_range("CraftParams.design_depth", self.design_depth, 0.1, 20.0, unit="m")
        zf = min(f.z for f in self.foils)
        if self.hull.keel_z >= zf:
            raise ValueError(f"HullParams.keel_z ({self.hull.keel_z} m) must lie above the foils (z = {zf} m)")


# ---------------------------------------------------------------------------------------------------
# Reference sets

_M = 70.0 * LONG_TON
_L = 22.7
_B = 6.55
_FOIL_Z = 6.2  # CG 4.3 m above calm water + 1.9 m submergence (physics.md 1.4)
_KEEL_Z = 2.0


_HYDRO_DEFAULTS = HydroParams()

HYDRO_MODEL_CHOICES = ("lift_lag_chords", "unsteady_lift", "downwash_delay", "wave_inertia")
"""The :class:`HydroParams` options that choose the foil model; the others describe the craft's foils."""


def hydro_record(hydro: HydroParams) -> dict[str, Any]:
    """Every option of ``hydro`` by name (SI; bools, floats and strings: JSON as it is)."""
    return {f.name: getattr(hydro, f.name) for f in fields(HydroParams)}


def with_hydro(params: CraftParams, hydro: Mapping[str, Any] | None, *, what: str = "hydro") -> CraftParams:
    """``params`` with the :class:`HydroParams` options in ``hydro`` replaced (None or empty: as it is).

    Raises:
        ValueError: naming ``what`` and the key, for an unknown option or a value HydroParams refuses.
    """
    if hydro is None:
        return params
    if not isinstance(hydro, Mapping):
        raise ValueError(f"{what} must be a mapping of HydroParams options (e.g. {{'wave_inertia': False}}), "
                         f"got {hydro!r}")
    check_hydro_keys(hydro, what=what)
    if not hydro:
        return params
    try:
        values = {k: _hydro_value(k, v, what) for k, v in hydro.items()}
        return replace(params, hydro=replace(params.hydro, **values))
    except (ValueError, TypeError, OverflowError) as exc:
        msg = str(exc)
        raise ValueError(msg if msg.startswith(what) else f"{what}: {msg}") from None


def check_hydro_keys(keys: Any, *, what: str = "hydro") -> None:
    """Refuse option names that are not :class:`HydroParams` fields (ValueError naming ``what`` and them)."""
    known = [f.name for f in fields(HydroParams)]
    unknown = sorted(str(k) for k in keys if k not in known)
    if unknown:
        raise ValueError(f"{what}: unknown HydroParams options {unknown} (known: {', '.join(known)})")


def hydro_option_type(key: str) -> type:
    """The type of :class:`HydroParams` option ``key``: ``bool``, ``float`` or ``str`` (a known field name)."""
    return type(getattr(_HYDRO_DEFAULTS, key))


def _hydro_value(key: str, v: Any, what: str) -> Any:
    """``v`` as a plain Python value of option ``key``'s type (a record is then JSON as it is)."""
    kind = hydro_option_type(key)
    if kind is bool:
        return bool(v) if isinstance(v, np.bool_) else v  # anything else: HydroParams says what it must be
    if kind is float:
        if isinstance(v, (bool, np.bool_, str, bytes)) or np.ndim(v) != 0 or not np.isrealobj(v):
            raise ValueError(f"{what}: HydroParams.{key} must be a number, got {v!r}")
        try:
            return float(v)
        except OverflowError:
            raise ValueError(f"{what}: HydroParams.{key} must be a finite number, got {v!r}") from None
    return v


def ref70(**overrides: object) -> CraftParams:
    """REF-70: the paper's 70-ton, 40-kn craft, conventional layout (physics.md 1.4; estimates).

    Forward foil 6.0 m x 1.25 m split port/stbd (two 3.0 m halves, each on its own strut, 5 strips
    each), aft foil 4.5 m x 0.90 m on the steerable aft strut (5 strips), 14.5 m apart with the
    CG placed for a 70/30 load split (x_f = +4.35 m, x_a = -10.15 m). Masses and inertias as
    physics.md 1.4 (radii of gyration 0.35 B, 0.25 L, 0.27 L).

    Stability choice (estimate, documented): with physics.md's 3.6 m x 0.90 m aft foil the craft
    sits close to its neutral point (sum of S a x over the foils ~ +9 m^3/rad before downwash) and
    the open-loop longitudinal modes include a slow divergent oscillation (+0.071 +- 0.086j 1/s with
    d(eps)/d(alpha) = 0.3). Like real conventional designs we give the aft foil more area, 4.5 m
    span (4.05 m^2, AR 5.0, trim C_L ~ 0.24 instead of 0.30), which adds a modest static margin.
    Longitudinal eigenvalues at trim (40 kn, h0 = 1.9 m, z/theta/u/w/q): -9.00, -4.95, -0.148,
    -0.013 +- 0.090j 1/s: all stable, the slow oscillatory (phugoid/height) pair only lightly
    damped. The aft incidence 4.6 deg keeps the trim flaps below 0.2 deg.

    Laterally the open-loop craft is unstable (roll-sway divergence, +0.91 1/s): the struts' side
    force acts ~5 m below the CG, so a rolled craft slips towards the low side and the strut force
    rolls it further, like an inverted pendulum on the struts (negative roll stiffness ~ W z_cp =
    3.6 MN m/rad against ~0.03 MN m/rad from the foils' depth factor). Fully submerged craft rely on
    the ACS for roll; symmetric flight stays exactly symmetric in the core (paired summation).

    Args:
        **overrides: Fields of :class:`CraftParams` to replace.

    Returns:
        The parameter set.
    """
    xf, xa = 4.35, -10.15
    foils = (
        FoilParams(name="fwd_port", x=xf, y=-1.5, z=_FOIL_Z, span=3.0, chord=1.25, effective_span=6.0,
                   incidence=4.9 * DEG, n_strips=5, actuator=0),
        FoilParams(name="fwd_stbd", x=xf, y=1.5, z=_FOIL_Z, span=3.0, chord=1.25, effective_span=6.0,
                   incidence=4.9 * DEG, n_strips=5, actuator=1),
        FoilParams(name="aft", x=xa, y=0.0, z=_FOIL_Z, span=4.5, chord=0.90, incidence=4.6 * DEG,
                   n_strips=5, actuator=2),
    )
    struts = (
        StrutParams(name="fwd_port", x=xf, y=-1.5, z_root=_KEEL_Z, z_tip=_FOIL_Z, chord=0.90),
        StrutParams(name="fwd_stbd", x=xf, y=1.5, z_root=_KEEL_Z, z_tip=_FOIL_Z, chord=0.90),
        StrutParams(name="aft", x=xa, y=0.0, z_root=_KEEL_Z, z_tip=_FOIL_Z, chord=1.00, steerable=True),
    )
    kw: dict[str, object] = dict(
        name="REF-70",
        mass=MassParams(mass=_M, ixx=_M * (0.35 * _B) ** 2, iyy=_M * (0.25 * _L) ** 2, izz=_M * (0.27 * _L) ** 2),
        foils=foils,
        struts=struts,
    )
    kw.update(overrides)
    return CraftParams(**kw)  # type: ignore[arg-type]


def ref70_canard(**overrides: object) -> CraftParams:
    """REF-70 canard variant (Tucumcari/Jetfoil-like, 30/70): foil rows swapped (estimates).

    Single 3.6 m x 0.90 m foil forward on the steerable bow strut (rudder), split 6.0 m x 1.25 m
    foil aft on two struts. The CG sits 14.5 m x 0.3 behind the bow foil (x_f = +10.15 m,
    x_a = -4.35 m). Downwash acts on the aft (split) foil. Propulsion at the stern.

    Open loop this variant is longitudinally unstable (slow real divergences of +0.19 1/s and
    +0.04 1/s at 40 kn, plus the roll-sway divergence +0.97 1/s common to both sets): a small bow foil
    is not enough of a canard to give static margin with these areas. It trims and flies under
    closed-loop control; no parameter was tuned for its open-loop stability.

    Args:
        **overrides: Fields of :class:`CraftParams` to replace.

    Returns:
        The parameter set.
    """
    xf, xa = 10.15, -4.35
    foils = (
        FoilParams(name="aft_port", x=xa, y=-1.5, z=_FOIL_Z, span=3.0, chord=1.25, effective_span=6.0,
                   incidence=5.0 * DEG, n_strips=5, actuator=0),
        FoilParams(name="aft_stbd", x=xa, y=1.5, z=_FOIL_Z, span=3.0, chord=1.25, effective_span=6.0,
                   incidence=5.0 * DEG, n_strips=5, actuator=1),
        FoilParams(name="bow", x=xf, y=0.0, z=_FOIL_Z, span=3.6, chord=0.90, incidence=5.0 * DEG,
                   n_strips=6, actuator=2),
    )
    struts = (
        StrutParams(name="aft_port", x=xa, y=-1.5, z_root=_KEEL_Z, z_tip=_FOIL_Z, chord=0.90),
        StrutParams(name="aft_stbd", x=xa, y=1.5, z_root=_KEEL_Z, z_tip=_FOIL_Z, chord=0.90),
        StrutParams(name="bow", x=xf, y=0.0, z_root=_KEEL_Z, z_tip=_FOIL_Z, chord=1.00, steerable=True),
    )
    kw: dict[str, object] = dict(
        name="REF-70-canard",
        mass=MassParams(mass=_M, ixx=_M * (0.35 * _B) ** 2, iyy=_M * (0.25 * _L) ** 2, izz=_M * (0.27 * _L) ** 2),
        foils=foils,
        struts=struts,
        sensors=SensorParams(bow_sensor=(11.0, 0.0, 0.0)),
    )
    kw.update(overrides)
    return CraftParams(**kw)  # type: ignore[arg-type]
