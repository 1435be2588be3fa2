"""``HydrofoilEnv``: the Seakeeping environment as a Gymnasium ``Env`` (a batch of one over the MDP core)."""

from __future__ import annotations

import copy
from typing import Any

import gymnasium as gym
import numpy as np

from . import spaces
from .mdp import Batch, make_config

__all__ = ["HydrofoilEnv"]


class HydrofoilEnv(gym.Env):
    r"""Fly a fully-submerged-foil hydrofoil ship through waves with the best possible ride.

    ## Description
    A 6-DOF simulation of REF-70, the 70-ton, 40-kn preliminary-design ship of *Prediction of the
    Seakeeping Characteristics of Hydrofoil Ships* (conventional layout: a split forward foil on two
    struts with port and starboard flaps, an aft foil with one flap on the steerable aft strut), or
    its canard variant. Each foil is 5-6 spanwise strips with local orbital velocity, submergence
    under the instantaneous surface, depth factor, ventilation/broaching with hysteresis; struts
    give side force and ventilate; the hull only touches the water in a crash. Servos are first-order
    lags with rate and position limits. The sea is one of four generators (default: an earth-frame
    spectral sea of 100 components, valid through turns and speed changes).

    A fully submerged craft has no height stiffness and is laterally unstable: something must fly
    it. With ``control="direct"`` the agent commands the four surfaces itself; with
    ``control="residual"`` the paper's automatic control system (height hold from the bow sensor,
    pitch/roll stabilisation, yaw-rate feedback to the rudder, speed hold) flies the craft and the
    agent's action is added to its command, so a zero action reproduces the ACS baseline exactly.
    The task is ride comfort: small vertical acceleration at the steering station while holding
    height, without broaching the foils or touching the hull.

    The physics runs at ``1/physics_dt`` (default 40 Hz, RK4); the agent acts at ``agent_hz``
    (default 20 Hz), ``dt = physics_dt * n_substeps`` (0.05 s). The same batched core drives
    ``HydrofoilVectorEnv`` (``gym.make_vec(..., vectorization_mode="vector_entry_point")``) and the
    SB3 adapter ``HydrofoilSB3VecEnv``.

    ## Action Space
    ``Box(-1, 1, (4,), float32)``; each entry is scaled by its actuator's position limit (and by
    ``residual_scale`` in residual mode). Finite values outside [-1, 1] are clipped; NaN, inf or a
    wrong shape raise ``ValueError``.

    | Num | Action                                        | Min | Max | Unit (after scaling)   |
    |-----|-----------------------------------------------|-----|-----|------------------------|
    | 0   | forward-port flap, + trailing edge down       | -1  | 1   | angle (rad), +-15 deg  |
    | 1   | forward-starboard flap, + trailing edge down  | -1  | 1   | angle (rad), +-15 deg  |
    | 2   | aft (single-foil) flap, + trailing edge down  | -1  | 1   | angle (rad), +-15 deg  |
    | 3   | rudder (steerable strut)                      | -1  | 1   | angle (rad), +-10 deg  |

    The throttle is not an action: in direct mode it is held at the trim value, in residual mode
    the ACS speed hold sets it. (Canard variant: 0/1 are the aft split-foil flaps, 2 the bow flap.)

    ## Observation Space
    ``Box(-100, 100, (16,), float32)``, each channel ``(reading - offset) / scale``, clipped to the box. Readings 0-10
    are the measured sensors (with seeded noise when ``sensor_noise=True``), i.e. what the ACS uses.

    | Num | Observation                                           | Scale        | Unit     |
    |-----|-------------------------------------------------------|--------------|----------|
    | 0   | roll phi (vertical gyro), + starboard down            | 0.1          | rad      |
    | 1   | pitch theta (vertical gyro), + bow up                 | 0.05         | rad      |
    | 2   | roll rate p (rate gyro)                               | 0.2          | rad/s    |
    | 3   | pitch rate q (rate gyro)                              | 0.1          | rad/s    |
    | 4   | yaw rate r (yaw-rate gyro)                            | 0.05         | rad/s    |
    | 5   | vertical acceleration at the CG, + up                 | 2.0          | m/s^2    |
    | 6   | vertical acceleration at the steering station, + up   | 2.0          | m/s^2    |
    | 7   | vertical acceleration at the forward station, + up    | 2.0          | m/s^2    |
    | 8   | vertical acceleration at the aft station, + up        | 2.0          | m/s^2    |
    | 9   | bow height sensor minus set-point (trim reading)      | 0.5          | m        |
    | 10  | speed log minus speed set-point                       | 1.0          | m/s      |
    | 11  | heading error (heading minus course at reset)         | 0.1          | rad      |
    | 12  | forward-port flap position                            | its limit    | rad      |
    | 13  | forward-starboard flap position                       | its limit    | rad      |
    | 14  | aft flap position                                     | its limit    | rad      |
    | 15  | rudder position                                       | its limit    | rad      |

    Accelerometer readings are minus the body-z specific force minus g (0 in level flight).

    ## Rewards
    The reward is the sum of the terms below, each returned in ``info`` (``hydrofoil_env.envs.rewards``;
    weights via ``reward_weights={...}``). Physical inputs are the clean (noise-free) values.

    - ``reward_alive`` = +1 per step (keeps a flying craft's return positive; crashing never pays);
    - ``reward_comfort`` = -1.0 c5(a_z,steering / 2 m/s^2): ride comfort, the main term;
    - ``reward_height`` = -0.5 c5(bow-height error / 0.5 m);
    - ``reward_attitude`` = -0.1 (c5(phi / 0.1 rad) + c5((theta - theta_trim) / 0.05 rad));
    - ``reward_ctrl`` = -0.05 mean(c2(surface command / limit));
    - ``reward_ctrl_rate`` = -0.5 mean(c2(command change per step / limit));
    - ``reward_broach`` = -0.5 per foil with a strip out of the water;
    - ``reward_hull`` = -2.0 while the keel touches the water;
    - ``reward_crash`` = -50 on the step that terminates the episode.

    ``cN(v) = min(v^2, N^2)``: each squared term is capped (5 scales: 10 m/s^2, 2.5 m, 0.5 rad,
    0.25 rad; 2 actuator limits), so every step's reward lies in ``rewards.reward_bounds(weights)``,
    [-97.2, 1] with the default weights, whatever happens on a crashing step. In flight the caps do
    not bind.

    ``info`` also carries the physical quantities: ``az_steering`` [m/s^2], ``roll``, ``pitch``
    [rad], ``bow_height``, ``height_error`` [m], ``speed`` [m/s], ``heading_error`` [rad],
    ``foil_submergence`` (3,) mean strip submergence of each foil [m], ``keel_clearance`` [m],
    ``broached`` (3,) and ``hull_contact`` flags, ``saturated`` (4,) actuator flags, the crash
    causes (``capsize``, ``hull_slam``, ``flight_lost``, ``numerical_failure``, ``crash``),
    ``sea_valid`` and ``time`` [s].

    ## Starting State
    Trimmed level flight in calm-water equilibrium at the episode's speed (default 40 kn) and the
    design foil depth (1.9 m), heading 0, actuators at the trim command, entering a new sea
    realisation drawn from the episode's seed (the shaped-noise sea is regenerated at every reset,
    reusing its fitted filters when the conditions repeat). Randomness is in the sea, the
    randomised conditions (below) and, when on, the sensor noise.

    ## Episode End
    Termination (crash): capsize (|roll| > 30 deg or |pitch - trim| > 15 deg); hull slam (keel more
    than 0.5 m below the local surface, or vertical hull force above the weight); loss of foilborne
    flight (speed below 60 % of the set-point, or a foil's mean submergence below -0.25 m); a
    non-finite state or diagnostic (``numerical_failure``: the step is undone, the episode ends at
    the last finite state). These thresholds are the model's domain: quasi-steady foil and strut
    forces about a foilborne attitude; beyond them (a capsized, pitch-poled, hull-borne or
    off-cushion craft) nothing is claimed, so the episode ends on the step the state leaves it.
    Every ``info`` value is finite on every step (``benchmarks/fuzz_env.py`` counts them).
    Truncation: at the episode length (``max_episode_steps`` = 1000 steps = 50 s by
    default, through ``gym.make``'s TimeLimit; the vector env counts itself), or, for the
    shaped-noise sea only, when the craft leaves the condition the sea is valid for (speed more than
    0.5 m/s or course more than 5 deg from the fitted ones; ``info["sea_valid"]`` is False). Both flags can be
    set on the same step (as with Gymnasium's TimeLimit).

    ## Arguments
    ``gym.make("hydrofoil_env/Seakeeping-v0", **kwargs)``; units are in the names, values are checked
    and an invalid one raises ``ValueError`` naming it.

    | Parameter             | Type           | Default    | Description                                    |
    |-----------------------|----------------|------------|------------------------------------------------|
    | ``sea``               | str            | "spectral" | "calm", "regular", "shaped_noise", "spectral"  |
    | ``spectrum``          | str            | "neumann"  | "neumann", "pierson_moskowitz", "ittc", "jonswap" |
    | ``sea_state``         | int, str, pair | "upper-4"  | preset 0-8 or "upper-N"; (low, high): random   |
    | ``hs_m``              | float, pair    | None       | significant wave height [m] (not with sea_state) |
    | ``wind_speed_kn``     | float, pair    | None       | Neumann wind speed selecting Hs [kn] (not with sea_state) |
    | ``wave_height_ft``    | float, pair    | 5.0        | regular sea: height trough to crest [ft]       |
    | ``wave_length_ft``    | float, pair    | 75.0       | regular sea: wave length [ft]                  |
    | ``heading_deg``       | float, pair    | 0.0        | wave heading [deg], 0 head sea, 180 following  |
    | ``speed_kn``          | float, pair    | 40.0       | speed set-point and trim speed [kn], 32-45     |
    | ``control``           | str            | "direct"   | "direct" or "residual" (action + ACS command)  |
    | ``residual_scale``    | float          | 0.25       | residual: fraction of each limit per unit action |
    | ``acs_tuning``        | str            | "default"  | residual: ACS gains ("default" or "paper")     |
    | ``agent_hz``          | float          | 20.0       | agent rate [Hz]; must divide 1 / physics_dt    |
    | ``physics_dt``        | float          | 0.025      | RK4 step [s] (``sim.PHYSICS_DT``)              |
    | ``sea_sampling``      | str            | "call"     | sea per agent step ("call"), RK4 step, stage   |
    | ``sea_ramp_s``        | float          | 5.0        | sea ramped in from calm over this time [s], 0-600 |
    | ``sensor_noise``      | bool           | False      | seeded sensor noise (``SENSOR_NOISE_RMS``)     |
    | ``craft``             | str, path      | "ref70"    | "ref70", "ref70_canard", .toml file, CraftParams |
    | ``hydro``             | dict           | None       | foil-model options replaced (``HydroParams``)  |
    | ``reward_weights``    | dict           | None       | overrides of ``RewardWeights`` fields          |
    | ``n_components``      | int            | 100        | spectral sea: components per realisation       |
    | ``max_episode_steps`` | int or None    | None       | unwrapped env's own truncation (make: 1000)    |
    | ``render_mode``       | str or None    | None       | "rgb_array" or "human"                         |

    ``sea_sampling="call"`` samples the sea once per agent step (midpoint time, point positions
    predicted from the step start) and holds it over its RK4 steps and their stages; ``"step"`` once
    per RK4 step; ``"stage"`` at every stage (exact, 4th-order RK4). Both held forms have a
    2nd-order forcing error; against the exact sea (upper sea state 4, 40 kn, ACS) the RMS
    steering-station acceleration is +1.1 % with ``"call"`` and +0.3 % with ``"step"``. 100
    components give the RMS and third-octave spectrum of 400 within the seed-to-seed noise
    (``ENV_COMPONENTS``); extreme crests are a little rarer than with 200. The defaults are the fast
    training settings; ``hydrofoil-eval`` and ``simulate`` use 200 components and ``"step"``
    (``n_components=200, sea_sampling="step"`` gives the env their sea model and sampling). The sensors are always
    evaluated with the sea at the agent-step instant.

    Every episode starts at calm-water trim with the sea ramped in over ``sea_ramp_s`` seconds (a
    smoothstep on every elevation and orbital velocity the craft meets; ``SEA_RAMP_S``, the
    evaluator's default too), so no episode is decided at t = 0 by a crest or trough it starts in;
    ``sea_ramp_s=0`` starts in the full sea.

    The shaped-noise sea (paper eqs 11-16) is valid on a straight course at constant speed only.
    Sensor noise rms (estimates): bow height 2.5 cm, gyros 0.1 deg, rate gyros 0.05 deg/s,
    accelerometers 0.05 m/s^2, speed log 0.05 m/s.

    Your own craft: ``craft="my.toml"`` reads a craft file (``hydrofoil-craft export ref70 --out
    my.toml`` to start one, ``hydrofoil-craft check my.toml`` to trim it and see its poles;
    :mod:`hydrofoil_env.craft.craft_file`) when the env is made; a bad value raises ``ValueError``
    naming the key, its unit and range. The craft flies with its own geometry, mass, servos and
    sensor stations; its sensor noise is the env's (``sensor_noise``), its sensor lag must be 0, and
    it must trim foilborne at 40 kn and at every ``speed_kn`` asked for.

    ``hydro`` replaces options of the craft's foil model (:class:`~hydrofoil_env.craft.params.HydroParams`),
    e.g. ``hydro={"downwash_delay": False, "wave_inertia": False}`` flies the quasi-steady
    downwash without wave inertia that the policies shipped before these terms became the default
    were trained in (their metadata says so: :func:`baselines.load_policy` returns the kwarg).
    ``env.unwrapped.config.hydro`` lists every option in effect.

    Reset options (``env.reset(seed=..., options={...})``) set or randomise the conditions of that
    episode: ``sea_state``, ``hs_m``, ``wind_speed_kn``, ``heading_deg``, ``speed_kn``,
    ``wave_height_ft``, ``wave_length_ft``, each a value or a (low, high) range drawn uniformly
    from the episode's generator. A range given as a keyword argument randomises every episode
    (also the vector env's autoresets). Unknown options raise ``ValueError``.

    ## Version History
    - v0: initial version (straight course; REF-70 and canard; four sea generators; direct and
      residual control).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 20}

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self._kwargs = copy.deepcopy(kwargs)  # a caller's later edit of a dict kwarg must not reach a pickle
        self.config = make_config(**kwargs)
        self.metadata = {**self.metadata, "render_fps": int(round(self.config.agent_hz))}
        self._batch = Batch(self.config, 1)
        self.action_space = spaces.action_space()
        self.observation_space = spaces.observation_space()
        self.dt = self.config.dt
        self._viewer = None
        self._ready = False

    # pickling: rebuild from the constructor arguments, then restore the state arrays
    def __getstate__(self) -> dict:
        return {"kwargs": self._kwargs, "render_mode": self.render_mode, "batch": self._batch.__dict__,
                "np_random": self._np_random, "ready": self._ready}

    def __setstate__(self, state: dict) -> None:
        self.__init__(render_mode=state["render_mode"], **state["kwargs"])
        self._batch.__dict__.update(state["batch"])
        self._np_random = state["np_random"]
        self._ready = state["ready"]

    @property
    def batch(self) -> Batch:
        """The underlying batch of one (model, core state, sea view)."""
        return self._batch

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode (see the class docstring for the options)."""
        super().reset(seed=seed)
        obs, info = self._batch.reset_rows(np.array([0]), [self.np_random], options)
        self._ready = True
        if self.render_mode == "human":
            self.render()
        return obs[0], {k: v[0].item() if v.ndim == 1 else v[0] for k, v in info.items()}  # as step: Python scalars

    def step(self, action: Any):
        """One agent step (``dt`` seconds)."""
        if not self._ready:
            raise gym.error.ResetNeeded("call reset() before step()")
        a = spaces.validate_action(action, None)
        obs, reward, terminated, truncated = self._batch.step_arrays(a)
        if self.render_mode == "human":
            self.render()
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), self._batch.info_row(0)

    def render(self):
        """An RGB frame (``rgb_array``) or a window update (``human``)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        from .render import HumanViewer, render_frame

        b = self._batch
        t = float(b.time[0])
        if self.render_mode == "rgb_array":
            return render_frame(b.model, b.x[0], b.sea.view, 0, t)
        if self._viewer is None:
            self._viewer = HumanViewer()
        self._viewer.show(b.model, b.x[0], b.sea.view, 0, t, self.metadata["render_fps"])
        return None

    def close(self) -> None:
        """Close the render window, if any."""
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
