import numpy as np
import pytest

from hydrofoil_env.control.acs import acs_params
from hydrofoil_env.control.allocation import FLAP_POWER_REF70, allocation_matrix, flap_power_from_linearisation
from hydrofoil_env.control.design import closed_loop
from hydrofoil_env.sim.trim import linearise


def test_flap_power_constant_matches_linearisation(ref_model, ref_trim):
    a, _, _ = linearise(ref_model, ref_trim)
    np.testing.assert_allclose(flap_power_from_linearisation(a), FLAP_POWER_REF70, rtol=0.02)
    alloc = allocation_matrix(FLAP_POWER_REF70)
    np.testing.assert_allclose(np.asarray(FLAP_POWER_REF70) @ alloc, np.eye(2), atol=1e-12)
    with pytest.raises(ValueError, match="singular"):
        allocation_matrix(((1.0, 2.0), (2.0, 4.0)))


@pytest.mark.parametrize("tuning", ["default", "paper"])
def test_closed_loop_is_stable_with_margin(ref_model, ref_trim, tuning):
    cl = closed_loop(ref_model, ref_trim, acs_params(ref_model, tuning=tuning))
    assert cl.stable
    s = cl.s[np.isfinite(cl.s)]
    assert s.real.max() < -0.04  # every mode decays (slowest: speed/height integrators)
    assert cl.open_loop.real.max() > 0.5  # the bare craft has an unstable lateral mode the ACS stabilises


def test_gain_margin_of_acceleration_loop(ref_model, ref_trim):
    p = acs_params(ref_model)
    from dataclasses import replace

    assert closed_loop(ref_model, ref_trim, replace(p, k_a=1.5 * p.k_a if p.k_a > 0 else 0.5)).stable
