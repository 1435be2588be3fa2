"""Shaped-noise fits as data: the grid of fitted conditions and the on-disk store (issue 17)."""

from __future__ import annotations

import json
import math
import os
import warnings

import numpy as np
import pytest

from hydrofoil_env.caches import Memo
from hydrofoil_env.sea import fit_store
from hydrofoil_env.sea import shaped_noise as sn
from hydrofoil_env.sea.sea_states import resolve_spectrum
from hydrofoil_env.sea.shaped_noise import fit as snfit

SEA = resolve_spectrum("neumann", sea_state=3)
FIELDS = snfit._ARRAY_FIELDS


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty user cache and an empty per-process memo."""
    monkeypatch.setenv("HYDROFOIL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(snfit, "_FITS", Memo("test", 32, register=False))
    monkeypatch.setattr(fit_store, "_WARNED", set())
    return fit_store.cache_dir()


def _entries(d):
    return sorted(n for n in os.listdir(d) if n.endswith(".npz")) if d.exists() else []


def test_fit_conditions_grid():
    assert sn.fit_conditions(20.5778, 0.3) == (20.6, math.radians(17.0))
    assert sn.fit_conditions(0.04, math.pi) == (0.0, -math.pi)  # 180 deg is stored as -180 deg
    assert sn.fit_conditions(12.0, -0.3)[1] == -sn.fit_conditions(12.0, 0.3)[1]
    assert sn.fit_conditions(12.0, 2 * math.pi + 0.01)[1] == math.radians(1.0)


def test_a_stored_fit_reads_back_bit_for_bit_and_both_heading_signs_share_it(cache):
    fresh = sn.fit_shaped_noise(SEA, speed=15.03, heading=0.5, n_pole_pairs=4)
    assert (fresh.speed, fresh.heading) == (15.0, math.radians(29.0))
    assert len(_entries(cache)) == 1
    snfit._FITS.clear()
    loaded = sn.fit_shaped_noise(SEA, speed=14.98, heading=0.51, n_pole_pairs=4)  # same grid point
    assert loaded is not fresh
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(loaded, f), getattr(fresh, f), err_msg=f)
        assert not getattr(loaded, f).flags.writeable
    for f in snfit._SCALAR_FIELDS + ("depth", "speed", "heading"):
        assert getattr(loaded, f) == getattr(fresh, f), f
    mirrored = sn.fit_shaped_noise(SEA, speed=15.0, heading=-0.5, n_pole_pairs=4)
    assert mirrored.heading == -math.radians(29.0) and len(_entries(cache)) == 1
    np.testing.assert_array_equal(mirrored.C, fresh.C)
    # another depth or order is another entry
    sn.fit_shaped_noise(SEA, speed=15.0, heading=0.5, n_pole_pairs=4, depth=2.5)
    assert len(_entries(cache)) == 2


def test_the_sea_reuses_the_fit_of_its_grid_point(cache):
    fit = sn.fit_shaped_noise(SEA, speed=15.0, heading=0.0, n_pole_pairs=4)
    sea = sn.ShapedNoiseSea(SEA, speed=15.02, heading=0.004, rng=np.random.default_rng(0), dt=0.05, fit=fit)
    assert sea.fit is fit and sea.speed == 15.02  # the sea keeps the exact speed (eq 16 delays)
    with pytest.raises(ValueError, match="grid point"):
        sn.ShapedNoiseSea(SEA, speed=15.2, heading=0.0, rng=np.random.default_rng(0), dt=0.05, fit=fit)


def test_first_writer_wins(cache):
    key = {"probe": 1}
    a = {"x": np.array([1.0, 2.0])}
    got, _ = fit_store.save(key, a, {"n": 1})
    assert got is a
    theirs, meta = fit_store.save(key, {"x": np.array([9.0, 9.0])}, {"n": 2})
    np.testing.assert_array_equal(theirs["x"], a["x"])
    assert meta["n"] == 1 and not [n for n in os.listdir(cache) if n.startswith(".tmp-")]


def test_a_damaged_entry_warns_is_refitted_and_replaced(cache):
    fit = sn.fit_shaped_noise(SEA, speed=15.0, heading=1.0, n_pole_pairs=4)
    (name,) = _entries(cache)
    (cache / name).write_bytes(b"not a zip")
    snfit._FITS.clear()
    with pytest.warns(RuntimeWarning, match="unreadable"):
        again = sn.fit_shaped_noise(SEA, speed=15.0, heading=1.0, n_pole_pairs=4)
    assert np.allclose(again.C, fit.C, rtol=1e-6)
    snfit._FITS.clear()
    fit_store._WARNED.clear()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        third = sn.fit_shaped_noise(SEA, speed=15.0, heading=1.0, n_pole_pairs=4)  # the replaced entry reads
    np.testing.assert_array_equal(third.C, again.C)


def test_an_unwritable_cache_warns_and_still_fits(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv("HYDROFOIL_CACHE_DIR", str(blocker))  # a file: the directory cannot be made
    monkeypatch.setattr(snfit, "_FITS", Memo("test", 32, register=False))
    monkeypatch.setattr(fit_store, "_WARNED", set())
    with pytest.warns(RuntimeWarning, match="HYDROFOIL_CACHE_DIR"):
        fit = sn.fit_shaped_noise(SEA, speed=15.0, heading=0.2, n_pole_pairs=4)
    assert np.all(np.isfinite(fit.C))


def test_cache_dir_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.delenv("HYDROFOIL_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert fit_store.cache_dir() == tmp_path / "hydrofoil-env" / f"shaped-noise-fits-v{fit_store.FIT_VERSION}"


def test_shipped_fits_read_under_this_version():
    """Every shipped entry is found under its own key with this FIT_VERSION (regenerate them on a bump)."""
    names = sorted(n for n in os.listdir(fit_store.SHIPPED_DIR) if n.endswith(".npz"))
    assert len(names) == 25  # Neumann 2, 3, 4, 5, upper-4 x 5 headings at 40 kn (see the folder's README)
    for name in names:
        with np.load(fit_store.SHIPPED_DIR / name, allow_pickle=False) as z:
            key = json.loads(str(z["meta"]))["key"]
        assert fit_store.entry_name(key) == name
        arrays, meta = fit_store.load(key)
        assert meta["version"] == fit_store.FIT_VERSION and np.all(np.isfinite(arrays["C"]))
        assert np.max(arrays["max_error_db"]) < 1.0 and np.max(arrays["phase_error_deg"]) < 10.0


def test_the_paper_case_sea_comes_from_the_shipped_fits(cache):
    """Upper sea state 4, 40 kn, head sea: no fit at all (nothing is written to the user cache)."""
    sea = sn.ShapedNoiseSea(resolve_spectrum("neumann", sea_state="upper-4"), speed=40 * 0.514444, heading=0.0,
                            rng=np.random.default_rng(0), dt=0.025)
    assert sea.fit.speed == 20.6 and _entries(cache) == []
