"""Sea generators, spectra and the kernels that export the sea to the craft core.

Re-exports the public names of the sea layer; the shaped-noise sea is imported from
:mod:`hydrofoil_env.sea.shaped_noise` (or built with :func:`hydrofoil_env.sea.factory.make_sea`).
"""

from .calm import CalmSea
from .core_view import MODE_COMPONENTS, MODE_TABLE, SeaView, calm_view, components_view, sea_at
from .encounter import (
    band_holding,
    encounter_frequency,
    encounter_psd_hz,
    encounter_roots,
    encounter_spectrum,
)
from .factory import GENERATORS, make_sea
from .kinematics import components_point, components_points, table_point
from .regular import BREAKING_STEEPNESS, RegularSea
from .sea_states import SEA_STATE_TABLE, resolve_spectrum, sea_state_hs_tp, sea_state_names
from .spectra import SPECTRA, WaveSpectrum, cumulative_energy, make_spectrum
from .spectral import (
    BINNINGS,
    SpectralSea,
    components_craft,
    components_craft_batch,
    components_craft_batch_parallel,
    components_craft_into,
    components_line_into,
    components_point_fast,
    components_point_fast_row,
    sea_points_into,
)

__all__ = [
    "BINNINGS",
    "BREAKING_STEEPNESS",
    "GENERATORS",
    "MODE_COMPONENTS",
    "MODE_TABLE",
    "SEA_STATE_TABLE",
    "SPECTRA",
    "CalmSea",
    "RegularSea",
    "SeaView",
    "SpectralSea",
    "WaveSpectrum",
    "band_holding",
    "calm_view",
    "components_craft",
    "components_craft_batch",
    "components_craft_batch_parallel",
    "components_craft_into",
    "components_line_into",
    "components_point",
    "components_point_fast",
    "components_point_fast_row",
    "components_points",
    "components_view",
    "cumulative_energy",
    "encounter_frequency",
    "encounter_psd_hz",
    "encounter_roots",
    "encounter_spectrum",
    "make_sea",
    "make_spectrum",
    "resolve_spectrum",
    "sea_at",
    "sea_points_into",
    "sea_state_hs_tp",
    "sea_state_names",
    "table_point",
]
