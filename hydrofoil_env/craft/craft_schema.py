"""The craft-file schema: every key of a craft file, its unit, range and the dataclass field it fills.

One table per parameter dataclass of :mod:`hydrofoil_env.craft.params`; the reader and the writer
(:mod:`hydrofoil_env.craft.craft_file`) both walk these tables, so a key is defined once. The
ranges are those of the dataclasses (a test pins that every field is covered).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..constants import DEG, KNOT
from .params import (
    AirParams,
    CraftParams,
    FoilParams,
    HullParams,
    HydroParams,
    MassParams,
    PropulsionParams,
    SensorParams,
    ServoParams,
    StrutParams,
)
from .unsteady import UNSTEADY_LIFT_MODELS

SERVO_KEYS = ("port_flap", "stbd_flap", "single_flap", "rudder")
"""Sub-tables of ``[servos]``, in actuator order 0-3 (split-foil port and starboard flaps, single-foil flap, rudder)."""

_INF = math.inf



@dataclass(frozen=True, slots=True)
class _Key:
    """One key of a table: the file key (unit suffix included) and the dataclass attribute it sets.

    ``lo``/``hi`` are in SI (the dataclass's own ranges); the file value times ``factor`` is SI.
    """

    key: str
    attr: str
    kind: str  # float, int, bool, str, vec3, span
    unit: str
    doc: str
    lo: float = -_INF
    hi: float = _INF
    lo_open: bool = False
    hi_open: bool = False
    factor: float = 1.0
    si_key: str | None = None
    si_unit: str = ""
    rng: str = ""  # the range for the file's comment when other keys bound it
    choices: tuple[str, ...] = ()  # the allowed values of a str key (empty = any string)
    optional: bool = False  # a file may leave the key out (the dataclass default applies; files of older releases)


def _num(key: str, attr: str, unit: str, doc: str, lo: float = -_INF, hi: float = _INF, *,
         lo_open: bool = False, hi_open: bool = False) -> _Key:
    return _Key(key, attr, "float", unit, doc, lo, hi, lo_open, hi_open)


def _pos(key: str, attr: str, unit: str, doc: str) -> _Key:
    return _num(key, attr, unit, doc, 0.0, _INF, lo_open=True)


def _angle(base: str, attr: str, doc: str, lo: float = -_INF, hi: float = _INF, *, lo_open: bool = False,
           rate: bool = False) -> _Key:
    """An angle [deg] (or angular rate [deg/s]) in the file, radians inside; ``lo``/``hi`` in rad (rad/s)."""
    if rate:
        return _Key(f"{base}_deg_per_s", attr, "float", "deg/s", doc, lo, hi, lo_open, False, DEG,
                    f"{base}_rad_per_s", "rad/s")
    return _Key(f"{base}_deg", attr, "float", "deg", doc, lo, hi, lo_open, False, DEG, f"{base}_rad", "rad")


def _speed(base: str, attr: str, doc: str, lo: float = -_INF, hi: float = _INF, *, lo_open: bool = False) -> _Key:
    """A speed [kn] in the file, m/s inside; ``lo``/``hi`` in m/s."""
    return _Key(f"{base}_kn", attr, "float", "kn", doc, lo, hi, lo_open, False, KNOT, f"{base}_m_per_s", "m/s")


def _int(key: str, attr: str, doc: str, lo: int, hi: int) -> _Key:
    return _Key(key, attr, "int", "", doc, lo, hi)


def _flag(key: str, attr: str, doc: str) -> _Key:
    return _Key(key, attr, "bool", "", doc)


def _text(key: str, attr: str, doc: str) -> _Key:
    return _Key(key, attr, "str", "", doc)


def _choice(key: str, attr: str, doc: str, choices: tuple[str, ...], *, optional: bool = False) -> _Key:
    """A string key restricted to ``choices``."""
    return _Key(key, attr, "str", "", doc, choices=choices, optional=optional)


def _vec3(key: str, attr: str, doc: str) -> _Key:
    return _Key(key, attr, "vec3", "m", doc)


# ---------------------------------------------------------------------------------------------------
# the schema (ranges are those of the dataclasses in params.py; tests pin that every field is covered)

_TOP = (
    _text("name", "name", "label of the craft"),
    _speed("design_speed", "design_speed", "design foilborne speed", 1.0, 60.0),
    _num("design_depth_m", "design_depth", "m", "design calm-water foil submergence h0", 0.1, 20.0),
)

_MASS = (
    _pos("mass_kg", "mass", "kg", "craft mass"),
    _pos("ixx_kgm2", "ixx", "kg m^2", "roll moment of inertia about the CG"),
    _pos("iyy_kgm2", "iyy", "kg m^2", "pitch moment of inertia about the CG"),
    _pos("izz_kgm2", "izz", "kg m^2", "yaw moment of inertia about the CG"),
    _Key("ixz_kgm2", "ixz", "float", "kg m^2", "roll-yaw product of inertia", rng="|ixz| <= 0.99 sqrt(ixx izz)"),
)

_FOIL = (
    _text("name", "name", "label"),
    _num("x_m", "x", "m", "quarter-chord position forward of the CG"),
    _num("y_m", "y", "m", "spanwise centre, starboard of the CG"),
    _Key("z_m", "z", "float", "m", "quarter-chord depth below the CG", 0.0, 50.0, True, rng="in (keel_z_m, 50] m"),
    _pos("span_m", "span", "m", "span of this foil (or half of a split foil)"),
    _pos("chord_m", "chord", "m", "chord"),
    _Key("effective_span_m", "effective_span", "span", "m", "span setting the aspect ratio (split foil: both halves)",
         0.0, 1e3, rng='in [span_m, 1000] m, or "span" (= span_m)'),
    _angle("incidence", "incidence", "zero-lift-line incidence to body x", -15 * DEG, 15 * DEG),
    _num("flap_effectiveness", "flap_effectiveness", "", "tau = d(alpha_0)/d(delta) of the flap", 0.0, 1.0),
    _num("thickness_ratio", "thickness_ratio", "", "section t/c", 0.0, 0.3),
    _num("oswald", "oswald", "", "span efficiency e (induced drag)", 0.3, 1.0, lo_open=True),
    _int("n_strips", "n_strips", "spanwise strips", 5, 64),
    _int("actuator", "actuator", "flap actuator: 0 split port, 1 split starboard, 2 single foil", 0, 2),
)

_STRUT = (
    _text("name", "name", "label"),
    _num("x_m", "x", "m", "quarter-chord position forward of the CG"),
    _num("y_m", "y", "m", "position starboard of the CG"),
    _Key("z_root_m", "z_root", "float", "m", "depth below the CG where the strut meets the hull", rng="<= keel_z_m"),
    _Key("z_tip_m", "z_tip", "float", "m", "depth below the CG where the strut meets its foil (the nearest in plan)",
         -_INF, 60.0, rng="in [z_m of its foil, 60] m"),
    _pos("chord_m", "chord", "m", "chord"),
    _num("thickness_ratio", "thickness_ratio", "", "section t/c", 0.0, 0.3),
    _num("aspect_factor", "aspect_factor", "", "effective aspect ratio = aspect_factor * wetted depth / chord",
         0.5, 2.0),
    _num("cp_fraction", "cp_fraction", "", "centre of pressure below the surface / wetted depth", 0.1, 0.9),
    _angle("vent_sideslip", "vent_sideslip", "ventilation inception sideslip", 0.0, 45 * DEG, lo_open=True),
    _num("rewet_ratio", "rewet_ratio", "", "re-wets below rewet_ratio * vent_sideslip", 0.0, 1.0),
    _num("vent_factor", "vent_factor", "", "side-force fraction left when ventilated", 0.0, 1.0),
    _flag("steerable", "steerable", "true for the rudder strut (exactly one)"),
)

_HULL = (
    _pos("length_m", "length", "m", "keel length"),
    _pos("beam_m", "beam", "m", "maximum beam"),
    _num("keel_z_m", "keel_z", "m", "keel depth below the CG"),
    _num("x_bow_m", "x_bow", "m", "forward end of the keel, forward of the CG"),
    _int("n_stations", "n_stations", "strips along the keel", 2, 64),
    _angle("deadrise_fwd", "deadrise_fwd", "deadrise at the bow", 1 * DEG, 45 * DEG),
    _angle("deadrise_aft", "deadrise_aft", "deadrise at the stern", 1 * DEG, 45 * DEG),
    _num("friction_coeff", "friction_coeff", "", "drag coefficient on the wetted girth", 0.0, 1.0),
    _num("damping_n_s_per_m2", "damping", "N s/m^2", "linear heave damping per wetted metre of keel", 0.0, 1e8),
)

_PROPULSION = (
    _pos("thrust_design_n", "thrust_design", "N", "full-throttle thrust at the design speed"),
    _speed("design_speed", "design_speed", "speed of the thrust curve's design point", 0.0, _INF, lo_open=True),
    _num("slope", "slope", "", "relative thrust loss per unit U/U_d", 0.0, 0.99),
    _num("x_m", "x", "m", "thrust point forward of the CG"),
    _num("z_m", "z", "m", "thrust point below the CG"),
    _flag("variable_nozzle", "variable_nozzle", "variable-area nozzle thrust curve"),
)

_SERVO = (
    _num("time_constant_s", "time_constant", "s", "first-order lag time constant", 1e-3, 10.0),
    _angle("rate_limit", "rate_limit", "maximum rate", 0.0, _INF, lo_open=True, rate=True),
    _angle("position_limit", "position_limit", "maximum |deflection|", 0.0, 45 * DEG, lo_open=True),
)

_SENSORS = (
    _vec3("bow_sensor_m", "bow_sensor", "bow height sensor [x, y, z] from the CG"),
    _vec3("steering_station_m", "steering_station", "steering-station accelerometer [x, y, z]"),
    _vec3("fwd_station_m", "fwd_station", "forward accelerometer [x, y, z]"),
    _vec3("aft_station_m", "aft_station", "aft accelerometer [x, y, z]"),
    _num("height_noise_m", "height_noise", "m", "bow height noise rms", 0.0, 1e3),
    _angle("gyro_noise", "gyro_noise", "vertical-gyro noise rms", 0.0, 1e3),
    _angle("rate_noise", "rate_noise", "rate-gyro noise rms", 0.0, 1e3, rate=True),
    _num("accel_noise_m_per_s2", "accel_noise", "m/s^2", "accelerometer noise rms", 0.0, 1e3),
    _num("speed_noise_m_per_s", "speed_noise", "m/s", "speed-log noise rms", 0.0, 1e3),
    _num("lag_s", "lag", "s", "first-order lag of every sensor (0 = none)", 0.0, 1e3),
)

_HYDRO = (
    _num("cl_max", "cl_max", "", "lift-coefficient cap |C_L|", 0.1, 3.0),
    _num("downwash", "downwash", "", "d(epsilon)/d(alpha) of the front foil at the rear foil", 0.0, 0.9),
    _flag("froude_factor", "froude_factor", "finite-Froude (Hough & Moran) depth factor"),
    _flag("wave_drag", "wave_drag", "2-D submerged-vortex wave drag"),
    _num("flap_drag", "flap_drag", "", "flap drag coefficient per (delta / 10 deg)^2", 0.0, 1.0),
    _num("vent_inception_chords", "vent_inception", "chords", "a wetted strip ventilates below this h/c", 0.0, 1.0),
    _Key("rewet_depth_chords", "rewet_depth", "float", "chords", "a ventilated strip re-wets above this h/c", 0.0,
         5.0, rng="in [vent_inception_chords, 5] chords"),
    _angle("rewet_alpha", "rewet_alpha", "... and below this |alpha_eff|", 0.0, 30 * DEG),
    _num("vent_lift_factor", "vent_lift_factor", "", "ventilated lift / wetted lift", 0.0, 1.0),
    _num("proximity_depth_chords", "proximity_depth", "chords",
         "wetted strips blend to the ventilated lift below this h/c", 0.0, 5.0),
    _num("emergence_depth_chords", "emergence_depth", "chords", "lift ramps to zero from this h/c to 0", 1e-3, 1.0),
    _num("lift_lag_chords", "lift_lag_chords", "chords", "unsteady-lift lag tau = lift_lag_chords * c / U (0 = off)",
         0.0, 20.0),
    _choice("unsteady_lift", "unsteady_lift", "unsteady lift per strip (optional key; sears: 2-state Sears filter, "
            "theodorsen_sears: Sears on the gust, Theodorsen on the motion, both lift_lag_chords = 0; "
            "lag: lift_lag_chords > 0)", UNSTEADY_LIFT_MODELS, optional=True),
    _Key("downwash_delay", "downwash_delay", "bool", "", "transport delay l/U of the downwash at the rear foil "
         "(4th-order Pade; optional key, default true)", optional=True),
    _Key("wave_inertia", "wave_inertia", "bool", "", "added mass x orbital acceleration at each strip "
         "(optional key, default true)", optional=True),
)

_AIR = (
    _num("frontal_area_m2", "frontal_area", "m^2", "frontal area", 0.0, 1e4),
    _num("side_area_m2", "side_area", "m^2", "lateral area", 0.0, 1e4),
    _num("cd_front", "cd_front", "", "frontal drag coefficient", 0.0, 1e4),
    _num("cd_side", "cd_side", "", "lateral drag coefficient", 0.0, 1e4),
    _num("z_m", "z", "m", "centre of pressure below the CG (negative = above)"),
)

_TABLES: tuple[tuple[str, type, tuple[_Key, ...]], ...] = (
    ("mass", MassParams, _MASS),
    ("hull", HullParams, _HULL),
    ("propulsion", PropulsionParams, _PROPULSION),
    ("sensors", SensorParams, _SENSORS),
    ("hydro", HydroParams, _HYDRO),
    ("air", AirParams, _AIR),
)
_TOP_KEYS = ("schema_version", "name", "design_speed_kn", "design_speed_m_per_s", "design_depth_m", "mass", "foils",
             "struts", "hull", "propulsion", "servos", "sensors", "hydro", "air")

SCHEMA: dict[type, tuple[_Key, ...]] = {
    CraftParams: _TOP, MassParams: _MASS, FoilParams: _FOIL, StrutParams: _STRUT, HullParams: _HULL,
    PropulsionParams: _PROPULSION, ServoParams: _SERVO, SensorParams: _SENSORS, HydroParams: _HYDRO, AirParams: _AIR,
}
"""The keys of each parameter dataclass (CraftParams: its scalar fields; its components are the tables)."""
