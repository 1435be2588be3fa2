"""Invalid keyword arguments, reset options and actions raise clear errors naming them."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from envhelpers import ENV_ID, make, make_vec


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(sea="stormy"), "sea must be one of"),
    (dict(spectrum="foo"), "spectrum must be one of"),
    (dict(control="auto"), "control must be one of"),
    (dict(speed_kn=60.0), "speed_kn must be in"),
    (dict(speed_kn=float("nan")), "speed_kn must be a finite"),
    (dict(heading_deg=400.0), "heading_deg must be in"),
    (dict(heading_deg=(30.0, 10.0)), "heading_deg range"),
    (dict(sea_state=12), "sea_state must be one of"),
    (dict(sea_state=4, hs_m=2.0), "at most one of"),
    (dict(hs_m=-1.0), "hs_m must be in"),
    (dict(agent_hz=33.0), "agent_hz"),
    (dict(craft="ekranoplan"), "craft must be one of"),
    (dict(reward_weights={"comfortt": 1.0}), "unknown keys"),
    (dict(reward_weights={"comfort": -1.0}), "comfort"),
    (dict(sensor_noise="yes"), "sensor_noise"),
    (dict(n_components=0), "n_components"),
    (dict(spectrum="ittc", wind_speed_kn=20.0), "wind_speed_kn"),
])
def test_invalid_kwargs(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make(ENV_ID, **kwargs)


def test_invalid_render_mode():
    from hydrofoil_env.envs import HydrofoilEnv, HydrofoilVectorEnv

    with pytest.raises(ValueError, match="render_mode"):
        HydrofoilEnv(render_mode="ascii")
    with pytest.raises(ValueError, match="render_mode"):
        HydrofoilVectorEnv(2, render_mode="human")


def test_unknown_kwarg_names_it():
    with pytest.raises(TypeError, match="speed_knots"):
        gym.make(ENV_ID, speed_knots=40.0)


@pytest.mark.parametrize(("options", "match"), [
    ({"sea_stat": 3}, "unknown reset options"),
    ({"heading_deg": "north"}, "heading_deg"),
    ({"speed_kn": (40.0, 50.0)}, "speed_kn"),
    ({"sea_state": 3, "hs_m": 1.0}, "at most one of"),
    ({"hs_m": float("inf")}, "hs_m"),
])
def test_invalid_options(options, match):
    env = make()
    with pytest.raises(ValueError, match=match):
        env.reset(seed=0, options=options)


def test_valid_options_change_the_episode():
    env = make()
    env.reset(seed=0, options={"heading_deg": 90.0, "speed_kn": 35.0, "hs_m": 1.0})
    b = env.unwrapped.batch
    assert b.v_set[0] == pytest.approx(35.0 * 1852 / 3600)
    assert b.episodes[0].values["hs_m"] == 1.0
    env.reset(seed=0, options={"heading_deg": (-30.0, 30.0), "sea_state": (2, 4)})
    v = b.episodes[0].values
    assert -30.0 <= v["heading_deg"] <= 30.0 and 2 <= v["sea_state"] <= 4


@pytest.mark.parametrize(("action", "match"), [
    (np.array([np.nan, 0, 0, 0], np.float32), r"action\[0\] \(delta_port\) must be finite"),
    (np.array([0, 0, np.inf, 0], np.float32), r"action\[2\] \(delta_single\) must be finite"),
    (np.zeros(3, np.float32), "shape"),
    (np.zeros((1, 4), np.float32), "shape"),
    ("up", "numeric"),
])
def test_invalid_actions(action, match):
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.step(action)


def test_invalid_vector_actions_and_order():
    venv = make_vec(2)
    with pytest.raises(gym.error.ResetNeeded):
        venv.step(np.zeros((2, 4), np.float32))
    venv.reset(seed=0)
    a = np.zeros((2, 4), np.float32)
    a[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"action\[1, 3\] \(delta_rudder\)"):
        venv.step(a)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros(4, np.float32))
    env = gym.make(ENV_ID).unwrapped
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(4, np.float32))


def test_out_of_box_actions_are_clipped():
    e1, e2 = make(), make()
    e1.reset(seed=0)
    e2.reset(seed=0)
    o1 = e1.step(np.array([5.0, -7.0, 1.0, 2.0], np.float32))[0]
    o2 = e2.step(np.array([1.0, -1.0, 1.0, 1.0], np.float32))[0]
    assert np.array_equal(o1, o2)
