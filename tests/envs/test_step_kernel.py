"""The fused step kernel returns what the spec says: sensors, observation, reward terms, info, episode end."""

from __future__ import annotations

import numpy as np
import pytest
from envhelpers import make

from hydrofoil_env.craft.layout import D_KEEL_CLEAR, D_SENS, D_STRIP_H, IPHI, IPSI, ITHETA, N_SENS, SENSOR_NAMES
from hydrofoil_env.envs import spaces
from hydrofoil_env.envs.mdp import MAX_PITCH, MAX_ROLL, STEP_INFO_KEYS
from hydrofoil_env.envs.rewards import REWARD_TERMS, RewardWeights
from hydrofoil_env.sim import CoreState, evaluate

S = {k: SENSOR_NAMES.index(k) for k in ("az_steering", "bow_height", "speed")}


@pytest.mark.parametrize("kwargs", [dict(sea_state=5), dict(sensor_noise=True, control="residual")],
                         ids=["rough", "noise-residual"])
def test_step_outputs_follow_the_formulas(kwargs):
    env = make(**kwargs)
    env.reset(seed=3)
    b = env.unwrapped.batch
    w = RewardWeights()
    rng = np.random.default_rng(0)
    checked = 0
    for _ in range(80):
        u_prev = b.u.copy()
        obs, reward, term, trunc, info = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        assert list(info) == list(STEP_INFO_KEYS)
        x, u, t = b.x[0], b.u[0], float(b.time[0])
        _, d = evaluate(b.model, CoreState(b.x, b.aux), b.u, b.sea.view, b.time, zeta_bound=b.sea.zb)
        clean = d[0, D_SENS:D_SENS + N_SENS]
        # info: physical quantities at the new instant (the end-state diagnostics = evaluate there)
        assert info["az_steering"] == clean[S["az_steering"]] and info["speed"] == clean[S["speed"]]
        assert info["bow_height"] == clean[S["bow_height"]]
        assert info["height_error"] == clean[S["bow_height"]] - b.h_set[0]
        assert info["roll"] == x[IPHI] and info["pitch"] == x[ITHETA] and info["time"] == t
        assert info["keel_clearance"] == d[0, D_KEEL_CLEAR]
        foil = b.model.foil_of_strip.astype(int)
        for k in range(3):
            np.testing.assert_allclose(info["foil_submergence"][k], d[0, D_STRIP_H + np.flatnonzero(foil == k)].mean(),
                                       rtol=1e-14, atol=1e-14)
        # observation from the measured sensors (noisy when sensor_noise)
        np.testing.assert_array_equal(obs, spaces.observe(b.measured, b.x, b.h_set, b.v_set, b.psi_ref, b.scales)[0])
        if b.cfg.sensor_noise:
            assert not np.array_equal(b.measured[0], clean)
        else:
            assert np.array_equal(b.measured[0], clean)
        assert obs[11] == np.float32(((x[IPSI] - b.psi_ref[0] + np.pi) % (2 * np.pi) - np.pi) / 0.1)
        # reward terms (rewards.py table) and their sum
        lim = b.limits
        terms = {
            "reward_alive": w.alive,
            "reward_comfort": -w.comfort * (info["az_steering"] / w.acc_scale) ** 2,
            "reward_height": -w.height * (info["height_error"] / w.height_scale) ** 2,
            "reward_attitude": -w.attitude * ((x[IPHI] / w.roll_scale) ** 2
                                              + ((x[ITHETA] - b.theta0[0]) / w.pitch_scale) ** 2),
            "reward_ctrl": -w.ctrl * np.mean((u[:4] / lim) ** 2),
            "reward_ctrl_rate": -w.ctrl_rate * np.mean(((u[:4] - u_prev[0, :4]) / lim) ** 2),
            "reward_broach": -w.broach * info["broached"].sum(),
            "reward_hull": -w.hull * float(info["hull_contact"]),
            "reward_crash": -w.crash * float(term),
        }
        for k in REWARD_TERMS:
            assert info[k] == pytest.approx(terms[k], rel=1e-12, abs=1e-15), k
        assert reward == pytest.approx(sum(info[k] for k in REWARD_TERMS), rel=1e-12, abs=1e-12)
        # episode end
        capsize = abs(x[IPHI]) > MAX_ROLL or abs(x[ITHETA] - b.theta0[0]) > MAX_PITCH
        assert info["capsize"] == capsize and info["crash"] == term
        assert term == (info["capsize"] or info["hull_slam"] or info["flight_lost"] or info["numerical_failure"])
        checked += 1
        if term or trunc:
            break
    assert checked >= 5
