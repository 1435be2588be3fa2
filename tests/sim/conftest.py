import numpy as np
import pytest

from hydrofoil_env.constants import FOOT, G
from hydrofoil_env.craft import build_model, ref70
from hydrofoil_env.sea.core_view import components_view
from hydrofoil_env.sim import trim


@pytest.fixture(scope="session")
def model():
    return build_model(ref70())


@pytest.fixture(scope="session")
def trimmed(model):
    return trim(model)


def regular_head_sea(n=1, height=5 * FOOT, length=75 * FOOT, phase=0.0, heading_ky=0.0):
    """One Airy component travelling towards -x (head sea for a craft heading north)."""
    k = 2 * np.pi / length
    w = np.sqrt(G * k)
    ph = np.broadcast_to(np.asarray(phase, dtype=float), (n,)).reshape(n, 1)
    return components_view(np.full((n, 1), height / 2), np.full((n, 1), w), np.full((n, 1), -k * np.cos(heading_ky)),
                           np.full((n, 1), -k * np.sin(heading_ky)), ph.copy())


def random_head_seas(n, rng):
    """Three random Airy components per craft from within 0.5 rad of head seas (a (n, 3) components view)."""
    amp = rng.uniform(0.05, 0.4, (n, 3))
    omega = rng.uniform(0.8, 2.0, (n, 3))
    k = omega**2 / 9.80665
    head = rng.uniform(-0.5, 0.5, (n, 3)) + np.pi
    sea = components_view(amp, omega, k * np.cos(head), k * np.sin(head), rng.uniform(0, 2 * np.pi, (n, 3)))
    return sea


def encounter_hz(speed, length=75 * FOOT):
    k = 2 * np.pi / length
    w = np.sqrt(G * k)
    return (w + w * w * speed / G) / (2 * np.pi)
