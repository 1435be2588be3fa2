"""Fixtures of the environment tests (helpers are in ``envhelpers.py``)."""

from __future__ import annotations

import pytest
from envhelpers import collect_fits


@pytest.fixture(autouse=True)
def _collect_fits():
    yield
    collect_fits()
