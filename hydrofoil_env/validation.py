"""Input validation helpers: every user-facing value is checked here with a message naming it."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np


def check_finite(name: str, value: float) -> float:
    """Return ``value`` as float, or raise ``ValueError`` naming ``name`` if it is not a finite number."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return x


def check_range(
    name: str,
    value: float,
    lo: float = -math.inf,
    hi: float = math.inf,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> float:
    """Check that ``value`` is finite and inside [lo, hi] (or the open variant); return it as float."""
    x = check_finite(name, value)
    bad_lo = x <= lo if lo_open else x < lo
    bad_hi = x >= hi if hi_open else x > hi
    if bad_lo or bad_hi:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be in {left}{lo:g}, {hi:g}{right}{u}, got {value!r}")
    return x


def check_int(name: str, value: int, lo: int, hi: int) -> int:
    """Check that ``value`` is an integer (Python or NumPy, not bool) in [lo, hi]; return it as int."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise ValueError(f"{name} must be an integer in [{lo}, {hi}], got {value!r}")
    return int(value)


def check_positive(name: str, value: float, unit: str = "") -> float:
    """Check that ``value`` is finite and > 0."""
    return check_range(name, value, 0.0, math.inf, lo_open=True, unit=unit)


def check_choice(name: str, value: str, choices: Iterable[str]) -> str:
    """Check that ``value`` is one of ``choices``."""
    options = tuple(choices)
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}, got {value!r}")
    return value
