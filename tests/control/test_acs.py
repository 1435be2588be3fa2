import math

import numpy as np
import pytest

from hydrofoil_env.constants import DEG, G
from hydrofoil_env.control import acs
from hydrofoil_env.control.acs import (
    K_IH,
    K_IR,
    NS_ACS,
    AcsParams,
    acs_command,
    acs_params,
    acs_reset,
    bank_command,
    overtaking_weight,
    quartering_weight,
)
from hydrofoil_env.craft.layout import SENSOR_NAMES

TRIM = np.array([-0.0027, -0.0027, -0.0005, 0.0, 0.76])
U = 20.5778
H0 = 4.3


def level(n=1, **over):
    y = np.zeros((n, 11))
    y[:, SENSOR_NAMES.index("bow_height")] = H0
    y[:, SENSOR_NAMES.index("speed")] = U
    for k, v in over.items():
        y[:, SENSOR_NAMES.index(k)] = v
    return y


def test_sensor_columns_match_sensor_names():
    cols = (acs.M_PHI, acs.M_THETA, acs.M_P, acs.M_Q, acs.M_R, acs.M_AZ_CG, acs.M_AZ_STEER, acs.M_AZ_FWD,
            acs.M_AZ_AFT, acs.M_BOW, acs.M_SPEED)
    assert cols == tuple(range(len(SENSOR_NAMES)))
    assert SENSOR_NAMES[acs.M_BOW] == "bow_height" and SENSOR_NAMES[acs.M_AZ_STEER] == "az_steering"


def test_params_tunings_and_errors(ref_model):
    d = acs_params(ref_model)
    p = acs_params(ref_model, tuning="paper")
    assert d.tuning == "default" and p.tuning == "paper"
    assert p.k_theta < d.k_theta  # the paper tuning has the softer pitch loop
    assert d.flap_limit == pytest.approx(15 * DEG) and d.rudder_limit == pytest.approx(10 * DEG)
    assert d.sensor_x == pytest.approx(10.0)
    with pytest.raises(ValueError, match="tuning"):
        acs_params(ref_model, tuning="stiff")
    with pytest.raises(ValueError, match="k_h"):
        AcsParams(k_h=-1.0)
    with pytest.raises(ValueError, match="model_or_params"):
        acs_params(3.0)


def test_reset_shape_and_errors():
    p = acs_params()
    s = acs_reset(p, TRIM)
    assert s.shape == (1, NS_ACS)
    assert acs_reset(p, np.repeat(TRIM[None], 4, 0)).shape == (4, NS_ACS)
    with pytest.raises(ValueError, match="trim_command"):
        acs_reset(p, np.zeros(4))


def test_at_trim_the_command_is_the_trim_and_inputs_are_not_mutated():
    p = acs_params()
    s = acs_reset(p, TRIM)
    y = level(bow_height=H0 + p.height_bias)  # flying at the biased ride height
    sp = np.array([H0, 0.0, U])
    copies = (s.copy(), y.copy(), sp.copy())
    u, s2 = acs_command(p, s, y, sp, 0.05)
    np.testing.assert_allclose(u[0], TRIM, atol=1e-12)
    for a, b in zip((s, y, sp), copies, strict=True):
        np.testing.assert_array_equal(a, b)
    assert s2 is not s


def test_bad_shapes_name_the_argument():
    p = acs_params()
    s = acs_reset(p, TRIM)
    with pytest.raises(ValueError, match="measured"):
        acs_command(p, s, np.zeros((1, 10)), np.array([H0, 0, U]), 0.05)
    with pytest.raises(ValueError, match="setpoint"):
        acs_command(p, s, level(), np.array([H0, 0]), 0.05)
    with pytest.raises(ValueError, match="dt"):
        acs_command(p, s, level(), np.array([H0, 0, U]), 0.0)
    with pytest.raises(ValueError, match="state"):
        acs_command(p, s[:, :5], level(), np.array([H0, 0, U]), 0.05)


def test_symmetric_inputs_give_no_roll_or_yaw_command():
    p = acs_params()
    rng = np.random.default_rng(0)
    s = acs_reset(p, np.repeat(TRIM[None], 8, 0))
    for _ in range(50):
        y = level(8, theta=rng.normal(0, 0.02, 8), q=rng.normal(0, 0.05, 8), az_cg=rng.normal(0, 1, 8),
                  bow_height=H0 + rng.normal(0, 0.5, 8))
        u, s = acs_command(p, s, y, np.array([H0, 0.0, U]), 0.05)
        np.testing.assert_array_equal(u[:, 0], u[:, 1])
        np.testing.assert_array_equal(u[:, 3], 0.0)


def test_limits_respected_for_wild_inputs():
    p = acs_params()
    rng = np.random.default_rng(1)
    s = acs_reset(p, np.repeat(TRIM[None], 16, 0))
    for _ in range(100):
        y = rng.normal(0, 5, (16, 11))
        u, s = acs_command(p, s, y, np.array([H0, rng.normal(0, 1), U]), 0.05)
        assert np.all(np.abs(u[:, :3]) <= p.flap_limit + 1e-15)
        assert np.all(np.abs(u[:, 3]) <= p.rudder_limit + 1e-15)
        assert np.all((u[:, 4] >= 0) & (u[:, 4] <= 1))
        assert np.isfinite(s).all()


def test_anti_windup_freezes_integrators_in_saturation():
    p = acs_params()
    s = acs_reset(p, TRIM)
    sp = np.array([H0, 0.3, U])  # large helm, no yaw response: rudder saturates
    y = level(bow_height=H0 - 3.0)  # craft far too low: flaps saturate trailing edge down
    for _ in range(400):
        u, s = acs_command(p, s, y, sp, 0.05)
    assert u[0, 0] == pytest.approx(p.flap_limit) and u[0, 3] == pytest.approx(p.rudder_limit)
    assert abs(s[0, K_IR] * p.k_ri) <= p.ir_limit + 1e-12
    assert abs(s[0, K_IH] * p.k_hi) <= p.ih_limit + 1e-12
    # on release, the command comes off the limit within a few samples (no wound-up integral)
    y2 = level()
    sp2 = np.array([H0, 0.0, U])
    for _ in range(5):
        u, s = acs_command(p, s, y2, sp2, 0.05)
    assert abs(u[0, 3]) < p.rudder_limit


def test_coordinated_turn_bank_command():
    r = np.array([0.05, -0.08, 0.0])
    np.testing.assert_allclose(bank_command(np.full(3, U), r), np.arctan(U * r / G))
    p = acs_params()
    # in the steady coordinated turn (phi = atan(U r / g), r = r_c) the roll channel commands nothing
    phi_c = math.atan(U * 0.05 / G)
    s = acs_reset(p, TRIM)
    u, _ = acs_command(p, s, level(phi=phi_c, r=0.05), np.array([H0, 0.05, U]), 0.05)
    assert u[0, 0] == pytest.approx(u[0, 1], abs=1e-12)
    # banked less than coordinated: port flap up-lift (port +) rolls to starboard
    u, _ = acs_command(p, s, level(phi=0.0, r=0.05), np.array([H0, 0.05, U]), 0.05)
    assert u[0, 0] > u[0, 1]


def test_batch_equals_single_rows():
    p = acs_params(tuning="paper")
    rng = np.random.default_rng(2)
    ys = [level(1, theta=rng.normal(0, 0.02), phi=rng.normal(0, 0.05), bow_height=H0 + rng.normal(0, 0.3))
          for _ in range(3)]
    sb = acs_reset(p, np.repeat(TRIM[None], 3, 0))
    ss = [acs_reset(p, TRIM) for _ in range(3)]
    for _ in range(10):
        ub, sb = acs_command(p, sb, np.vstack(ys), np.array([H0, 0.02, U]), 0.05)
        for i in range(3):
            ui, ss[i] = acs_command(p, ss[i], ys[i], np.array([H0, 0.02, U]), 0.05)
            np.testing.assert_allclose(ub[i], ui[0], rtol=0, atol=1e-15)


def test_compiled_law_equals_numpy_reference():
    from dataclasses import replace

    from acs_reference import acs_command_reference

    rng = np.random.default_rng(5)
    cases = (("default", {}, 3), ("paper", {}, 3), ("default", dict(k_trough_lin=0.7, trough_lin_ref=-0.3), 3),
             ("default", dict(k_crest=8.0, crest_lp_hz=0.4, crest_margin=0.0), 4),
             ("paper", dict(pitch_priority=1.0, k_crest=3.0, k_crest_pitch=0.05), 4), ("default", {}, 5))
    for tuning, lin, cols in cases:
        p = replace(acs_params(tuning=tuning), accel_lp_hz=1.5, k_qdot=0.5, **lin)
        s1 = s2 = acs_reset(p, np.repeat(TRIM[None], 6, 0))
        for _ in range(200):
            y = level(6) + rng.normal(0, 0.5, (6, 11))
            sp = np.array([H0, rng.normal(0, 0.1), U])
            if cols >= 4:  # per-craft overtaking-sea (and quartering-sea) weights, the crest terms on
                sp = np.column_stack([np.tile(sp, (6, 1)), rng.uniform(0.0, 1.0, (6, cols - 3))])
            u1, s1 = acs_command(p, s1, y, sp, 0.05)
            u2, s2 = acs_command_reference(p, s2, y, sp, 0.05)
            np.testing.assert_allclose(u1, u2, rtol=0, atol=1e-13)
            np.testing.assert_allclose(s1, s2, rtol=0, atol=1e-12)


def test_trough_equivalent_is_the_gaussian_least_squares_fit_of_the_ramp():
    """Booton's gain: regressing the ramp on a Gaussian height excess gives N1 (slope) and N0 (mean)."""
    from scipy import integrate, stats

    from hydrofoil_env.control.acs import trough_equivalent

    p = acs_params()
    for sigma, mu in ((0.67, 0.0), (0.3, 0.1), (1.5, -0.2)):
        def moment(g, sigma=sigma, mu=mu):
            return integrate.quad(lambda e: g(e) * stats.norm.pdf(e, mu, sigma), p.trough_margin, mu + 12 * sigma,
                                  epsabs=1e-13, epsrel=1e-11)[0]

        def ramp(e):
            return p.k_trough * (e - p.trough_margin)

        slope = moment(lambda e, mu=mu: (e - mu) * ramp(e)) / sigma**2  # least-squares slope on a Gaussian input
        mean = moment(ramp)
        q = trough_equivalent(p, sigma, mu)
        assert q.k_trough == 0.0
        assert q.k_trough_lin == pytest.approx(slope, rel=1e-8)
        # the linear term k_lin (e - ref) is the same line: its value at e = mu is the ramp's mean
        assert q.k_trough_lin * (mu - q.trough_lin_ref) == pytest.approx(mean, rel=1e-8)
    # a sampled check of the least-squares property itself
    rng = np.random.default_rng(3)
    e = rng.normal(0.0, 0.67, 1_000_000)
    f = p.k_trough * np.maximum(e - p.trough_margin, 0.0)
    q = trough_equivalent(p, 0.67)
    fit = q.k_trough_lin * (e - q.trough_lin_ref)
    for k_lin in (0.9 * q.k_trough_lin, 1.1 * q.k_trough_lin):
        other = k_lin * (e - q.trough_lin_ref)
        assert np.mean((f - fit) ** 2) < np.mean((f - other) ** 2)
    # small waves never reach the ramp: no gain; a linear term already present is kept and added to
    assert trough_equivalent(p, 0.01).k_trough_lin == pytest.approx(0.0, abs=1e-12)
    twice = trough_equivalent(replace_params(p, k_trough_lin=0.5, trough_lin_ref=0.2), 0.67)
    once = trough_equivalent(p, 0.67)
    assert twice.k_trough_lin == pytest.approx(0.5 + once.k_trough_lin, rel=1e-12)
    e = np.array([-1.0, 0.3, 2.0])
    np.testing.assert_allclose(twice.k_trough_lin * (e - twice.trough_lin_ref),
                               0.5 * (e - 0.2) + once.k_trough_lin * (e - once.trough_lin_ref), rtol=1e-12)
    assert trough_equivalent(replace_params(p, k_trough=0.0), 0.67) == replace_params(p, k_trough=0.0)
    with pytest.raises(ValueError, match="sigma_h"):
        trough_equivalent(p, 0.0)
    with pytest.raises(ValueError, match="sigma_h"):
        trough_equivalent(p, float("nan"))


def replace_params(p, **kw):
    from dataclasses import replace

    return replace(p, **kw)


def test_overtaking_weight_fades_in_from_beam_to_quartering_seas():
    h = np.array([0.0, 45.0, 90.0, 105.0, 120.0, 135.0, 180.0, -135.0, -105.0, 270.0, 360.0]) * DEG
    np.testing.assert_allclose(overtaking_weight(h), [0, 0, 0, 0.5, 1, 1, 1, 1, 0.5, 0, 0], atol=1e-12)


def test_quartering_weight_peaks_at_135_deg_and_is_mirror_symmetric():
    h = np.array([0.0, 90.0, 105.0, 120.0, 135.0, 150.0, 165.0, 180.0, -135.0, -120.0, 225.0, 495.0]) * DEG
    np.testing.assert_allclose(quartering_weight(h), [0, 0, 0, 0.5, 1, 0.5, 0, 0, 1, 0.5, 1, 1], atol=1e-12)


def test_quartering_weight_lowers_the_ride_height_by_the_quartering_bias():
    """Weight w in the 5th set-point column is the same law as a ride-height bias lowered by w times
    ``height_bias_quartering``; weight 0 (or 3/4 columns) is the plain law, and REF-70 flies 0.2 m lower."""
    p = acs_params()
    assert p.height_bias_quartering == pytest.approx(-0.2)
    rng = np.random.default_rng(3)
    y = level(4) + rng.normal(0, 0.01, (4, 11))
    s = acs_reset(p, np.repeat(TRIM[None], 4, 0))
    w = np.array([0.0, 0.3, 1.0, 0.7])
    sp5 = np.column_stack([np.tile([H0, 0.0, U, 1.0], (4, 1)), w])
    u5, s5 = acs_command(p, s, y, sp5, 0.05)
    for i in range(4):
        q = acs.with_gains(p, height_bias=p.height_bias + w[i] * p.height_bias_quartering)
        ui, si = acs_command(q, s[i:i + 1], y[i:i + 1], np.array([H0, 0.0, U, 1.0]), 0.05)
        np.testing.assert_allclose(u5[i], ui[0], rtol=0, atol=1e-15)
        np.testing.assert_allclose(s5[i], si[0], rtol=0, atol=1e-15)
    u4, _ = acs_command(p, s, y, np.tile([H0, 0.0, U, 1.0], (4, 1)), 0.05)
    np.testing.assert_array_equal(u4[0], u5[0])
    assert not np.array_equal(u4[2], u5[2])
    with pytest.raises(ValueError, match="quartering-sea weight"):
        acs_command(p, s, y, np.array([H0, 0.0, U, 1.0, -0.1]), 0.05)
    with pytest.raises(ValueError, match="height_bias_quartering"):
        acs.with_gains(p, height_bias_quartering=3.0)


def test_crest_terms_climb_and_pitch_up_only_in_an_overtaking_sea():
    """A crest at the bow (bow reading 1 m below the set-point): with weight 1 the ACS climbs harder and
    pitches the bow up; with weight 0 (head sea, or a 3-column set-point) the command is the plain law's."""
    p = acs_params()
    s = acs_reset(p, TRIM)
    y = level(bow_height=H0 - 1.0)
    u3, _ = acs_command(p, s, y, np.array([H0, 0.0, U]), 0.05)
    u0, _ = acs_command(p, s, y, np.array([H0, 0.0, U, 0.0]), 0.05)
    u1, _ = acs_command(p, s, y, np.array([H0, 0.0, U, 1.0]), 0.05)
    np.testing.assert_array_equal(u3, u0)
    plain = acs_command(acs.with_gains(p, k_crest=0.0, k_crest_pitch=0.0), s, y, np.array([H0, 0.0, U, 1.0]),
                        0.05)[0]
    np.testing.assert_array_equal(u0, plain)
    # more trailing-edge-down forward flap (lift and bow up); the aft flap gives less than the forward one
    assert u1[0, 0] > u0[0, 0] + 0.2 * DEG
    assert u1[0, 0] - u1[0, 2] > u0[0, 0] - u0[0, 2]
    with pytest.raises(ValueError, match="overtaking-sea weight"):
        acs_command(p, s, y, np.array([H0, 0.0, U, 1.5]), 0.05)


@pytest.mark.parametrize("priority", [0.0, 1.0])
def test_priority_allocation_keeps_the_pitch_part_when_the_climb_saturates(priority):
    """Craft far too low and bow down: the heave command exceeds the flaps. With priority the pitch part is
    kept whole and only the heave part is scaled (its direction kept); clipping each flap alone does not."""
    p = acs.with_gains(acs_params(), pitch_priority=priority)
    s = acs_reset(p, TRIM)
    theta = -1.5 * DEG
    u, _ = acs_command(p, s, level(bow_height=H0 - 6.0, theta=theta), np.array([H0, 0.0, U]), 0.05)
    assert np.all(np.abs(u[0, :3]) <= p.flap_limit + 1e-15)
    al = p.k_theta * (p.theta_c - theta)  # first call: no integral, no rate
    a = np.asarray(p.alloc)
    base_f, base_a = TRIM[0] + a[0, 1] * al, TRIM[2] + a[1, 1] * al
    ratio = (u[0, 0] - base_f) / (u[0, 2] - base_a)
    assert max(abs(u[0, 0]), abs(u[0, 2])) == pytest.approx(p.flap_limit)  # a flap at its limit
    if priority:
        assert ratio == pytest.approx(a[0, 0] / a[1, 0], rel=1e-9)
    else:
        assert ratio != pytest.approx(a[0, 0] / a[1, 0], rel=1e-3)
