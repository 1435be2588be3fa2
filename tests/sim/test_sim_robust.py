"""Extreme but finite inputs never give NaN/inf; invalid states, commands and parameters raise clear errors."""

import dataclasses

import numpy as np
import pytest
from conftest import regular_head_sea

from hydrofoil_env.constants import DEG
from hydrofoil_env.craft import ref70
from hydrofoil_env.craft.params import FoilParams, MassParams, ServoParams
from hydrofoil_env.sea.core_view import calm_view
from hydrofoil_env.sim import CoreState, advance, evaluate, simulate, step, trim


def _finite(traj):
    for name in ("x", "sensors", "tau_foil", "tau_strut", "tau_hull", "tau_other", "strip_depth", "keel_clearance"):
        assert np.isfinite(getattr(traj, name)).all(), name


def _run(model, trimmed, x=None, cmd=None, sea=None, duration=5.0):
    st = trimmed.state if x is None else CoreState(x, trimmed.state.aux)
    return simulate(model, sea or calm_view(1), trimmed.command if cmd is None else cmd, duration, 0.01, initial=st)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_full_flap_both_ways(model, trimmed, sign):
    cmd = np.array([sign, sign, sign, sign, 1.0])  # far beyond the +-15 deg / +-10 deg limits
    traj = _run(model, trimmed, cmd=cmd)
    _finite(traj)
    assert np.abs(traj.delta[0, :, :3]).max() <= 15 * DEG + 1e-12
    assert np.abs(traj.delta[0, :, 3]).max() <= 10 * DEG + 1e-12
    assert traj.saturated[0].all(axis=0).all()


def test_zero_speed_floats_on_the_hull(model, trimmed):
    x = trimmed.state.x.copy()
    x[0, 6] = 0.0
    x[0, 2] = -0.5
    traj = _run(model, trimmed, x=x, cmd=np.array([0, 0, 0, 0, 0.0]), duration=10.0)
    _finite(traj)
    assert traj.hull_contact[0, -200:].all()
    assert abs(traj.x[0, -1, 8]) < 0.3  # settling, not exploding


def test_ninety_degree_roll_and_near_vertical_pitch(model, trimmed):
    x = trimmed.state.x.copy()
    x[0, 3] = 90 * DEG
    _finite(_run(model, trimmed, x=x))
    x = trimmed.state.x.copy()
    x[0, 4] = 90 * DEG  # the Euler singularity is guarded
    xd, d = evaluate(model, CoreState(x, trimmed.state.aux), trimmed.command, calm_view(1))
    assert np.isfinite(xd).all() and np.isfinite(d).all()
    _finite(_run(model, trimmed, x=x, duration=1.0))


def test_steep_waves_and_reverse_speed(model, trimmed):
    _finite(_run(model, trimmed, sea=regular_head_sea(1, height=3.0, length=21.0), duration=10.0))
    x = trimmed.state.x.copy()
    x[0, 6] = -5.0
    _finite(_run(model, trimmed, x=x, duration=2.0))


def test_invalid_states_and_commands_raise_naming_them(model, trimmed):
    x = trimmed.state.x.copy()
    x[0, 4] = np.nan
    with pytest.raises(ValueError, match="theta"):
        step(model, CoreState(x, trimmed.state.aux), trimmed.command, calm_view(1), 0.0, 0.01)
    x = trimmed.state.x.copy()
    x[0, 7] = np.inf
    with pytest.raises(ValueError, match="'v'"):
        simulate(model, calm_view(1), trimmed.command, 1.0, 0.01, initial=CoreState(x, trimmed.state.aux))
    with pytest.raises(ValueError, match="state.x must have shape"):
        step(model, CoreState(np.zeros((1, 5)), trimmed.state.aux), trimmed.command, calm_view(1), 0.0, 0.01)
    bad = trimmed.command.copy()
    bad[4] = 1.5
    with pytest.raises(ValueError, match="throttle"):
        step(model, trimmed.state, bad, calm_view(1), 0.0, 0.01)
    bad = trimmed.command.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match="delta_rudder"):
        step(model, trimmed.state, bad, calm_view(1), 0.0, 0.01)
    with pytest.raises(ValueError, match="dt"):
        step(model, trimmed.state, trimmed.command, calm_view(1), 0.0, -0.01)
    with pytest.raises(ValueError, match="n_steps"):
        advance(model, trimmed.state, trimmed.command, calm_view(1), 0.0, 0.01, -3)
    with pytest.raises(ValueError, match="sea view is for 2 craft"):
        step(model, trimmed.state, trimmed.command, calm_view(2), 0.0, 0.01)
    with pytest.raises(ValueError, match="speed"):
        trim(model, speed=-3.0)
    with pytest.raises(ValueError, match="trim did not converge"):
        trim(model, speed=4.0)


def test_invalid_parameters_raise_naming_them():
    with pytest.raises(ValueError, match="MassParams.mass"):
        MassParams(mass=-1.0, ixx=1.0, iyy=1.0, izz=1.0)
    with pytest.raises(ValueError, match="n_strips"):
        FoilParams(name="f", x=1.0, y=0.0, z=6.0, span=3.0, chord=1.0, n_strips=3)
    with pytest.raises(ValueError, match=r"FoilParams\('f'\).chord"):
        FoilParams(name="f", x=1.0, y=0.0, z=6.0, span=3.0, chord=0.0)
    with pytest.raises(ValueError, match="ServoParams.rate_limit"):
        ServoParams(rate_limit=0.0)
    p = ref70()
    with pytest.raises(ValueError, match="design_depth"):
        dataclasses.replace(p, design_depth=-1.0)
    with pytest.raises(ValueError, match="steerable"):
        dataclasses.replace(p, struts=tuple(dataclasses.replace(s, steerable=False) for s in p.struts))
    with pytest.raises(ValueError, match="keel_z"):
        dataclasses.replace(p, hull=dataclasses.replace(p.hull, keel_z=7.0))
    with pytest.raises(ValueError, match="ixz"):
        MassParams(mass=1.0, ixx=1.0, iyy=1.0, izz=1.0, ixz=5.0)
