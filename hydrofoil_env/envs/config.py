"""The env's configuration and episodes: validated options, ranges, the episode draw (kn, deg, ft at the edge)."""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import DEG, deg_to_rad, ft_to_m, kn_to_mps
from ..craft.params import CraftParams, hydro_record, with_hydro
from ..sea.core_view import SEA_RAMP_S
from ..sea.factory import GENERATORS, make_spectrum_from_selectors
from ..sea.spectra import SPECTRA, WaveSpectrum
from ..sim.core import PHYSICS_DT, SEA_SAMPLINGS
from ..validation import check_choice, check_int, check_range
from .rewards import REWARD_TERMS, RewardWeights, make_weights

CRAFTS = ("ref70", "ref70_canard")
"""Named craft variants (:func:`~hydrofoil_env.craft.params.ref70`, :func:`~hydrofoil_env.craft.params.ref70_canard`).

The ``craft`` option also takes the path of a ``.toml`` craft file (read and validated when the
env is made, :func:`hydrofoil_env.craft.craft_file.load_craft`) or a
:class:`~hydrofoil_env.craft.params.CraftParams`. Such a craft flies with its own sensor stations;
its sensor noise is the env's, as for the named ones (none, or :data:`SENSOR_NOISE_RMS` with
``sensor_noise=True``), and its sensor lag must be 0.
"""

ENV_COMPONENTS = 100
"""Default components of the env's spectral sea (the analysis tools and ``hydrofoil-eval`` use 200).

``python benchmarks/components_accuracy.py`` (ACS, 40 kn, upper sea state 4 head sea, 24 seeds x 300
s, env sampling; measured with the earlier equal-energy bins, ``spectral_binning="equal_energy"``):
the mean RMS steering-station acceleration of the seeds that kept flying is 1.1673 +- 0.0080 m/s^2
at 100 components, 1.1709 +- 0.0039 at 200 and 1.1615 +- 0.0059 at 400 (no trend beyond the standard
errors); the acceleration's third-octave band powers are within 0.99 dB of those at 400 components
(200: 1.21 dB, 64: 2.01 dB). What fewer components do change: a sum of N equal-energy random-phase
cosines is lighter-tailed than a Gaussian sea (kurtosis 3 - 3 / (2 N)): the elevation exceeds 4
sigma 13 % less often at N = 100, 7 % at 200, 3.4 % at 400 (exact, by inverting its characteristic
function J0(sigma sqrt(2 / N) t)^N), and one episode's RMS varies more from seed to seed. The
default encounter bins (:mod:`hydrofoil_env.sea.spectral`) have unequal line energies (about 0.6 N
equal lines' worth): 4-sigma exceedances 20.8 % below Gaussian at 100, 10.8 % at 200, and their 0.03
Hz band PSD is within 3.3 dB at 100 (1.4 dB at 200) in a 30-min head-sea record. Pass
``n_components=200`` or more for extreme-event statistics.
"""

ENV_SEA_SAMPLING = "call"
"""Default ``sea_sampling`` of the env: one sea sample per agent step, held over its RK4 steps
(:data:`hydrofoil_env.sim.core.SEA_SAMPLINGS`; RMS steering-station acceleration +1.1 % against the
exact sea in upper sea state 4, ``"step"`` +0.3 %; 2 sea samplings per agent step instead of 3)."""

SPEED_KN_RANGE = (32.0, 45.0)
"""Speeds at which both variants trim foilborne [kn] (outside: no trim, LinAlgError in the solver)."""

SENSOR_NOISE_RMS = {"height_noise": 0.025, "gyro_noise": 0.1 * DEG, "rate_noise": 0.05 * DEG,
                    "accel_noise": 0.05, "speed_noise": 0.05}
"""Sensor noise rms with ``sensor_noise=True`` [m, rad, rad/s, m/s^2, m/s] (estimates; physics.md 1.4: 2-3 cm)."""

EPISODE_KEYS = ("sea_state", "hs_m", "wind_speed_kn", "heading_deg", "speed_kn", "wave_height_ft",
                "wave_length_ft")
"""Per-episode conditions: keyword arguments and reset options; a (low, high) pair draws uniformly."""

SEA_SELECTORS = ("sea_state", "hs_m", "wind_speed_kn")

SHAPED_NOISE_CHUNK = 10.0
"""Seconds of shaped-noise table generated per extension [s]."""

INFO_KEYS = ("az_steering", "roll", "pitch", "bow_height", "height_error", "speed", "heading_error",
             "foil_submergence", "keel_clearance", "broached", "hull_contact", "saturated", "crash",
             "capsize", "hull_slam", "flight_lost", "numerical_failure", "sea_valid", "time")
"""Physical quantities in ``info`` (besides the reward terms), see :meth:`Batch.step`."""
STEP_INFO_KEYS = INFO_KEYS + REWARD_TERMS
"""``info`` keys of a step, in order (a reset has ``INFO_KEYS``)."""


# ---------------------------------------------------------------------------------------------
# configuration


def _is_range(v: object) -> bool:
    return isinstance(v, (tuple, list)) and len(v) == 2


def _check_value(name: str, v: object, lo: float, hi: float, unit: str) -> object:
    """A number in [lo, hi] or a (low, high) pair inside it; returned as float or (float, float)."""
    if _is_range(v):
        a = check_range(f"{name}[0]", v[0], lo, hi, unit=unit)  # type: ignore[index]
        b = check_range(f"{name}[1]", v[1], lo, hi, unit=unit)  # type: ignore[index]
        if a > b:
            raise ValueError(f"{name} range must have low <= high, got {v!r}")
        return (a, b)
    if isinstance(v, (tuple, list)):
        raise ValueError(f"{name} must be a number or a (low, high) pair, got {v!r}")
    if isinstance(v, bool):
        raise ValueError(f"{name} must be a number, got {v!r}")
    return check_range(name, v, lo, hi, unit=unit)  # type: ignore[arg-type]


def _check_sea_state(v: object) -> object:
    if _is_range(v):
        a, b = v  # type: ignore[misc]
        if not all(isinstance(k, (int, np.integer)) and not isinstance(k, bool) and 0 <= k <= 8 for k in (a, b)) \
                or a > b:
            raise ValueError(f"sea_state range must be two integers 0 <= low <= high <= 8, got {v!r}")
        return (int(a), int(b))
    if isinstance(v, bool) or not isinstance(v, (int, np.integer, str)):
        raise ValueError(f"sea_state must be 0-8, 'upper-N' or an (low, high) integer pair, got {v!r}")
    from ..sea.sea_states import sea_state_hs_tp

    sea_state_hs_tp(v)  # validates, naming sea_state
    return int(v) if isinstance(v, (int, np.integer)) else v


_LIMITS = {
    "hs_m": (0.0, 14.0, "m"),
    "wind_speed_kn": (0.0, 40.0, "kn"),  # Neumann Hs <= 13.3 m, inside the hs_m range
    "heading_deg": (-180.0, 180.0, "deg"),
    "speed_kn": (*SPEED_KN_RANGE, "kn"),
    "wave_height_ft": (0.01, 30.0, "ft"),
    "wave_length_ft": (10.0, 2000.0, "ft"),
}


def _check_episode_value(key: str, v: object, name: str | None = None) -> object:
    if key == "sea_state":
        return _check_sea_state(v)
    lo, hi, unit = _LIMITS[key]
    return _check_value(name or key, v, lo, hi, unit)


@dataclass(frozen=True, slots=True, kw_only=True)
class EnvConfig:
    """Validated environment configuration (see :func:`make_config` for the arguments)."""

    sea: str
    spectrum: str
    episode: dict  # EPISODE_KEYS -> value or (low, high) or None
    control: str
    agent_hz: float
    physics_dt: float
    n_substeps: int
    max_episode_steps: int | None
    sensor_noise: bool
    craft: str | CraftParams  # a name of CRAFTS, or the parameters (a craft file is read by make_config)
    reward_weights: RewardWeights
    residual_scale: float
    n_components: int
    acs_tuning: str
    sea_sampling: str
    sea_ramp_s: float
    hydro_overrides: dict  # HydroParams options replaced on the craft's own (the ``hydro`` argument)

    @property
    def craft_params(self) -> CraftParams:
        """The craft flown: its parameters with :attr:`hydro_overrides` applied (sensors as the craft's own)."""
        return with_hydro(_craft_base(self.craft), self.hydro_overrides)

    @property
    def hydro(self) -> dict[str, Any]:
        """Every foil-model option in effect (:func:`~hydrofoil_env.craft.params.hydro_record`)."""
        return hydro_record(self.craft_params.hydro)

    @property
    def dt(self) -> float:
        """Agent step = physics_dt * n_substeps [s]."""
        return self.physics_dt * self.n_substeps


def make_config(*, sea: str = "spectral", spectrum: str = "neumann", sea_state: object = None,
                hs_m: object = None, wind_speed_kn: object = None, wave_height_ft: object = 5.0,
                wave_length_ft: object = 75.0, heading_deg: object = 0.0, speed_kn: object = 40.0,
                control: str = "direct", agent_hz: float = 20.0, physics_dt: float = PHYSICS_DT,
                max_episode_steps: int | None = None, sensor_noise: bool = False,
                craft: str | os.PathLike | CraftParams = "ref70",
                reward_weights: RewardWeights | dict | None = None, residual_scale: float = 0.25,
                n_components: int = ENV_COMPONENTS, acs_tuning: str = "default",
                sea_sampling: str = ENV_SEA_SAMPLING, sea_ramp_s: float = SEA_RAMP_S,
                hydro: dict | None = None) -> EnvConfig:
    """Validate the environment keyword arguments (units in the names); see ``HydrofoilEnv``.

    Raises:
        ValueError: naming the offending argument.
    """
    check_choice("sea", sea, GENERATORS)
    check_choice("spectrum", spectrum, SPECTRA)
    check_choice("control", control, ("direct", "residual"))
    craft = _check_craft(craft)
    with_hydro(_craft_base(craft), hydro)  # validates, naming hydro
    hydro = dict(hydro or {})
    if not isinstance(sensor_noise, (bool, np.bool_)):
        raise ValueError(f"sensor_noise must be True or False, got {sensor_noise!r}")
    agent_hz = check_range("agent_hz", agent_hz, 0.1, 1000.0, unit="Hz")
    physics_dt = check_range("physics_dt", physics_dt, 1e-4, 0.05, unit="s")
    n_sub = int(round(1.0 / (agent_hz * physics_dt)))
    if n_sub < 1 or abs(n_sub * physics_dt * agent_hz - 1.0) > 1e-9:
        raise ValueError(f"agent_hz = {agent_hz:g} Hz must divide the physics rate 1/physics_dt = "
                         f"{1.0 / physics_dt:g} Hz into a whole number of steps")
    if max_episode_steps is not None and (isinstance(max_episode_steps, bool) or not isinstance(
            max_episode_steps, (int, np.integer)) or max_episode_steps < 1):
        raise ValueError(f"max_episode_steps must be a positive integer or None, got {max_episode_steps!r}")
    residual_scale = check_range("residual_scale", residual_scale, 0.0, 2.0)
    n_components = check_int("n_components", n_components, 1, 5000)
    if not isinstance(acs_tuning, str):
        raise ValueError(f"acs_tuning must be a string, got {acs_tuning!r}")
    check_choice("sea_sampling", sea_sampling, SEA_SAMPLINGS)
    sea_ramp_s = check_range("sea_ramp_s", sea_ramp_s, 0.0, 600.0, unit="s")
    given = [k for k, v in (("sea_state", sea_state), ("hs_m", hs_m), ("wind_speed_kn", wind_speed_kn))
             if v is not None]
    if len(given) > 1:
        raise ValueError(f"give at most one of sea_state, hs_m, wind_speed_kn, got {given}")
    if wind_speed_kn is not None and spectrum != "neumann" and spectrum != "pierson_moskowitz":
        raise ValueError(f"wind_speed_kn needs spectrum='neumann' or 'pierson_moskowitz', got {spectrum!r}")
    raw = dict(sea_state=sea_state, hs_m=hs_m, wind_speed_kn=wind_speed_kn, heading_deg=heading_deg,
               speed_kn=speed_kn, wave_height_ft=wave_height_ft, wave_length_ft=wave_length_ft)
    episode = {k: (None if v is None else _check_episode_value(k, v)) for k, v in raw.items()}
    if not given:
        episode["sea_state"] = "upper-4"
    for k in ("heading_deg", "speed_kn", "wave_height_ft", "wave_length_ft"):
        if episode[k] is None:
            raise ValueError(f"{k} must not be None")
    return EnvConfig(sea=sea, spectrum=spectrum, episode=episode, control=control, agent_hz=agent_hz,
                     physics_dt=physics_dt, n_substeps=n_sub, max_episode_steps=max_episode_steps,
                     sensor_noise=bool(sensor_noise), craft=craft, reward_weights=make_weights(reward_weights),
                     residual_scale=residual_scale, n_components=n_components, acs_tuning=acs_tuning,
                     sea_sampling=sea_sampling, sea_ramp_s=sea_ramp_s, hydro_overrides=hydro)


def _craft_base(craft: str | CraftParams) -> CraftParams:
    """The parameters of a checked ``craft`` (a name of :data:`CRAFTS` or the parameters as they are)."""
    from ..craft.craft_file import resolve_craft

    return resolve_craft(craft)


def _check_craft(craft: object) -> str | CraftParams:
    """A name of :data:`CRAFTS` as it is; a craft file read and validated; a CraftParams as it is."""
    if isinstance(craft, str) and craft in CRAFTS:
        return craft
    if isinstance(craft, CraftParams):
        return craft
    if isinstance(craft, (str, os.PathLike)) and (str(craft).lower().endswith(".toml") or os.path.isfile(craft)):
        from ..craft.craft_file import load_craft

        try:
            return load_craft(craft)
        except ValueError as exc:
            raise ValueError(f"craft: {exc}") from None
    raise ValueError(f"craft must be one of {', '.join(map(repr, CRAFTS))}, the path of a .toml craft file "
                     f"or a CraftParams, got {craft!r}")


def merge_options(cfg: EnvConfig, options: dict[str, Any] | None, *, allow: tuple[str, ...] = ()) -> dict:
    """The episode conditions of one reset: the config's, overridden by ``options``.

    A sea selector in ``options`` (sea_state, hs_m or wind_speed_kn) replaces the config's selector.

    Raises:
        ValueError: for an unknown option or a bad value (naming it).
    """
    ep = dict(cfg.episode)
    if options is None:
        return ep
    if not isinstance(options, dict):
        raise ValueError(f"options must be a dict or None, got {type(options).__name__}")
    bad = sorted(set(options) - set(EPISODE_KEYS) - set(allow))
    if bad:
        raise ValueError(f"unknown reset options {bad}; allowed: {sorted(EPISODE_KEYS + allow)}")
    sel = [k for k in SEA_SELECTORS if options.get(k) is not None]
    if len(sel) > 1:
        raise ValueError(f"give at most one of sea_state, hs_m, wind_speed_kn in options, got {sel}")
    if sel:
        for k in SEA_SELECTORS:
            ep[k] = None
    for k in EPISODE_KEYS:
        if k in options and options[k] is not None:
            ep[k] = _check_episode_value(k, options[k], f"options[{k!r}]")
    if ep.get("wind_speed_kn") is not None and cfg.spectrum not in ("neumann", "pierson_moskowitz"):
        raise ValueError(f"wind_speed_kn needs spectrum='neumann' or 'pierson_moskowitz', got {cfg.spectrum!r}")
    return ep


class Episode:
    """Concrete conditions of one episode (SI)."""

    __slots__ = ("spectrum", "heading", "speed", "wave_height", "wave_length", "values")

    def __init__(self, spectrum: WaveSpectrum | None, heading: float, speed: float, wave_height: float,
                 wave_length: float, values: dict) -> None:
        self.spectrum = spectrum
        self.heading = heading
        self.speed = speed
        self.wave_height = wave_height
        self.wave_length = wave_length
        self.values = values


def draw_episode(cfg: EnvConfig, ep: dict, rng: np.random.Generator) -> Episode:
    """Resolve ranges (uniform draws from ``rng``, always in ``EPISODE_KEYS`` order) and convert to SI."""
    vals: dict[str, Any] = {}
    for k in EPISODE_KEYS:
        v = ep.get(k)
        if v is None:
            vals[k] = None
        elif _is_range(v):
            if k == "sea_state":
                vals[k] = int(rng.integers(v[0], v[1] + 1))
            else:
                vals[k] = float(rng.uniform(v[0], v[1]))
        else:
            vals[k] = v
    spectrum = None
    if cfg.sea in ("spectral", "shaped_noise"):
        hs = vals["hs_m"]
        wind = vals["wind_speed_kn"]
        spectrum = make_spectrum_from_selectors(cfg.spectrum, sea_state=vals["sea_state"], hs=hs,
                                                wind_speed=None if wind is None else kn_to_mps(wind))
    return Episode(spectrum, deg_to_rad(vals["heading_deg"]), kn_to_mps(vals["speed_kn"]),
                   ft_to_m(vals["wave_height_ft"]), ft_to_m(vals["wave_length_ft"]), vals)
