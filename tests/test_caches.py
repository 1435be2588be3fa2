"""The explicit caches (hydrofoil_env.caches): bounds, identity keys, clear_caches changes no result."""

import gc
import weakref

import numpy as np
import pytest

from hydrofoil_env.caches import IdentityMemo, Memo, clear_caches
from hydrofoil_env.craft import build_model, ref70, sampling
from hydrofoil_env.sea.factory import make_sea, make_spectrum_from_selectors
from hydrofoil_env.sim import CoreState, advance, core, trim


class _Thing:
    pass


def test_memo_is_bounded_oldest_first():
    m = Memo("test", 3, register=False)
    for k in range(5):
        assert m.store(k, str(k)) == str(k)
    assert len(m) == 3 and m.lookup(0) is None and m.lookup(1) is None and m.lookup(4) == "4"
    m.store(4, "again")  # replacing a key drops nothing
    assert len(m) == 3 and m.lookup(2) == "2"
    with pytest.raises(ValueError, match="None"):
        m.store(9, None)
    m.clear()
    assert len(m) == 0 and m.lookup(4) is None
    with pytest.raises(ValueError):
        Memo("test", 0, register=False)


def test_identity_memo_holds_its_keys_and_checks_identity():
    m = IdentityMemo("test", 2, register=False)
    a, b = _Thing(), _Thing()
    m.store((a, b), "ab")
    assert m.lookup(a, b) == "ab" and m.lookup(b, a) is None and m.lookup(a, _Thing()) is None
    m.store((b,), "b")  # one object: its own key
    assert m.lookup(b) == "b" and m.lookup(a) is None and m.lookup(_Thing()) is None and m.lookup(a, b) == "ab"
    ref = weakref.ref(a)
    del a
    gc.collect()
    assert ref() is not None  # the entry keeps the keyed object alive, so its id cannot be reused
    m.clear()
    gc.collect()
    assert ref() is None


def test_clear_caches_empties_the_owners_and_changes_no_bit():
    model = build_model(ref70())
    tr = trim(model, speed=20.6)
    spectrum = make_spectrum_from_selectors("neumann", sea_state=4, hs=None, wind_speed=None)
    view = make_sea("spectral", rng=np.random.default_rng(4), speed=20.6, heading=0.5, spectrum=spectrum,
                    n_components=60, n=2).core_view()
    st = CoreState(np.repeat(tr.state.x, 2, 0), np.repeat(tr.state.aux, 2, 0))

    def fly(parallel: bool) -> np.ndarray:
        res = advance(model, st, tr.command, view, 0.0, 0.025, 20, record=True, final_diag=True, parallel=parallel)
        return np.concatenate([res.state.x.ravel(), res.records.diag.ravel(), res.final_diag.ravel()])

    warm = [fly(False), fly(True)]
    assert len(core._FLAT_MODELS) > 0 and len(sampling._LINE_CACHE) > 0
    clear_caches()
    assert len(core._FLAT_MODELS) == 0 and len(core._FLAT_SEAS) == 0 and len(sampling._LINE_CACHE) == 0
    cold = [fly(False), fly(True)]  # the pool is started again
    for w, c in zip(warm, cold, strict=True):
        assert np.array_equal(w, c)
