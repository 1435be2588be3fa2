"""Fixtures of the sweep tests: the cells' helper module on the workers' path, and a 2-CPU local Ray instance."""

from __future__ import annotations

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


@pytest.fixture(scope="session", autouse=True)
def _workers_see_the_test_helpers():
    """Spawned/forkserver workers and Ray workers import ``sweepcells`` and the package from PYTHONPATH."""
    old = os.environ.get("PYTHONPATH")
    parts = [HERE, ROOT] + ([old] if old else [])
    os.environ["PYTHONPATH"] = os.pathsep.join(parts)
    if HERE not in sys.path:
        sys.path.insert(0, HERE)
    yield
    if old is None:
        os.environ.pop("PYTHONPATH", None)
    else:
        os.environ["PYTHONPATH"] = old


@pytest.fixture(scope="session")
def ray_local():
    """A local Ray instance with 2 CPUs, started for the Ray tests and shut down after them."""
    ray = pytest.importorskip("ray")
    if ray.is_initialized():  # pragma: no cover - an outer instance would hide the start/stop under test
        ray.shutdown()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()
