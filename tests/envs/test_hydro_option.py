"""The env's ``hydro`` option: the foil-model options a craft flies, validated, recorded in full, one code path."""

import dataclasses

import numpy as np
import pytest
from envhelpers import make

from hydrofoil_env.craft.model import P_DW_DELAY, P_WAVE_INERTIA, CraftModel, build_model, foil_terms
from hydrofoil_env.craft.params import HydroParams, hydro_record, ref70, ref70_canard
from hydrofoil_env.envs.mdp import make_config

OFF = {"downwash_delay": False, "wave_inertia": False}


def _rollout(env, n=30):
    obs, _ = env.reset(seed=11)
    rng = np.random.default_rng(2)
    out = [obs]
    for _ in range(n):
        obs, r, term, trunc, _ = env.step(rng.uniform(-0.3, 0.3, 4).astype(np.float32))
        out += [obs, np.array([r])]
        if term or trunc:
            break
    return np.concatenate(out)


def test_config_records_every_option_in_effect():
    assert make_config().hydro == hydro_record(ref70().hydro)
    cfg = make_config(hydro=OFF)
    assert cfg.hydro == {**hydro_record(ref70().hydro), **OFF}
    assert set(cfg.hydro) == {f.name for f in dataclasses.fields(HydroParams)}
    assert make_config(craft="ref70_canard", hydro={"cl_max": 1.0}).hydro["cl_max"] == 1.0


def test_the_options_reach_the_kernel():
    for opts, flags in (({}, (1.0, 1.0)), (OFF, (0.0, 0.0)), ({"wave_inertia": False}, (1.0, 0.0))):
        m = make(hydro=opts).unwrapped._batch.model
        assert (m.scal[P_DW_DELAY], m.scal[P_WAVE_INERTIA]) == flags, opts


def test_hydro_flies_as_the_same_craft_given_as_parameters():
    """``hydro=`` is the craft's HydroParams replaced: bit-identical to passing that CraftParams."""
    params = dataclasses.replace(ref70(), hydro=dataclasses.replace(ref70().hydro, **OFF))
    kw = dict(sea="spectral", control="residual", heading_deg=30.0)
    a = _rollout(make(hydro=OFF, **kw))
    assert np.array_equal(a, _rollout(make(craft=params, **kw)))
    assert not np.array_equal(a, _rollout(make(**kw)))  # and the terms change the flight


@pytest.mark.parametrize("bad, needle", [
    ({"nope": 1}, "unknown HydroParams options"),
    ({"wave_inertia": 1}, "wave_inertia must be True or False"),
    ({"cl_max": 50.0}, "cl_max must be in"),
    ({"unsteady_lift": "sears", "lift_lag_chords": 2.0}, "replaces the lag"),
    ([("wave_inertia", False)], "hydro must be a mapping"),
])
def test_bad_options_are_refused_naming_hydro(bad, needle):
    with pytest.raises(ValueError, match=needle) as exc:
        make(hydro=bad)
    assert str(exc.value).startswith("hydro")


def test_named_craft_flies_its_own_sensor_stations():
    """The canard's bow sensor (11 m forward) is the env's as it is the evaluator's: one model of each craft."""
    for name, factory in (("ref70", ref70), ("ref70_canard", ref70_canard)):
        env_model = make(craft=name).unwrapped._batch.model
        ref = build_model(factory())
        for field in CraftModel._fields:
            assert np.array_equal(getattr(env_model, field), getattr(ref, field)), (name, field)


def test_foil_terms_label():
    assert foil_terms(build_model(ref70())) == "quasi_steady+downwash_delay+wave_inertia"
    assert foil_terms(build_model(dataclasses.replace(ref70(), hydro=HydroParams(**OFF)))) == "quasi_steady"
    sears = HydroParams(unsteady_lift="theodorsen_sears", downwash_delay=False, wave_inertia=True)
    assert foil_terms(build_model(dataclasses.replace(ref70(), hydro=sears))) == "theodorsen_sears+wave_inertia"


def test_a_pickled_env_keeps_the_options_it_was_made_with():
    """The env copies its kwargs: a caller editing its dict afterwards changes neither the env nor a pickle of it."""
    import pickle

    from hydrofoil_env.envs.hydrofoil import HydrofoilEnv

    opts = dict(OFF)
    env = HydrofoilEnv(hydro=opts)
    opts["wave_inertia"] = True
    back = pickle.loads(pickle.dumps(env))
    for e in (env, back):
        assert e.config.hydro["wave_inertia"] is False and e._batch.model.scal[P_WAVE_INERTIA] == 0.0
