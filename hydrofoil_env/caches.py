"""The package's in-process caches as explicit objects: each has one owner module, a bound and a stated lifetime.

Every cache here is a pure memo: a hit returns what a miss would compute from the same inputs,
so :func:`clear_caches` changes no result, only time (the next call recomputes or reloads). The
caches are per process: a spawned worker starts empty, a forked one starts with a copy of the
parent's (nothing is shared between processes). Each owner documents what its cache holds.

- :class:`Memo`: keyed by a hashable value; at most ``max_size`` entries, the oldest dropped first.
- :class:`IdentityMemo`: keyed by the identity of objects (``id()``). An entry holds the objects
  themselves, so none of them can be collected and its id reused while it is cached, and a hit
  also checks ``is`` on each. In-place changes to a keyed object are therefore not seen by the key:
  an owner caches only what stays valid for the object's life (e.g. tuples of its own arrays).

The instances (owner: what; bound):
``sim.core._FLAT_MODELS`` (model -> its fields and line set as plain tuples; 16),
``sim.core._FLAT_SEAS`` (sea view -> its fields as a plain tuple; 4, views can be large),
``sim.core._POOL`` (the core's thread pool; one),
``craft.sampling._LINE_CACHE`` (strip, hull and strut arrays -> their :class:`LineSet`; 64),
``envs.step_kernel._ROW_PLANS`` (info keys -> the row getter of ``info_row``; 64),
``sea.spectral._EDGE_CACHE`` (spectrum, energy, binning, count -> read-only bin edges; 64),
``sea.spectral._BINS_CACHE`` (spectrum, speed, heading, count, energy -> read-only encounter bins; 64),
``sea.shaped_noise.fit._FITS`` (spectrum and condition -> the shared read-only fit; 32).
"""

from __future__ import annotations

from typing import Any, Protocol

__all__ = ["IdentityMemo", "Memo", "clear_caches", "register"]


class _Clearable(Protocol):
    def clear(self) -> None: ...


_REGISTERED: list[_Clearable] = []


def register(cache: _Clearable) -> None:
    """Add a cache (anything with ``clear()``) to those :func:`clear_caches` empties."""
    _REGISTERED.append(cache)


def clear_caches() -> None:
    """Empty every registered cache of the modules imported so far (results are unchanged).

    Use it to free memory, or to time a cold start; tests that need an isolated cache should
    monkeypatch the owner's instance with a fresh unregistered one instead.
    """
    for cache in _REGISTERED:
        cache.clear()


class Memo:
    """A bounded memo: at most ``max_size`` entries, the oldest dropped first.

    Args:
        name: The owner's name for it (``module._NAME``), for messages and ``repr``.
        max_size: Largest number of entries (>= 1).
        register: Add it to :func:`clear_caches` (off for test-local instances).
    """

    __slots__ = ("_entries", "max_size", "name")

    def __init__(self, name: str, max_size: int, *, register: bool = True) -> None:
        if max_size < 1:
            raise ValueError(f"max_size must be >= 1, got {max_size!r}")
        self.name = name
        self.max_size = int(max_size)
        self._entries: dict[Any, Any] = {}
        if register:
            _REGISTERED.append(self)

    def lookup(self, key: Any) -> Any:
        """The value stored for ``key``, or None (values are never None)."""
        return self._entries.get(key)

    def store(self, key: Any, value: Any) -> Any:
        """Store ``value`` for ``key`` (dropping the oldest entry when full) and return it."""
        if value is None:
            raise ValueError(f"{self.name}: None cannot be cached (it means a miss)")
        entries = self._entries
        if key not in entries and len(entries) >= self.max_size:
            entries.pop(next(iter(entries), None), None)
        entries[key] = value
        return value

    def clear(self) -> None:
        """Drop every entry."""
        self._entries.clear()

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, {len(self)}/{self.max_size})"


class IdentityMemo(Memo):
    """A bounded memo keyed by the identity of one or more objects (see the module docstring)."""

    __slots__ = ()

    def lookup(self, *objs: Any) -> Any:  # type: ignore[override]
        """The value stored for exactly these objects (``is``), or None (~0.3 us for one object)."""
        if len(objs) == 1:  # the hot path (the core's per-call lookups)
            obj = objs[0]
            hit = self._entries.get(id(obj))
            return hit[1] if hit is not None and hit[0][0] is obj else None
        hit = self._entries.get(tuple([id(o) for o in objs]))
        if hit is None:
            return None
        for a, b in zip(hit[0], objs, strict=True):
            if a is not b:
                return None
        return hit[1]

    def store(self, objs: tuple, value: Any) -> Any:  # type: ignore[override]
        """Store ``value`` for the objects ``objs`` (held by the entry) and return it."""
        if value is None:
            raise ValueError(f"{self.name}: None cannot be cached (it means a miss)")
        key = id(objs[0]) if len(objs) == 1 else tuple([id(o) for o in objs])
        super().store(key, (tuple(objs), value))
        return value
