import pytest

from hydrofoil_env.craft import build_model, ref70
from hydrofoil_env.sim import trim


@pytest.fixture(scope="session")
def ref_model():
    return build_model(ref70())


@pytest.fixture(scope="session")
def ref_trim(ref_model):
    return trim(ref_model)
