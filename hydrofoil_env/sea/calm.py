"""Calm water: no waves (the trim and stability reference)."""

from __future__ import annotations

import numpy as np

from ..validation import check_positive
from .core_view import SeaView, calm_view


class CalmSea:
    """A flat sea for ``n`` craft."""

    kind = "calm"

    def __init__(self, *, n: int = 1) -> None:
        if int(n) != n or n < 1:
            raise ValueError(f"n must be an integer >= 1, got {n!r}")
        self.n = int(n)

    def core_view(self) -> SeaView:
        """Mode-0 view with no components."""
        return calm_view(self.n)

    def track(self, duration: float, dt: float, **_: float) -> dict[str, np.ndarray]:
        """Zero elevation and orbital velocity over ``duration`` [s] at step ``dt`` [s]."""
        check_positive("duration", duration, unit="s")
        check_positive("dt", dt, unit="s")
        t = np.arange(int(round(duration / dt))) * dt
        z = np.zeros_like(t)
        return {"t": t, "elevation": z, "u": z.copy(), "w": z.copy()}
