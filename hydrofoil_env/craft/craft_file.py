"""Craft files: a :class:`~hydrofoil_env.craft.params.CraftParams` as a TOML file (schema 1).

``load_craft(path) -> CraftParams`` reads and validates a file (standard-library :mod:`tomllib`),
``dump_craft(params) -> str`` writes one (our own small writer), ``save_craft(params, path)`` saves
it. REF-70 and its canard variant ship as ``craft/data/ref70.toml`` and ``ref70_canard.toml``
(:data:`SHIPPED`, :func:`shipped_craft_path`); they load bit-identically to
:func:`~hydrofoil_env.craft.params.ref70` and :func:`~hydrofoil_env.craft.params.ref70_canard`.

Layout: top-level ``schema_version``, ``name``, ``design_speed_kn``, ``design_depth_m``, then one
table per component, named as the :class:`CraftParams` fields: ``[mass]``, ``[[foils]]`` (three:
the split foil's port and starboard halves, actuators 0 and 1, and the single foil, actuator 2),
``[[struts]]`` (three, exactly one ``steerable``: the rudder), ``[hull]``, ``[propulsion]``,
``[servos.port_flap]``, ``[servos.stbd_flap]``, ``[servos.single_flap]``, ``[servos.rudder]``
(actuators 0-3), ``[sensors]`` (stations as ``[x, y, z]`` lists), ``[hydro]`` (foil-model options)
and ``[air]``. Body axes at the CG: x forward, y starboard, z down.

Units are in the key names: ``_m``, ``_m2``, ``_kg``, ``_kgm2`` (kg m^2), ``_n`` (newton), ``_s``,
``_deg``, ``_deg_per_s``, ``_kn`` (knots), ``_m_per_s``, ``_m_per_s2``, ``_n_s_per_m2``, ``_chords``
(a depth as a multiple of the local chord, h/c). Keys without a suffix are dimensionless numbers,
counts, flags or names. Degrees and knots exist only in the file: inside everything is SI
(radians, m/s). An angle may also be given in radians (``_rad`` instead of ``_deg``) and a speed in
m/s (``_m_per_s`` instead of ``_kn``), one of the two. :func:`dump_craft` writes the shortest
decimal degrees (knots) that convert back to the exact float, and the SI key in the rare case no
decimal does, so every float round-trips exactly (``repr``).

Validation: every key is required (a foil's ``effective_span_m`` may be ``"span"``: its own span)
and unknown keys are refused; each value is checked for type and range. An error is a
:class:`CraftFileError` (a ``ValueError``), one line naming the file, the table, the key, its unit
and the allowed range, e.g. ``craft.toml: [mass] mass_kg must be > 0 kg, got -1.0``. Beyond the
per-key ranges (those of the parameter dataclasses) the file is checked as a whole: every foil
below the keel, every strut from the hull (root at or above the keel) down to the foil nearest to
it (tip at or below that foil), three foils on actuators 0, 1 and 2, three struts, one steerable.
"""

from __future__ import annotations

import difflib
import math
import os
from collections.abc import Callable
from dataclasses import fields
from importlib import resources
from pathlib import Path
from typing import Any

from .craft_schema import (  # noqa: F401 - SCHEMA re-exported
    _AIR,
    _FOIL,
    _HULL,
    _HYDRO,
    _INF,
    _MASS,
    _PROPULSION,
    _SENSORS,
    _SERVO,
    _STRUT,
    _TABLES,
    _TOP,
    _TOP_KEYS,
    SCHEMA,
    SERVO_KEYS,
    _Key,
)
from .params import (
    CraftParams,
    FoilParams,
    ServoParams,
    StrutParams,
    ref70,
    ref70_canard,
)

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10 has no tomllib; tomli is the same parser
    try:
        import tomli as tomllib  # type: ignore[no-redef]
    except ModuleNotFoundError:
        tomllib = None  # type: ignore[assignment]

__all__ = ["SCHEMA_VERSION", "SHIPPED", "CraftFileError", "dump_craft", "load_craft", "parse_craft",
           "resolve_craft", "save_craft", "shipped_craft_path"]

SCHEMA_VERSION = 1
"""Version of the craft-file layout that :func:`load_craft` reads and :func:`dump_craft` writes."""

SHIPPED: dict[str, tuple[str, Callable[..., CraftParams]]] = {
    "ref70": ("ref70.toml", ref70),
    "ref70_canard": ("ref70_canard.toml", ref70_canard),
}
"""Shipped craft: name -> (file in ``hydrofoil_env/craft/data``, the parameter function it equals)."""

class CraftFileError(ValueError):
    """A craft file that cannot be read; the one-line message names the file, the key, its unit and range."""



# ---------------------------------------------------------------------------------------------------
# reading


def _fmt(v: float) -> str:
    return f"{v:.6g}"


def _range_text(k: _Key, *, si: bool = False) -> str:
    """The allowed range in the unit of the key used (file unit, or SI for the alternative key)."""
    f = 1.0 if si else k.factor
    unit = k.si_unit if si else k.unit
    u = f" {unit}" if unit else ""
    lo, hi = k.lo / f, k.hi / f
    if lo == -_INF and hi == _INF:
        return f"a finite number{(' [' + unit + ']') if unit else ''}"
    if hi == _INF:
        return f"{'>' if k.lo_open else '>='} {_fmt(lo)}{u}"
    if lo == -_INF:
        return f"{'<' if k.hi_open else '<='} {_fmt(hi)}{u}"
    return f"in {'(' if k.lo_open else '['}{_fmt(lo)}, {_fmt(hi)}{')' if k.hi_open else ']'}{u}"


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


class _Reader:
    """Reads one parsed TOML document; every error names ``source`` and the key."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, message: str) -> CraftFileError:
        sep = " " if where else ""
        return CraftFileError(f"{self.source}: {where}{sep}{message}")

    def table(self, where: str, tbl: object, keys: tuple[_Key, ...], extra: tuple[str, ...] = ()) -> dict[str, Any]:
        """Check the keys of ``tbl`` (none missing, none unknown) and convert each value to SI."""
        if not isinstance(tbl, dict):
            raise self.fail(where, f"must be a table, got {_short(tbl)}")
        allowed = [k.key for k in keys] + [k.si_key for k in keys if k.si_key] + list(extra)
        for name in tbl:
            if name not in allowed:
                hint = difflib.get_close_matches(name, allowed, n=1)
                did = f"; did you mean {hint[0]!r}?" if hint else ""
                raise self.fail(where, f"unknown key {name!r}{did} (allowed: {', '.join(allowed)})")
        out: dict[str, Any] = {}
        for k in keys:
            has_file = k.key in tbl
            has_si = k.si_key is not None and k.si_key in tbl
            if has_file and has_si:
                raise self.fail(where, f"give one of {k.key} and {k.si_key}, not both")
            if not (has_file or has_si):
                if k.optional:
                    continue
                alt = f" (or {k.si_key} [{k.si_unit}])" if k.si_key else ""
                unit = f" [{k.unit}]" if k.unit else ""
                raise self.fail(where, f"missing key {k.key}{unit}{alt}: {k.doc}")
            out[k.attr] = self.value(where, k, tbl[k.key] if has_file else tbl[k.si_key], si=has_si)
        return out

    def value(self, where: str, k: _Key, raw: object, *, si: bool = False) -> Any:
        key = k.si_key if si else k.key
        if k.kind == "str":
            if not isinstance(raw, str):
                raise self.fail(where, f"{key} must be a string, got {_short(raw)}")
            if k.choices and raw not in k.choices:
                raise self.fail(where, f"{key} must be one of {', '.join(map(repr, k.choices))}, got {_short(raw)}")
            return raw
        if k.kind == "bool":
            if not isinstance(raw, bool):
                raise self.fail(where, f"{key} must be true or false, got {_short(raw)}")
            return raw
        if k.kind == "int":
            if isinstance(raw, bool) or not isinstance(raw, int) or not k.lo <= raw <= k.hi:
                raise self.fail(where, f"{key} must be an integer in [{int(k.lo)}, {int(k.hi)}], got {_short(raw)}")
            return raw
        if k.kind == "vec3":
            if (not isinstance(raw, list) or len(raw) != 3 or not all(_is_number(c) for c in raw)
                    or not all(math.isfinite(float(c)) for c in raw)):
                raise self.fail(where, f"{key} must be [x, y, z] in m (three finite numbers), got {_short(raw)}")
            return tuple(float(c) for c in raw)
        if k.kind == "span" and raw == "span":
            return None
        if not _is_number(raw):
            span = ' or "span"' if k.kind == "span" else ""
            raise self.fail(where, f"{key} must be a number{span} ({_range_text(k, si=si)}), got {_short(raw)}")
        x = float(raw)
        value = x if (si or k.factor == 1.0) else x * k.factor
        if not math.isfinite(x) or not _inside(k, value):
            raise self.fail(where, f"{key} must be {_range_text(k, si=si)}, got {_short(raw)}")
        return value

    def bounded(self, where: str, k: _Key, value: float, lo: float, hi: float, why: str, *,
                lo_open: bool = False) -> None:
        """A cross-field check: ``value`` [SI] must lie in [lo, hi] (bounds from other keys)."""
        bad = value <= lo if lo_open else value < lo
        if bad or value > hi:
            kk = _Key(k.key, k.attr, k.kind, k.unit, k.doc, lo, hi, lo_open, False, k.factor)
            raise self.fail(where, f"{k.key} must be {_range_text(kk)} ({why}), got {_short(value / k.factor)}")


def _inside(k: _Key, v: float) -> bool:
    lo_ok = v > k.lo if k.lo_open else v >= k.lo
    hi_ok = v < k.hi if k.hi_open else v <= k.hi
    return lo_ok and hi_ok


def _short(v: object) -> str:
    text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _key(keys: tuple[_Key, ...], attr: str) -> _Key:
    return next(k for k in keys if k.attr == attr)


def _build(rd: _Reader, where: str, cls: type, kw: dict[str, Any]) -> Any:
    try:
        return cls(**kw)
    except (TypeError, ValueError) as exc:  # a dataclass rule the file checks did not catch
        raise rd.fail(where, str(exc)) from None


def _array(rd: _Reader, doc: dict, name: str) -> list:
    arr = doc[name]
    if not isinstance(arr, list) or not all(isinstance(t, dict) for t in arr):
        raise rd.fail(f"[[{name}]]", "must be an array of tables ([[" + name + "]] sections)")
    return arr


def _item_where(name: str, i: int, item: dict) -> str:
    label = item.get("name")
    return f"[[{name}]] #{i + 1}" + (f" {label!r}:" if isinstance(label, str) else ":")


def _from_document(doc: dict, source: str) -> CraftParams:
    rd = _Reader(source)
    if "schema_version" not in doc:
        raise rd.fail("", f"missing key schema_version (this hydrofoil-env reads craft files of schema "
                          f"{SCHEMA_VERSION})")
    ver = doc["schema_version"]
    if isinstance(ver, bool) or not isinstance(ver, int):
        raise rd.fail("", f"schema_version must be an integer, got {_short(ver)}")
    if ver != SCHEMA_VERSION:
        raise rd.fail("", f"schema_version {ver} is not supported: this hydrofoil-env reads schema {SCHEMA_VERSION}")
    tables = ("mass", "foils", "struts", "hull", "propulsion", "servos", "sensors", "hydro", "air")
    for name in doc:
        if name not in _TOP_KEYS:
            hint = difflib.get_close_matches(name, _TOP_KEYS, n=1)
            did = f"; did you mean {hint[0]!r}?" if hint else ""
            raise rd.fail("", f"unknown top-level key or table {name!r}{did} (allowed: {', '.join(_TOP_KEYS)})")
    top = rd.table("", {k: v for k, v in doc.items() if k not in tables}, _TOP, extra=("schema_version",))
    for t in tables:
        if t not in doc:
            raise rd.fail("", f"missing table [{t}]" if t not in ("foils", "struts") else f"missing [[{t}]] tables")
    parts: dict[str, Any] = {}
    for name, cls, keys in _TABLES:
        kw = rd.table(f"[{name}]", doc[name], keys)
        if name == "mass":
            bound = 0.99 * math.sqrt(kw["ixx"] * kw["izz"])
            rd.bounded("[mass]", _key(_MASS, "ixz"), kw["ixz"], -bound, bound, "0.99 sqrt(ixx izz)")
        if name == "hydro":
            rd.bounded("[hydro]", _key(_HYDRO, "rewet_depth"), kw["rewet_depth"], kw["vent_inception"], 5.0,
                       "at least vent_inception_chords")
            model = kw.get("unsteady_lift", "quasi_steady")
            if model in ("sears", "theodorsen_sears") and kw["lift_lag_chords"] != 0.0:
                raise rd.fail("[hydro]", f"unsteady_lift = {model!r} replaces the lag: lift_lag_chords must be 0 "
                                         f"chords, got {_short(kw['lift_lag_chords'])}")
            if model == "lag" and kw["lift_lag_chords"] == 0.0:
                raise rd.fail("[hydro]", "unsteady_lift = 'lag' needs lift_lag_chords > 0 chords, got 0.0")
        parts[name] = _build(rd, f"[{name}]", cls, kw)
    keel = parts["hull"].keel_z

    foils = []
    raw_foils = _array(rd, doc, "foils")
    for i, item in enumerate(raw_foils):
        where = _item_where("foils", i, item)
        kw = rd.table(where, item, _FOIL)
        if kw["effective_span"] is not None:
            rd.bounded(where, _key(_FOIL, "effective_span"), kw["effective_span"], kw["span"], 1e3,
                       "at least span_m")
        rd.bounded(where, _key(_FOIL, "z"), kw["z"], keel, 50.0, f"below the keel: [hull] keel_z_m = {keel:g}",
                   lo_open=True)
        foils.append(_build(rd, where, FoilParams, kw))
    acts = sorted(f.actuator for f in foils)
    if acts != [0, 1, 2]:
        raise rd.fail("[[foils]]", f"must be three foils on actuators 0 and 1 (the split foil's port and "
                                   f"starboard halves) and 2 (the single foil), got actuators {acts}")

    struts = []
    raw_struts = _array(rd, doc, "struts")
    for i, item in enumerate(raw_struts):
        where = _item_where("struts", i, item)
        kw = rd.table(where, item, _STRUT)
        rd.bounded(where, _key(_STRUT, "z_root"), kw["z_root"], -_INF, keel,
                   f"the strut meets the hull: at or above [hull] keel_z_m = {keel:g}")
        # its foil: the nearest in plan view (below the keel, so below the strut's root)
        k_near, f_near = min(enumerate(foils), key=lambda kf: math.hypot(kf[1].x - kw["x"], kf[1].y - kw["y"]))
        rd.bounded(where, _key(_STRUT, "z_tip"), kw["z_tip"], f_near.z, 60.0,
                   f"down to its foil, [[foils]] #{k_near + 1} {f_near.name!r} at z_m = {f_near.z:g}")
        struts.append(_build(rd, where, StrutParams, kw))
    if len(struts) != 3:
        raise rd.fail("[[struts]]", f"must be three struts (one per foil), got {len(struts)}")
    steer = [s.name for s in struts if s.steerable]
    if len(steer) != 1:
        raise rd.fail("[[struts]]", f"exactly one strut must be steerable (the rudder), got {len(steer)}")

    servo_tbl = doc["servos"]
    rd.table("[servos]", servo_tbl, (), extra=SERVO_KEYS)  # a table of the four sub-tables, nothing else
    servos = []
    for name in SERVO_KEYS:
        if name not in servo_tbl:
            raise rd.fail("", f"missing table [servos.{name}]")
        servos.append(_build(rd, f"[servos.{name}]", ServoParams, rd.table(f"[servos.{name}]", servo_tbl[name],
                                                                           _SERVO)))
    return _build(rd, "", CraftParams, dict(
        name=top["name"], design_speed=top["design_speed"], design_depth=top["design_depth"],
        mass=parts["mass"], foils=tuple(foils), struts=tuple(struts), hull=parts["hull"],
        propulsion=parts["propulsion"], servos=tuple(servos), sensors=parts["sensors"], hydro=parts["hydro"],
        air=parts["air"]))


def parse_craft(text: str, source: str = "<craft file>") -> CraftParams:
    """A craft from the text of a craft file (see the module docstring).

    Args:
        text: The TOML text.
        source: Name used in error messages (the file's path).

    Raises:
        CraftFileError: (a ``ValueError``) one line naming ``source``, the key, its unit and the allowed range.
    """
    if not isinstance(text, str):
        raise CraftFileError(f"{source}: the craft file text must be a string, got {type(text).__name__}")
    if tomllib is None:
        raise CraftFileError(f"{source}: reading craft files needs Python >= 3.11 (tomllib) or the tomli package")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CraftFileError(f"{source}: not a valid TOML file ({exc})") from None
    return _from_document(doc, source)


def load_craft(path: str | os.PathLike) -> CraftParams:
    """Read and validate a craft file.

    Args:
        path: The ``.toml`` file.

    Returns:
        The craft (SI inside: radians, m/s).

    Raises:
        CraftFileError: (a ``ValueError``) for a file that cannot be read or holds a bad value; one
            line naming the file, the key, its unit and the allowed range.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise CraftFileError(f"a craft file must be a path, got {type(path).__name__}")
    p = Path(path).expanduser()
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise CraftFileError(f"{p}: cannot read the craft file ({exc.strerror or type(exc).__name__})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise CraftFileError(f"{p}: not a text file (a craft file is UTF-8 TOML)") from None
    return parse_craft(text, str(p))


# ---------------------------------------------------------------------------------------------------
# writing


def _toml_string(s: str) -> str:
    out = ['"']
    for ch in s:
        o = ord(ch)
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif o < 0x20 or o == 0x7F:
            out.append(f"\\u{o:04X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _exact_in_unit(x: float, factor: float) -> float | None:
    """The shortest decimal d with float(d) * factor == x bit for bit, or None."""
    d0 = x / factor
    if not math.isfinite(d0):
        return None
    candidates = [float(f"{d0:.{n}g}") for n in range(1, 18)]
    candidates += [math.nextafter(d0, _INF), math.nextafter(d0, -_INF)]
    for c in candidates:
        if (c * factor).hex() == x.hex():
            return c
    return None


def _float_text(x: float) -> str:
    if not math.isfinite(x):
        raise ValueError(f"cannot write the non-finite number {x!r}")
    return repr(float(x))


def _line(key: str, value: str, comment: str) -> str:
    text = f"{key} = {value}"
    return f"{text:<40}# {comment}" if len(text) < 40 else f"{text}  # {comment}"


def _comment(k: _Key) -> str:
    if k.rng:
        return f"{k.doc}; {k.rng}"
    if k.choices:
        return f"{k.doc}; one of {', '.join(k.choices)}"
    if k.kind in ("str", "bool", "vec3"):
        return k.doc + (" [m]" if k.kind == "vec3" else "")
    if k.kind == "int":
        return f"{k.doc}; {int(k.lo)}-{int(k.hi)}"
    rng = _range_text(k)
    if rng.startswith("a finite number"):
        return f"{k.doc}{' [' + k.unit + ']' if k.unit else ''}"
    return f"{k.doc}; {rng}"


def _lines(obj: object, keys: tuple[_Key, ...]) -> list[str]:
    out = []
    for k in keys:
        v = getattr(obj, k.attr)
        if k.kind == "str":
            out.append(_line(k.key, _toml_string(v), _comment(k)))
        elif k.kind == "bool":
            out.append(_line(k.key, "true" if v else "false", _comment(k)))
        elif k.kind == "int":
            out.append(_line(k.key, str(int(v)), _comment(k)))
        elif k.kind == "vec3":
            out.append(_line(k.key, "[" + ", ".join(_float_text(c) for c in v) + "]", _comment(k)))
        elif k.kind == "span" and v is None:
            out.append(_line(k.key, '"span"', _comment(k)))
        elif k.factor == 1.0:
            out.append(_line(k.key, _float_text(v), _comment(k)))
        else:
            d = _exact_in_unit(float(v), k.factor)
            if d is None:  # no decimal in the file unit maps back exactly: write SI
                out.append(_line(k.si_key or k.key, _float_text(v), _comment(k) + f" (given in {k.si_unit})"))
            else:
                out.append(_line(k.key, _float_text(d), _comment(k)))
    return out


_HEADER = """\
# hydrofoil-env craft file, schema {version}: {name}
# Read with hydrofoil_env.craft.craft_file.load_craft, checked with `hydrofoil-craft check FILE`.
# Units are in the key names (_m, _kg, _kgm2 = kg m^2, _n = newton, _deg, _deg_per_s, _kn = knots, _s,
# _chords = depth / local chord); keys without a suffix are dimensionless numbers, counts, flags or names.
# An angle may be given in radians instead (_rad, _rad_per_s), a speed in m/s (_m_per_s).
# Body axes at the CG: x forward, y starboard, z down (a z is a depth below the CG).
# Every key is required; unknown keys are refused. Ranges are given after each key.
"""


def dump_craft(params: CraftParams) -> str:
    """The craft file of ``params`` (TOML text, schema :data:`SCHEMA_VERSION`).

    Every float is written with ``repr`` (angles as the shortest decimal degrees, speeds as the
    shortest decimal knots that convert back to the same float), so ``parse_craft(dump_craft(p)) == p``
    bit for bit; this is checked before returning.

    Raises:
        ValueError: ``params`` is not a CraftParams, or it cannot be a craft file (e.g. not three
            foils on actuators 0-2; the message is the reader's).
    """
    if not isinstance(params, CraftParams):
        raise ValueError(f"params must be a CraftParams, got {type(params).__name__}")
    out = [_HEADER.format(version=SCHEMA_VERSION, name=params.name.replace("\n", " ")).rstrip("\n"), "",
           f"schema_version = {SCHEMA_VERSION}"]
    out += _lines(params, _TOP)
    sections: list[tuple[str, object, tuple[_Key, ...]]] = [("[mass]", params.mass, _MASS)]
    sections += [("[[foils]]", f, _FOIL) for f in params.foils]
    sections += [("[[struts]]", s, _STRUT) for s in params.struts]
    sections += [("[hull]", params.hull, _HULL), ("[propulsion]", params.propulsion, _PROPULSION)]
    sections += [(f"[servos.{n}]", s, _SERVO) for n, s in zip(SERVO_KEYS, params.servos, strict=True)]
    sections += [("[sensors]", params.sensors, _SENSORS), ("[hydro]", params.hydro, _HYDRO),
                 ("[air]", params.air, _AIR)]
    for head, obj, keys in sections:
        out += ["", head] + _lines(obj, keys)
    text = "\n".join(out) + "\n"
    back = parse_craft(text, f"dump_craft({params.name!r})")
    if not _identical(back, params):
        raise ValueError(f"dump_craft({params.name!r}): the file does not read back bit-identically")
    return text


def _identical(a: object, b: object) -> bool:
    """Equal field by field, floats bit for bit (``-0.0`` is not ``0.0``)."""
    if isinstance(a, float) and isinstance(b, float):
        return a.hex() == b.hex()
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_identical(x, y) for x, y in zip(a, b, strict=True))
    if hasattr(a, "__dataclass_fields__") and type(a) is type(b):
        return all(_identical(getattr(a, f.name), getattr(b, f.name)) for f in fields(a))  # type: ignore[arg-type]
    return type(a) is type(b) and a == b


def save_craft(params: CraftParams, path: str | os.PathLike) -> Path:
    """Write the craft file of ``params`` to ``path`` (UTF-8); return the path."""
    text = dump_craft(params)
    p = Path(path).expanduser()
    p.write_text(text, encoding="utf-8")
    return p


# ---------------------------------------------------------------------------------------------------
# shipped craft and name-or-file resolution


def shipped_craft_path(name: str) -> Path:
    """The shipped file of craft ``name`` (one of :data:`SHIPPED`)."""
    if name not in SHIPPED:
        raise ValueError(f"craft name must be one of {', '.join(SHIPPED)}, got {name!r}")
    return Path(str(resources.files(__package__) / "data" / SHIPPED[name][0]))


def resolve_craft(spec: object, *, what: str = "craft", params_ok: bool = True) -> CraftParams:
    """A craft from a shipped name (``ref70``, ``ref70_canard``), the path of a ``.toml`` craft file, or a CraftParams.

    Args:
        spec: The name, path or parameters.
        what: The option's name for messages (e.g. ``"--craft"``).
        params_ok: Accept a CraftParams (and say so in the message); False for a command-line option.

    Raises:
        ValueError: naming ``what`` for anything else; :class:`CraftFileError` for a bad file.
    """
    if params_ok and isinstance(spec, CraftParams):
        return spec
    if isinstance(spec, str) and spec in SHIPPED:
        return SHIPPED[spec][1]()
    if isinstance(spec, (str, os.PathLike)):
        p = Path(spec).expanduser()
        if p.suffix.lower() == ".toml" or p.exists():
            return load_craft(p)
    also = ", or a CraftParams" if params_ok else ""
    raise ValueError(f"{what} must be a shipped craft name ({', '.join(SHIPPED)}) or the path of a .toml craft "
                     f"file{also}, got {spec!r}")
