"""design_acs: the ACS designed for a craft's own linearisation keeps REF-70's closed-loop poles (issue 20)."""

from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from hydrofoil_env.control.acs import acs_params
from hydrofoil_env.control.design import CONTROL_POWER_REF70, closed_loop, control_power, design_acs
from hydrofoil_env.craft import build_model, ref70
from hydrofoil_env.craft.craft_file import load_craft, shipped_craft_path
from hydrofoil_env.sim.trim import trim

_LAT = ("phi", "v", "p", "r", "d_rudder", "u_prev_3", "int_r")


def _poles(cl, group: str) -> np.ndarray:
    """Finite continuous-equivalent poles of one symmetry group, without the z < 0 (sample-alternating) ones.

    Calm-water flight is symmetric, so each closed-loop eigenvector is either symmetric (longitudinal:
    heave, pitch, speed) or antisymmetric (lateral: roll, sway, yaw); the group is read off the eigenvector.
    """
    ix = {k: i for i, k in enumerate(cl.names)}
    vals, vecs = np.linalg.eig(cl.phi)
    out = []
    for z, v in zip(vals, vecs.T, strict=True):
        if abs(z) < 1e-9 or (abs(z.imag) < 1e-12 and z.real < 0.0):
            continue
        v = v / np.linalg.norm(v)
        lat = np.linalg.norm(np.r_[v[[ix[k] for k in _LAT]], v[ix["d_port"]] - v[ix["d_stbd"]],
                                   v[ix["u_prev_0"]] - v[ix["u_prev_1"]]])
        if (lat > 0.5) == (group == "lateral"):
            out.append(np.log(complex(z)) / cl.dt)
    return np.array(out)


def _distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Relative distances |a_i - b_j| / |b_j| of the best one-to-one pairing of two pole sets."""
    cost = np.abs(a[:, None] - b[None, :]) / np.abs(b[None, :])
    r, c = linear_sum_assignment(cost)
    assert r.size == min(a.size, b.size) == max(a.size, b.size)
    return cost[r, c]


def _heave_pitch(cl) -> np.ndarray:
    """The heave and pitch loops' poles (longitudinal, faster than the speed/integrator modes at < 0.7 1/s)."""
    s = _poles(cl, "longitudinal")
    return s[s.real < -0.7]


def _heavier_params():
    """REF-70 with mass and inertias x1.3 and foil spans x1.14 (the README's 92-ton sister)."""
    p = load_craft(shipped_craft_path("ref70"))
    mass = replace(p.mass, **{k: 1.3 * getattr(p.mass, k) for k in ("mass", "ixx", "iyy", "izz")})
    foils = tuple(replace(f, span=1.14 * f.span,
                          effective_span=None if f.effective_span is None else 1.14 * f.effective_span)
                  for f in p.foils)
    return replace(p, name="REF-90", mass=mass, foils=foils)


@pytest.fixture(scope="module")
def heavier():
    """The heavier variant's model and trim."""
    m = build_model(_heavier_params())
    return m, trim(m)


@pytest.fixture(scope="module")
def ref_cl(ref_model, ref_trim):
    return closed_loop(ref_model, ref_trim, acs_params(ref_model))


def test_ref70_control_power_constant_matches_linearisation(ref_model, ref_trim):
    pw = control_power(ref_model, ref_trim)
    for name in ("roll", "yaw", "throttle", "heave_damping"):
        assert getattr(pw, name) == pytest.approx(getattr(CONTROL_POWER_REF70, name), rel=1e-4), name
    np.testing.assert_allclose(pw.flap, CONTROL_POWER_REF70.flap, rtol=0.02)
    # the documented plant of acs_params (step 7): 9.1 1/s^2, 4.1 1/s^2, 0.87 m/s^2 per unit
    assert (round(pw.roll, 1), round(pw.yaw, 1), round(pw.throttle, 2)) == (9.1, 4.1, 0.87)


@pytest.mark.parametrize("tuning", ["default", "paper"])
def test_ref70_designed_equals_ref70_gains(ref_model, ref_trim, tuning):
    p_ref = acs_params(ref_model, tuning=tuning)
    p = design_acs(ref_model, tuning=tuning, trim_result=ref_trim)
    for name in ("k_phi", "k_p", "k_r", "k_ri", "k_u", "k_ui", "k_h", "k_theta", "k_q", "k_a"):
        assert getattr(p, name) == pytest.approx(getattr(p_ref, name), rel=1e-4), name
    assert p.k_hdot == p_ref.k_hdot == 0.0 and p.tuning == tuning
    cl, cl_ref = closed_loop(ref_model, ref_trim, p), closed_loop(ref_model, ref_trim, p_ref)
    s, s_ref = (c.s[np.abs(c.z) > 0] for c in (cl, cl_ref))
    # the only difference is the allocation (FLAP_POWER_REF70 is 0.3 % off today's linearisation) ...
    assert _distance(s, s_ref).max() < 0.015
    # ... with REF-70's allocation the designed loop is REF-70's to the constants' rounding
    cl_same = closed_loop(ref_model, ref_trim, replace(p, alloc=p_ref.alloc))
    assert _distance(cl_same.s[np.abs(cl_same.z) > 0], s_ref).max() < 1e-4


def test_heavier_variant_designed_poles_closer_to_ref70(heavier, ref_cl):
    m, tr = heavier
    p_ref, p = acs_params(m), design_acs(m, trim_result=tr)
    cl_ref, cl = closed_loop(m, tr, p_ref), closed_loop(m, tr, p)
    assert cl.stable and cl_ref.stable
    target = _heave_pitch(ref_cl)
    assert target.size == 5  # heave pair, slow pitch root, fast pitch pair (with the servo)
    d_ref, d = _distance(_heave_pitch(cl_ref), target), _distance(_heave_pitch(cl), target)
    assert d.sum() < 0.9 * d_ref.sum(), (d, d_ref)
    # the heave pair (the slowest of the five) at least twice as close
    heave = np.argmin(np.abs(target))
    near = lambda cl_: _heave_pitch(cl_)[np.argmin(np.abs(_heave_pitch(cl_) - target[heave]))]  # noqa: E731
    assert abs(near(cl) - target[heave]) < 0.5 * abs(near(cl_ref) - target[heave])
    # the lateral and speed loops (gains scaled by the control-power ratios) are closer too
    lat_t = _poles(ref_cl, "lateral")
    assert _distance(_poles(cl, "lateral"), lat_t).sum() < _distance(_poles(cl_ref, "lateral"), lat_t).sum()
    # 30 % more mass on 14 % more span: less power per unit mass, so larger gains and allocation
    pw = control_power(m, tr)
    assert pw.roll < CONTROL_POWER_REF70.roll and pw.yaw < CONTROL_POWER_REF70.yaw
    assert p.k_r / p_ref.k_r == pytest.approx(CONTROL_POWER_REF70.yaw / pw.yaw, rel=1e-12)
    assert p.k_u / p_ref.k_u == pytest.approx(CONTROL_POWER_REF70.throttle / pw.throttle, rel=1e-12)
    assert p.k_r / p_ref.k_r > 1.2 and p.k_u / p_ref.k_u > 1.2
    assert np.abs(np.asarray(p.alloc)).sum() > np.abs(np.asarray(p_ref.alloc)).sum()
    assert p.k_hdot == pytest.approx(CONTROL_POWER_REF70.heave_damping - pw.heave_damping)
    assert p.k_hdot > 0.2


def test_weaker_control_surfaces_get_proportionally_larger_gains(ref_model, ref_trim, ref_cl):
    base = ref70()
    # flaps 30 % less effective: 30 % less roll and flap power, gains and allocation x 1/0.7
    weak_flaps = replace(base, foils=tuple(replace(f, flap_effectiveness=0.7 * f.flap_effectiveness)
                                           for f in base.foils))
    m = build_model(weak_flaps)
    tr = trim(m)
    pw = control_power(m, tr)
    assert pw.roll / CONTROL_POWER_REF70.roll == pytest.approx(0.7, rel=0.02)
    p, p0 = design_acs(m, trim_result=tr), design_acs(ref_model, trim_result=ref_trim)
    assert p.k_phi / p0.k_phi == pytest.approx(1 / 0.7, rel=0.02)
    assert p.k_p / p0.k_p == pytest.approx(1 / 0.7, rel=0.02)
    np.testing.assert_allclose(np.asarray(p.alloc) * 0.7, p0.alloc, rtol=0.03)
    assert (p.k_r, p.k_u) == pytest.approx((p0.k_r, p0.k_u), rel=0.02)  # rudder and throttle unchanged
    # a rudder strut of 60 % chord: less yaw power, larger rudder gains, lateral poles back near REF-70's
    struts = tuple(replace(s, chord=0.6 * s.chord) if s.steerable else s for s in base.struts)
    m = build_model(replace(base, struts=struts))
    tr = trim(m)
    pw = control_power(m, tr)
    ratio = CONTROL_POWER_REF70.yaw / pw.yaw
    assert ratio > 1.1  # the side force falls less than the chord (a shorter chord has a higher aspect ratio)
    p, p_ref = design_acs(m, trim_result=tr), acs_params(m)
    assert (p.k_r / p_ref.k_r, p.k_ri / p_ref.k_ri) == pytest.approx((ratio, ratio), rel=1e-12)
    assert p.k_phi == pytest.approx(p_ref.k_phi, rel=0.1)  # (a smaller strut: less added roll inertia, 5 %)
    lat_t = _poles(ref_cl, "lateral")
    d = _distance(_poles(closed_loop(m, tr, p), "lateral"), lat_t).sum()
    d_ref = _distance(_poles(closed_loop(m, tr, p_ref), "lateral"), lat_t).sum()
    assert d < d_ref


def test_design_acs_checks_its_arguments(ref_model):
    with pytest.raises(ValueError, match="tuning"):
        design_acs(ref_model, tuning="fast")
    assert design_acs(ref70()) == design_acs(ref_model)  # CraftParams or CraftModel alike


def test_one_rule_picks_the_acs_in_every_face():
    """REF-70 keeps its tuned gains bit for bit; another craft flies design_acs in the evaluator's
    AcsPolicy and in the env's residual mode alike (residual with a zero action = the ACS)."""
    import gymnasium as gym

    import hydrofoil_env  # noqa: F401
    from baselines.acs_policy import AcsPolicy
    from hydrofoil_env.control.acs import acs_params
    from hydrofoil_env.control.design import acs_for_craft, is_ref70
    from hydrofoil_env.craft.params import ref70

    ref = build_model(ref70())
    p, which = acs_for_craft(ref)
    assert which == "ref70" and p == acs_params(ref) and is_ref70(None) and is_ref70(ref70())
    heavier = _heavier_params()
    big = build_model(heavier)
    assert not is_ref70(heavier) and not is_ref70(big)
    pol = AcsPolicy(heavier)
    designed = design_acs(pol.model, trim_result=pol.trim)
    assert pol.params == designed and acs_for_craft(pol.model, trim_result=pol.trim) == (designed, "designed")
    env = gym.make("hydrofoil_env/Seakeeping-v0", craft=heavier, control="residual")
    assert env.unwrapped._batch.acs_p == design_acs(big)
    assert AcsPolicy(ref70()).params == acs_params(ref)


def test_ref70_with_noisy_sensors_is_ref70():
    """Sensor noise and lag do not change which gains REF-70 flies; a moved bow sensor does."""
    from hydrofoil_env.control.design import is_ref70
    from hydrofoil_env.craft.model import build_model
    from hydrofoil_env.craft.params import SensorParams, ref70

    noisy = ref70(sensors=SensorParams(height_noise=0.025, gyro_noise=1e-3, speed_noise=0.05, lag=0.02))
    assert is_ref70(noisy) and is_ref70(build_model(noisy))
    moved = ref70(sensors=SensorParams(bow_sensor=(11.0, 0.0, 0.0)))
    assert not is_ref70(moved) and not is_ref70(build_model(moved))
