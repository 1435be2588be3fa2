"""Build any of the sea generators from one set of (SI) arguments: the single entry point for faces.

The CLI, the environment and the evaluator call :func:`make_sea`; unit conversion from knots, feet
and degrees happens before this, at the edge.
"""

from __future__ import annotations

import math

import numpy as np

from ..validation import check_choice, check_positive, check_range
from .sea_states import resolve_spectrum
from .spectra import WaveSpectrum

GENERATORS = ("calm", "regular", "shaped_noise", "spectral")
"""Sea generator names."""


def make_spectrum_from_selectors(
    spectrum: str = "neumann",
    *,
    sea_state: int | str | None = None,
    hs: float | None = None,
    wind_speed: float | None = None,
    tp: float | None = None,
    gamma: float = 3.3,
) -> WaveSpectrum:
    """:func:`resolve_spectrum` with the paper's default sea (upper sea state 4) when no selector is given."""
    if sea_state is None and hs is None and wind_speed is None:
        sea_state = "upper-4"
    return resolve_spectrum(spectrum, sea_state=sea_state, hs=hs, wind_speed=wind_speed, tp=tp, gamma=gamma)


def make_sea(
    generator: str,
    *,
    rng: np.random.Generator,
    speed: float,
    heading: float,
    spectrum: WaveSpectrum | None = None,
    wave_height: float | None = None,
    wave_length: float | None = None,
    dt: float = 0.01,
    depth: float = 1.9,
    n: int = 1,
    n_components: int = 200,
    spreading_s: float | None = None,
    spectral_binning: str = "encounter",
):
    """Construct a sea generator for ``n`` craft.

    Args:
        generator: One of ``GENERATORS``.
        rng: Source of all randomness.
        speed: Craft speed [m/s] (the shaped-noise sea's speed, and the design speed of the spectral
            sea's encounter-frequency bins; the regular and calm seas ignore it).
        heading: Wave heading relative to the course [rad], 0 = head sea.
        spectrum: Wave spectrum (random generators).
        wave_height: Regular wave height trough to crest [m].
        wave_length: Regular wave length [m].
        dt: Sample step of the shaped-noise sea [s].
        depth: Depth at which the shaped-noise velocity filters are fitted [m].
        n: Number of craft.
        n_components: Components of the spectral sea.
        spreading_s: cos-2s spreading exponent of the spectral sea (None: long-crested).
        spectral_binning: Frequency bins of the spectral sea (:data:`~hydrofoil_env.sea.spectral.BINNINGS`):
            ``"encounter"`` (default) or the earlier ``"equal_energy"`` / ``"equal_width"``.
    """
    check_choice("generator", generator, GENERATORS)
    check_range("speed", speed, 0.0, 40.0, unit="m/s")
    check_range("heading", heading, -2.0 * math.pi, 2.0 * math.pi, unit="rad")
    check_positive("dt", dt, unit="s")
    check_range("depth", depth, 0.0, 50.0, unit="m")
    if generator == "calm":
        from .calm import CalmSea

        return CalmSea(n=n)
    if generator == "regular":
        if wave_height is None or wave_length is None:
            raise ValueError("the regular sea needs wave_height and wave_length")
        from .regular import RegularSea

        return RegularSea(wave_height=wave_height, wave_length=wave_length, heading=heading, n=n)
    if spectrum is None:
        raise ValueError(f"the {generator} sea needs a spectrum")
    if generator == "spectral":
        from .spectral import SpectralSea

        return SpectralSea(spectrum, heading=heading, speed=speed, rng=rng, n=n, n_components=n_components,
                           spreading_s=spreading_s, binning=spectral_binning)
    from .shaped_noise import ShapedNoiseSea

    return ShapedNoiseSea(spectrum, speed=speed, heading=heading, rng=rng, dt=dt, depth=depth, n=n)
