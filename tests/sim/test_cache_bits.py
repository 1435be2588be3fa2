"""Cold-compiled vs cache-loaded kernels give the same bits (issue 17).

MARKED ``cold_compile``: this test compiles the core once in a subprocess with an empty numba cache
(about 30-60 s on 2 cores). It compiles only what the rollout needs: the core kernel
(``sim.core._advance_flat``, one compile serves every sea mode), the shaped-noise filter and its
discretisation kernels. A second fresh process loads that cache (warm) and a third loads it again;
all three print hashes of the trim, of the sea views and of the states of the same seeded 100-step
rollouts (spectral sea and shaped-noise sea, the env's held-sea sampling and the recorded path; and
the spectral one with every unsteady foil term on), which must be equal part by part.

The shaped-noise fit cache is private to the test and empty at the start: the cold process fits
the filters (after its compiles, in a heap unlike a warm process's) and stores them; the warm
processes read them (a fresh fit is not reproducible to the last bit; stored fits are).
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

_ROLLOUT = r"""
import hashlib
import numpy as np
from hydrofoil_env.craft.model import build_model
from hydrofoil_env.craft.params import ref70
from hydrofoil_env.sea.factory import make_sea, make_spectrum_from_selectors
from hydrofoil_env.sim.core import advance
from hydrofoil_env.sim.trim import trim

def digest(*arrays):
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes() if isinstance(a, np.ndarray) else repr(a).encode())
    return h.hexdigest()[:16]

model = build_model(ref70())
tr = trim(model, speed=20.6)
print("PART trim", digest(tr.state.x, tr.state.aux, tr.command))
spectrum = make_spectrum_from_selectors("neumann", sea_state=4, hs=None, wind_speed=None)
rng = np.random.default_rng(5)
for sea in ("spectral", "shaped_noise"):
    obj = make_sea(sea, rng=np.random.default_rng(11), speed=20.6, heading=0.3, spectrum=spectrum,
                   n_components=100)
    view = obj.core_view_until(6.0) if sea == "shaped_noise" else obj.core_view()
    print("PART view_" + sea, digest(*view))
    state = tr.state
    h = []
    for k in range(50):  # 100 RK4 steps of 0.025 s in 2-step calls, varied flap commands
        cmd = tr.command + np.r_[rng.uniform(-0.05, 0.05, 4), 0.0]
        state = advance(model, state, cmd, view, 0.05 * k, 0.025, 2, sea_sampling="call").state
        h += [state.x, state.aux]
    _, (rx, _, rd), _ = advance(model, state, tr.command, view, 2.5, 0.025, 4, record=True, sea_sampling="step")
    print("PART rollout_" + sea, digest(*h, rx, rd))
    if sea == "spectral":  # the unsteady foil terms (their code is in the same kernels)
        from dataclasses import replace
        from hydrofoil_env.craft.params import HydroParams
        full = build_model(replace(ref70(), hydro=HydroParams(unsteady_lift="theodorsen_sears", downwash_delay=True,
                                                              wave_inertia=True)))
        tf = trim(full, speed=20.6)
        state, h = tf.state, []
        for k in range(50):
            state = advance(full, state, tf.command, view, 0.05 * k, 0.025, 2, sea_sampling="call").state
            h += [state.x]
        print("PART rollout_terms", digest(*h))
"""


def _run(numba_cache: str, fit_cache: str) -> dict[str, str]:
    env = dict(os.environ, NUMBA_CACHE_DIR=numba_cache, HYDROFOIL_CACHE_DIR=fit_cache, HYDROFOIL_QUIET_COMPILE="1")
    p = subprocess.run([sys.executable, "-c", _ROLLOUT], env=env, capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    parts = dict(ln.split()[1:3] for ln in p.stdout.splitlines() if ln.startswith("PART "))
    assert len(parts) == 6, p.stdout
    return parts


@pytest.mark.cold_compile
def test_cold_and_warm_cache_rollouts_are_bit_identical(tmp_path):
    numba_cache, fit_cache = str(tmp_path / "numba-cache"), str(tmp_path / "fit-cache")
    cold = _run(numba_cache, fit_cache)  # empty caches: compiles and fits
    assert os.listdir(numba_cache), "the cold run wrote no numba cache"
    assert any(n.endswith(".npz") for n in os.listdir(os.path.join(fit_cache, os.listdir(fit_cache)[0]))), \
        "the cold run stored no shaped-noise fit"
    warm = _run(numba_cache, fit_cache)  # loads both caches
    again = _run(numba_cache, fit_cache)
    differ = sorted(k for k in cold if not cold[k] == warm[k] == again[k])
    assert not differ, f"parts that differ between cold, warm and warm again: {differ} ({cold}, {warm}, {again})"
