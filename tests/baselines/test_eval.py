import json

import numpy as np
import pytest

from baselines.acs_policy import AcsPolicy, TrimPolicy
from baselines.cli_eval import main as eval_main
from baselines.evaluate import METRIC_KEYS, evaluate
from hydrofoil_env.constants import DEG, FOOT, KNOT
from hydrofoil_env.control.acs import NS_ACS


@pytest.fixture(scope="module")
def sea_runs():
    kw = dict(sea="shaped_noise", sea_state="4", heading=0.0, speed=40 * KNOT, duration=60.0, seed=2)
    return evaluate("acs", **kw), evaluate("none", **kw)


def test_acs_beats_trim_hold_in_a_fixed_sea(sea_runs):
    acs, none = sea_runs
    a, n = acs.metrics, none.metrics
    # trim held, the craft cannot fly sea state 4 for long: it crashes (here it capsizes after ~48 s;
    # without the 5-s sea ramp-in it slammed at 5 s, a start inside a crest); statistics cover its
    # foilborne time only. The ACS flies the whole minute without a broach or contact, and smoother.
    assert n["terminated"] and n["termination_cause"] in ("capsize", "hull_slam") and n["terminated_at_s"] < 60.0
    assert n["foilborne_s"] == n["terminated_at_s"]
    assert not a["terminated"] and a["termination_cause"] is None and a["foilborne_s"] == pytest.approx(60.0)
    assert a["hull_contacts"] == 0 and a["broaches"] == 0
    assert a["rms_heave_m"] < 0.15 and a["rms_accel_steering_mps2"] < 1.5
    # ACS / trim-held heave: 0.43 with quasi-steady foils, 0.51 with the downwash delay and wave inertia
    # (the default since they damp the trim-held craft's heave too: 0.204 -> 0.162 m)
    assert a["rms_heave_m"] < 0.6 * n["rms_heave_m"] and a["rms_accel_steering_mps2"] < n["rms_accel_steering_mps2"]


def test_metrics_have_every_key(sea_runs):
    for r in sea_runs:
        assert set(METRIC_KEYS) <= set(r.metrics)
        if r.metrics["rms_accel_steering_mps2"] is not None:  # None: crashed before the warm-up ended
            assert r.metrics["rms_accel_steering_ftps2"] == pytest.approx(r.metrics["rms_accel_steering_mps2"] / FOOT)
    assert sea_runs[0].metrics["rms_accel_steering_mps2"] is not None


def test_short_sea_state_4_run_lands_in_a_sane_range(sea_runs):
    m = sea_runs[0].metrics
    assert 0.4 < m["rms_accel_steering_mps2"] < 1.5  # paper, upper SS4: 1.08 m/s^2
    assert 0.2 < m["accel_peak_hz"] < 1.5
    assert 0.1 < m["rms_pitch_deg"] < 1.5
    assert m["sig_accel_steering_g"] < 0.3
    assert m["min_foil_depth_m"] > 0.3 and m["min_keel_clearance_m"] > 0.3


def test_policy_predict_protocol_and_episode_start():
    pol = AcsPolicy()
    obs = np.zeros((2, 11))
    obs[:, 9] = pol.bow_height
    obs[:, 10] = pol.speed_setpoint
    act, st = pol.predict(obs)
    assert act.shape == (2, 5) and st.shape == (2, NS_ACS)
    obs2 = obs.copy()
    obs2[0, 9] += 1.0
    _, st2 = pol.predict(obs2, st)
    _, st3 = pol.predict(obs, st2, episode_start=np.array([True, False]))
    np.testing.assert_allclose(st3[0], pol.predict(obs[:1])[1][0])
    a1, _ = AcsPolicy(output="action").predict(obs[0])
    assert a1.shape == (4,) and a1.dtype == np.float32 and np.all(np.abs(a1) <= 1)
    t, _ = TrimPolicy().predict(obs)
    np.testing.assert_allclose(t, np.repeat(pol.trim.command[None], 2, 0))
    with pytest.raises(ValueError, match="observation"):
        pol.predict(np.zeros(10))


def test_turn_banks_as_coordinated():
    r = 3.0 * DEG
    m = evaluate("acs", sea="calm", duration=40.0, turn_rate=r, turn_start=5.0, warmup=5.0).metrics
    trj_phi = m["mean_bank_deg"]
    assert trj_phi == pytest.approx(np.degrees(np.arctan(40 * KNOT * r / 9.80665)), rel=0.2)
    assert m["heading_change_deg"] == pytest.approx(3.0 * 35.0, rel=0.15)
    assert not m["terminated"]


def test_evaluate_errors_name_the_argument():
    with pytest.raises(ValueError, match="controller"):
        evaluate("/no/such/model.zip", duration=20.0)
    with pytest.raises(ValueError, match="acs_tuning"):
        evaluate("acs", acs_tuning="stiff", duration=20.0)
    with pytest.raises(ValueError, match="wave_height"):
        evaluate("acs", sea="regular", duration=20.0)


def test_cli_json_and_table(tmp_path, capsys):
    out = tmp_path / "r.json"
    rc = eval_main(["--controller", "acs", "--sea", "regular", "--wave-height-ft", "3", "--wave-length-ft", "150",
                    "--heading-deg", "0", "180", "--duration-s", "20", "--warmup-s", "5", "--json", str(out),
                    "--no-progress"])
    assert rc == 0
    runs = json.loads(out.read_text())["runs"]
    assert len(runs) == 2 and [r["heading_deg"] for r in runs] == [0.0, 180.0]
    for r in runs:
        assert set(METRIC_KEYS) <= set(r)
    assert "a_rms ft/s2" in capsys.readouterr().out


@pytest.mark.parametrize("argv, name", [
    (["--speed-kn", "-5"], "--speed-kn"),
    (["--duration-s", "0"], "--duration-s"),
    (["--sea-state", "11"], "--sea-state"),
    (["--controller", "nope.zip"], "--controller"),
    (["--heading-deg", "nan"], "--heading-deg"),
])
def test_cli_bad_arguments_name_the_parameter(argv, name, capsys):
    with pytest.raises(SystemExit) as e:
        eval_main(argv + ["--duration-s", "5"] if "--duration-s" not in argv else argv)
    assert e.value.code == 2
    assert name in capsys.readouterr().err
