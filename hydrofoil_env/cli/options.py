"""Shared option rules of the console scripts: help texts, the env's speed and heading ranges, the warm-up default.

* :class:`HelpFormatter`: ``--help`` prints each default once (not when the help text already
  states it, nor ``None`` / ``False`` / ``[]``), lists as ``a b c``, floats as ``%g``.
* :data:`SPEED_KN_RANGE`, :data:`HEADING_DEG_RANGE`: the ranges of the Gymnasium env
  (:mod:`hydrofoil_env.envs.mdp`), which every CLI flying the craft accepts, no wider: outside
  the speed range the craft does not trim foilborne (``trim did not converge``), and headings
  are the env's [-180, 180] deg (0 = head sea, 180 = following; no 0-360 or +-360 aliases).
  :func:`check_env_range` checks a value with a message naming the option and the range.
* :func:`warmup_s`: the ``--warmup-s`` rule: when not given, min(10 s, duration / 5); an explicit
  one must lie in [0, duration).
* ``--craft FILE_OR_NAME`` (every face that flies the craft): :func:`add_craft_arg` adds it with
  :data:`CRAFT_HELP`, :func:`resolve_craft_arg` reads and validates it before any flight (a shipped
  name or a ``.toml`` craft file, :mod:`hydrofoil_env.craft.craft_file`), :func:`craft_file_error`
  exits 2 with one line for a bad file, and :func:`craft_record` / :func:`craft_file_sha256` give
  what a run records (``craft``, ``craft_name``; the file's SHA-256).
* ``--hydro KEY=VALUE ...``: :func:`parse_hydro_arg` turns foil-model options
  (:class:`~hydrofoil_env.craft.params.HydroParams` fields) into the ``hydro`` mapping, validated.
"""

from __future__ import annotations

import argparse
import hashlib
import math
from pathlib import Path
from typing import NoReturn

from ..craft.craft_file import SHIPPED, CraftFileError, resolve_craft
from ..craft.params import CraftParams, check_hydro_keys, hydro_option_type
from ..envs.config import _LIMITS, SPEED_KN_RANGE
from ..validation import check_range

__all__ = ["CRAFT_HELP", "DEFAULT_WARMUP_S", "ENV_LIMITS", "HEADING_DEG_RANGE", "HYDRO_HELP", "SPEED_KN_RANGE",
           "WARMUP_FRACTION", "HelpFormatter", "add_craft_arg", "check_env_range", "craft_file_error",
           "craft_file_sha256", "craft_record", "parse_hydro_arg", "range_text", "resolve_craft_arg", "warmup_help",
           "warmup_s"]

ENV_LIMITS: dict[str, tuple[float, float, str]] = dict(_LIMITS)
"""The env's per-episode ranges (``key: (low, high, unit)``): ``speed_kn``, ``heading_deg``, ``hs_m``,
``wind_speed_kn``, ``wave_height_ft``, ``wave_length_ft`` (a copy of ``hydrofoil_env.envs.config._LIMITS``)."""

HEADING_DEG_RANGE: tuple[float, float] = ENV_LIMITS["heading_deg"][:2]
"""Wave headings the env accepts [deg] (0 = head sea, 180 = following)."""

DEFAULT_WARMUP_S = 10.0
"""Longest default warm-up: the start from calm trim that the statistics leave out [s]."""

WARMUP_FRACTION = 0.2
"""Default warm-up as a fraction of the flight when that is shorter than :data:`DEFAULT_WARMUP_S`."""


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """``ArgumentDefaultsHelpFormatter`` that prints each default once and only when there is one.

    No ``(default: ...)`` is appended when the help text already says ``default``, or when the
    default is ``None``, ``False`` (a flag) or an empty list. List defaults print as ``0 90 180``
    and floats with ``%g``.
    """

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        d = action.default
        if ("default" in text.lower() or d is None or d is False or d is argparse.SUPPRESS
                or (isinstance(d, (list, tuple)) and not d)):
            return text
        if not action.option_strings and action.nargs not in (argparse.OPTIONAL, argparse.ZERO_OR_MORE):
            return text
        shown = " ".join(_fmt(v) for v in d) if isinstance(d, (list, tuple)) else _fmt(d)
        return f"{text} (default: {shown.replace('%', '%%')})"


def _fmt(v: object) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def check_env_range(flag: str, key: str, value: float) -> float:
    """``value`` as float if it lies in the env's range of ``key`` (:data:`ENV_LIMITS`), else ``ValueError``.

    Args:
        flag: The option for the message, e.g. ``"--speed-kn"``.
        key: ``speed_kn``, ``heading_deg``, ``hs_m``, ``wind_speed_kn``, ``wave_height_ft`` or ``wave_length_ft``.
        value: The value in the key's unit.
    """
    lo, hi, unit = ENV_LIMITS[key]
    return check_range(flag, value, lo, hi, unit=unit)


def range_text(key: str) -> str:
    """The env's range of ``key`` for a help text, e.g. ``"32 to 45 kn"``."""
    lo, hi, unit = ENV_LIMITS[key]
    return f"{lo:g} to {hi:g} {unit}"


def warmup_s(warmup: float | None, duration: float, *, flag: str = "--warmup-s") -> float:
    """The statistics window's start [s]: ``warmup`` checked, or the default when it is None.

    Default: ``min(DEFAULT_WARMUP_S, WARMUP_FRACTION * duration)`` (10 s for flights of 50 s and
    longer, a fifth of shorter ones). An explicit value must lie in [0, duration).

    Raises:
        ValueError: naming ``flag`` for a value outside [0, duration).
    """
    if warmup is None:
        return min(DEFAULT_WARMUP_S, WARMUP_FRACTION * duration)
    if not (math.isfinite(warmup) and 0.0 <= warmup < duration):
        raise ValueError(f"{flag} must be in [0, {duration:g}) s (below --duration-s), got {warmup}")
    return float(warmup)


def warmup_help(what: str = "start of the statistics window") -> str:
    """Help text of a ``--warmup-s`` option that defaults to None (the rule of :func:`warmup_s`)."""
    return (f"{what} [s] (default: min({DEFAULT_WARMUP_S:g} s, --duration-s / {1.0 / WARMUP_FRACTION:g}); "
            "must be below --duration-s)")


CRAFT_HELP = (f"craft to fly: {' or '.join(SHIPPED)}, or a .toml craft file (hydrofoil-craft export / check; "
              "its sensor noise applies) (default: ref70)")
"""Help text of ``--craft`` (the same in every console script)."""


def add_craft_arg(parser: argparse.ArgumentParser) -> argparse.Action:
    """Add ``--craft FILE_OR_NAME`` (default None: REF-70, flown exactly as without the option)."""
    return parser.add_argument("--craft", default=None, metavar="FILE_OR_NAME", help=CRAFT_HELP)


def resolve_craft_arg(value: str | None) -> CraftParams | None:
    """The craft of a ``--craft`` value, read and validated (None for None).

    Raises:
        CraftFileError: (a ``ValueError``) a bad craft file: one line naming the file, the key, its
            unit and range (report it with :func:`craft_file_error`).
        ValueError: neither a shipped name nor the path of a ``.toml`` file.
    """
    if value is None:
        return None
    return resolve_craft(value, what="--craft", params_ok=False)


def craft_file_error(parser: argparse.ArgumentParser, exc: CraftFileError) -> NoReturn:
    """Exit 2 with one line, ``prog: error: --craft: MESSAGE`` (no usage block)."""
    parser.exit(2, f"{parser.prog}: error: --craft: {exc}\n")


def craft_file_sha256(value: str) -> str | None:
    """SHA-256 (hex) of the craft file named by a ``--craft`` value; None for a shipped name."""
    if value in SHIPPED:
        return None
    return hashlib.sha256(Path(value).expanduser().read_bytes()).hexdigest()


def craft_record(value: str, params: CraftParams) -> dict[str, str]:
    """What a run flown with ``--craft value`` records: the value, the craft's name and which ACS it flies.

    ``acs_design`` is ``"ref70"`` (REF-70's tuned gains) or ``"designed"`` (gains designed for
    the craft, :func:`hydrofoil_env.control.design.acs_for_craft`).
    """
    from ..control.design import is_ref70

    return {"craft": value, "craft_name": params.name, "acs_design": "ref70" if is_ref70(params) else "designed"}


HYDRO_HELP = ("foil-model options replaced, as KEY=VALUE (HydroParams fields, SI; true/false for switches), e.g. "
              "--hydro downwash_delay=false wave_inertia=false for the quasi-steady downwash without wave inertia "
              "(default: the craft's own; a saved model's are its training env's, and these replace single ones "
              "of them)")
"""Help text of ``--hydro``."""


def parse_hydro_arg(values: list[str] | None, *, flag: str = "--hydro") -> dict[str, object] | None:
    """The ``hydro`` mapping of ``--hydro KEY=VALUE ...`` (None for None): known keys, typed values.

    A value is read as the field's type: ``true`` / ``false`` for a switch, a number for a float,
    the text for a string. Ranges and combinations are the craft's to judge: check the mapping on
    the craft flown (``with_hydro(craft, hydro, what=flag)``), as ``hydrofoil-eval`` does.

    Raises:
        ValueError: naming ``flag`` and the key: not ``KEY=VALUE``, an unknown option, a bad value.
    """
    if values is None:
        return None
    out: dict[str, object] = {}
    for item in values:
        key, sep, text = str(item).partition("=")
        if not sep or not key:
            raise ValueError(f"{flag} takes KEY=VALUE items, got {item!r}")
        if key in out:
            raise ValueError(f"{flag}: {key} is given twice")
        check_hydro_keys([key], what=flag)
        kind = hydro_option_type(key)
        if kind is bool:
            if text.lower() not in ("true", "false"):
                raise ValueError(f"{flag}: {key} must be true or false, got {text!r}")
            out[key] = text.lower() == "true"
        elif kind is float:
            try:
                out[key] = float(text)
            except ValueError:
                raise ValueError(f"{flag}: {key} must be a number, got {text!r}") from None
        else:
            out[key] = text
    return out
