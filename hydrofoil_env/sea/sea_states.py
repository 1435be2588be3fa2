"""Sea-state presets 0-8 (physics.md 3.4, NATO/Bales open-ocean North Atlantic table).

A preset is selected by number (``4`` or ``"4"``: the table's mean Hs and most probable modal
period) or as ``"upper-N"`` (the top of sea state N's Hs range, N = 1..8). ``"upper-4"`` is the
paper's validation sea: Hs = 2.5 m, the Neumann sea of a 20.35 kn wind.
"""

from __future__ import annotations

from ..constants import KNOT
from .spectra import WaveSpectrum, make_spectrum, neumann_wind_for_hs

# sea state: (Hs range low [m], Hs range high [m], Hs mean [m], most probable modal period [s] or None)
SEA_STATE_TABLE: dict[int, tuple[float, float, float, float | None]] = {
    0: (0.0, 0.0, 0.0, None),
    1: (0.0, 0.1, 0.05, None),
    2: (0.1, 0.5, 0.3, 7.5),
    3: (0.5, 1.25, 0.88, 7.5),
    4: (1.25, 2.5, 1.88, 8.8),
    5: (2.5, 4.0, 3.25, 9.7),
    6: (4.0, 6.0, 5.0, 12.4),
    7: (6.0, 9.0, 7.5, 15.0),
    8: (9.0, 14.0, 11.5, 16.4),
}


def sea_state_names() -> list[str]:
    """All accepted preset names: ``"0"`` .. ``"8"`` and ``"upper-1"`` .. ``"upper-8"``."""
    return [str(k) for k in SEA_STATE_TABLE] + [f"upper-{k}" for k in SEA_STATE_TABLE if k > 0]


def sea_state_hs_tp(sea_state: int | str) -> tuple[float, float | None]:
    """Significant height [m] and modal period [s] (None: not tabulated) of a preset."""
    key = str(sea_state).strip().lower()
    upper = key.startswith("upper-")
    num = key[len("upper-") :] if upper else key
    if not num.isdigit() or int(num) not in SEA_STATE_TABLE or (upper and int(num) == 0):
        raise ValueError(f"sea_state must be one of {', '.join(sea_state_names())}, got {sea_state!r}")
    lo, hi, mean, tp = SEA_STATE_TABLE[int(num)]
    return (hi if upper else mean), tp


def resolve_spectrum(
    spectrum: str = "neumann",
    *,
    sea_state: int | str | None = None,
    hs: float | None = None,
    wind_speed: float | None = None,
    tp: float | None = None,
    gamma: float = 3.3,
) -> WaveSpectrum:
    """Spectrum from exactly one sea selector: preset ``sea_state``, ``hs`` [m] or Neumann ``wind_speed`` [m/s].

    For a preset, two-parameter spectra take the table's most probable modal period (unless ``tp``
    is given); one-parameter spectra (Neumann, Pierson-Moskowitz) follow from Hs alone.
    """
    given = [x is not None for x in (sea_state, hs, wind_speed)]
    if sum(given) != 1:
        raise ValueError("give exactly one of sea_state, hs or wind_speed")
    if sea_state is not None:
        hs_preset, tp_preset = sea_state_hs_tp(sea_state)
        two_param = spectrum in ("ittc", "jonswap", "bretschneider", "ittc_bretschneider")
        period = tp if tp is not None else (tp_preset if two_param else None)
        return make_spectrum(spectrum, hs=hs_preset, tp=period, gamma=gamma)
    return make_spectrum(spectrum, hs=hs, wind_speed=wind_speed, tp=tp, gamma=gamma)


def neumann_wind_kn(hs: float) -> float:
    """Neumann wind speed [kn] for significant wave height ``hs`` [m] (report helper)."""
    return neumann_wind_for_hs(hs) / KNOT if hs > 0 else 0.0


__all__ = ["SEA_STATE_TABLE", "resolve_spectrum", "sea_state_hs_tp", "sea_state_names", "neumann_wind_kn"]
