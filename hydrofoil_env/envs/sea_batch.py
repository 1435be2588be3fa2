"""The seas of a batch of env rows: one view for the core, rebuilt per reset row, shaped-noise tables in chunks."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..sea.core_view import MODE_TABLE, SeaView
from ..sim.core import sea_bound
from .config import SHAPED_NOISE_CHUNK

# ---------------------------------------------------------------------------------------------
# batched sea


class SeaBatch:
    """The seas of n craft as one :class:`SeaView` (one sea object per row, rebuilt at its reset).

    Component seas (calm, regular, spectral) copy their row into (n, N) arrays. Shaped-noise
    seas stream: each row's table covers its own time window and is extended by
    ``SHAPED_NOISE_CHUNK`` seconds (``core_view_until``) when the craft nears its end; rows are
    padded with zeros to a common length (padding is never read).
    """

    def __init__(self, generator: str, n: int, n_comp: int, dt: float, ramp_s: float = 0.0) -> None:
        self.generator = generator
        self.ramp_s = float(ramp_s)  # the sea ramp-in of every row from its reset (row time 0) [s]
        self.n = n
        self.dt = dt
        self.table_mode = generator == "shaped_noise"
        self.seas: list[Any] = [None] * n
        n_c = {"calm": 0, "regular": 1, "spectral": n_comp, "shaped_noise": 0}[generator]
        z = np.zeros((n, n_c))
        self._comp = [z.copy() for _ in range(5)]
        z1 = np.zeros(n)
        self._row = {k: z1.copy() for k in ("t0", "delay0", "cdx", "cdy", "chi_cos", "chi_sin", "k_c", "s0")}
        self._row["chi_cos"][:] = 1.0
        self._table = np.zeros((n, 2, 3))
        self.t_cover = np.full(n, np.inf if not self.table_mode else -np.inf)
        self.table_dt = 1.0
        self.zb = np.zeros(n)
        self.view = self._make_view()

    def _make_view(self) -> SeaView:
        r = self._row
        return SeaView(MODE_TABLE if self.table_mode else 0, *self._comp, self._table, r["t0"], self.table_dt,
                       r["delay0"], r["cdx"], r["cdy"], r["chi_cos"], r["chi_sin"], r["k_c"], r["s0"], 0.0,
                       self.ramp_s)

    def set_row(self, i: int, sea: Any, t: float) -> None:
        """Install sea object ``sea`` (n = 1) in row i, valid from simulation time t [s]."""
        self.seas[i] = sea
        if not self.table_mode:
            v = sea.core_view()
            for arr, src in zip(self._comp, (v.amp, v.omega, v.kx, v.ky, v.phase), strict=True):
                arr[i] = src[0]
            self.zb[i] = sea_bound(v)[0]
        else:
            self._extend(i, t)
        self.view = self._make_view()

    def _extend(self, i: int, t: float) -> None:
        v = self.seas[i].core_view_until(t + SHAPED_NOISE_CHUNK, t_start=t)
        tab = v.table[0]
        L = tab.shape[0]
        if L > self._table.shape[1]:
            new = np.zeros((self.n, L, 3))
            new[:, : self._table.shape[1]] = self._table
            self._table = new
        self._table[i] = 0.0
        self._table[i, :L] = tab
        self.table_dt = float(v.dt)
        for k, f in (("t0", v.t0), ("delay0", v.delay0), ("cdx", v.cdx), ("cdy", v.cdy), ("chi_cos", v.chi_cos),
                     ("chi_sin", v.chi_sin), ("k_c", v.k_c), ("s0", v.s0)):
            self._row[k][i] = f[0]
        self.zb[i] = np.abs(tab[:, 0]).max() + 1e-9 if L else 1e-9
        self.t_cover[i] = t + SHAPED_NOISE_CHUNK

    def ensure(self, t_now: np.ndarray, dt: float) -> None:
        """Extend the shaped-noise rows whose table ends before ``t_now + dt`` [s] (their next step)."""
        if not self.table_mode:
            return
        need = np.flatnonzero(t_now + dt + 1e-9 > self.t_cover)
        if need.size:
            for i in need:
                self._extend(int(i), float(t_now[i]))
            self.view = self._make_view()

    def rows_view(self, rows: np.ndarray) -> SeaView:
        """A view of the given rows only (copies)."""
        v = self.view
        return SeaView(*(f[rows] if isinstance(f, np.ndarray) else f for f in v))
