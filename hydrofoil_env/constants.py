"""Physical constants and unit conversions: the single source for the whole package.

Everything inside the package is SI (m, s, kg, rad). Knots, feet and degrees exist only at the
edges (CLI, keyword arguments, reports) and are converted with the factors below, nowhere else.
"""

from __future__ import annotations

import math

G = 9.80665
"""Standard gravity [m/s^2]."""
RHO_SEAWATER = 1025.0
"""Sea-water density [kg/m^3]."""
NU_SEAWATER = 1.19e-6
"""Sea-water kinematic viscosity at about 15 C [m^2/s] (estimate, physics.md)."""
RHO_AIR = 1.225
"""Air density [kg/m^3]."""
P_ATM = 101325.0
"""Atmospheric pressure [Pa]."""
P_VAPOUR = 1700.0
"""Sea-water vapour pressure at about 15 C [Pa]."""

KNOT = 1852.0 / 3600.0
"""One knot [m/s]."""
FOOT = 0.3048
"""One foot [m]."""
LONG_TON = 1016.0469088
"""One long ton [kg]."""
DEG = math.pi / 180.0
"""One degree [rad]."""


def kn_to_mps(speed_kn: float) -> float:
    """Knots to metres per second."""
    return speed_kn * KNOT


def mps_to_kn(speed_mps: float) -> float:
    """Metres per second to knots."""
    return speed_mps / KNOT


def ft_to_m(length_ft: float) -> float:
    """Feet to metres."""
    return length_ft * FOOT


def m_to_ft(length_m: float) -> float:
    """Metres to feet."""
    return length_m / FOOT


def deg_to_rad(angle_deg: float) -> float:
    """Degrees to radians."""
    return angle_deg * DEG


def rad_to_deg(angle_rad: float) -> float:
    """Radians to degrees."""
    return angle_rad / DEG
