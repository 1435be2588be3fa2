"""REF-70 parameters and the model arrays built from them."""

import math

import numpy as np
import pytest

from hydrofoil_env.constants import KNOT, LONG_TON
from hydrofoil_env.craft import build_model, ref70, ref70_canard
from hydrofoil_env.craft.model import S_FOIL, S_PAIR, S_Y, T_PAIR, T_STEER, helmbold, profile_cd0


def test_ref70_particulars():
    p = ref70()
    assert p.mass.mass == pytest.approx(70 * LONG_TON)
    assert p.mass.mass == pytest.approx(71_120, rel=1e-3)
    assert p.design_speed == pytest.approx(40 * KNOT)
    fwd = p.foils[0]
    assert fwd.aspect_ratio == pytest.approx(4.8)
    assert fwd.lift_slope == pytest.approx(4.19, abs=0.01)
    assert 2 * fwd.area == pytest.approx(7.5)
    assert helmbold(4.0) == pytest.approx(3.88, abs=0.01)
    assert p.mass.ixx == pytest.approx(3.74e5, rel=0.01)
    assert p.mass.iyy == pytest.approx(2.29e6, rel=0.01)
    assert p.mass.izz == pytest.approx(2.67e6, rel=0.01)
    # 70/30 layout from the foil positions: x_f / (x_f - x_a) = 0.3
    assert fwd.x / (fwd.x - p.foils[2].x) == pytest.approx(0.3)
    assert profile_cd0(p.design_speed, 1.25, 0.12) == pytest.approx(0.0066, abs=0.0005)


def test_model_arrays():
    m = build_model(ref70())
    ns = m.strip.shape[0]
    assert ns == 15
    for k in range(3):
        assert (m.strip[:, S_FOIL] == k).sum() >= 5
    # mass matrix: symmetric positive definite, inverse consistent, added mass present in heave
    assert np.array_equal(m.mass_matrix, m.mass_matrix.T)
    assert (np.linalg.eigvalsh(m.mass_matrix) > 0).all()
    np.testing.assert_allclose(m.minv @ m.mass_matrix, np.eye(6), atol=1e-12)
    assert m.mass_matrix[2, 2] - m.mass_matrix[0, 0] == pytest.approx(
        1025 * math.pi / 4 * (1.25**2 * 6.0 + 0.9**2 * 4.5), rel=1e-9)
    # mirror pairs are exact mirrors
    first = np.flatnonzero(m.strip[:, S_PAIR] == 1.0)
    assert len(first) == 7
    for k in first:
        assert m.strip[k + 1, S_PAIR] == 2.0 and m.strip[k + 1, S_Y] == -m.strip[k, S_Y]
    assert sorted(m.strut[:, T_PAIR]) == [0.0, 1.0, 2.0]
    assert (m.strut[:, T_STEER] != 0).sum() == 1


def test_canard_variant_swaps_the_rows():
    p = ref70_canard()
    split = [f for f in p.foils if f.actuator in (0, 1)]
    single = [f for f in p.foils if f.actuator == 2][0]
    assert all(f.x < 0 for f in split) and single.x > 0
    m = build_model(p)
    steer = m.strut[m.strut[:, T_STEER] != 0][0]
    assert steer[0] > 0 and steer[11] == -1.0  # bow rudder: sign flipped so rudder + still yaws to starboard


def test_build_model_rejects_other_layouts():
    p = ref70()
    import dataclasses
    with pytest.raises(ValueError, match="three foils"):
        build_model(dataclasses.replace(p, foils=p.foils[:2]))
    with pytest.raises(ValueError, match="CraftParams"):
        build_model("REF-70")
