"""Electro-hydraulic servo: first-order lag with rate and position limits, saturation flags."""

from __future__ import annotations

from numba import njit


@njit(inline="always")
def clamp(x, lim):
    """X clamped to [-lim, lim]."""
    if x > lim:
        return lim
    if x < -lim:
        return -lim
    return x


@njit(inline="always")
def servo_rate(cmd, pos, tau, rate, lim):
    """Servo rate [rad/s]: (clamp(cmd, lim) - pos) / tau, clamped to the rate limit.

    The commanded position is clamped to +-lim, so the position never leaves its limits.
    """
    return clamp((clamp(cmd, lim) - pos) / tau, rate)


@njit(inline="always")
def servo_saturated(cmd, pos, tau, rate, lim):
    """1.0 if the command exceeds the position limit or the demanded rate exceeds the rate limit."""
    if abs(cmd) > lim:
        return 1.0
    if abs((clamp(cmd, lim) - pos) / tau) > rate:
        return 1.0
    return 0.0
