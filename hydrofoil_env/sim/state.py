"""State layout of the batched core, index constants, named slices and state validation.

Per craft (row i of the ``(n, ...)`` arrays of a :class:`CoreState`):

``x`` (NX = 16 + NS, more with the unsteady-hydrodynamics options, :func:`layout`) continuous state integrated by RK4:

====== ======================= ===========================================
index  name                    unit
====== ======================= ===========================================
0-2    x, y, z (NED, CG)       m (z positive down)
3-5    phi, theta, psi         rad (theta + = bow up, phi + = stbd down)
6-8    u, v, w (body)          m/s
9-11   p, q, r (body)          rad/s
12-15  actuator positions      rad (port flap, stbd flap, single flap, rudder)
16-    strip lift states       C_L (inert unless HydroParams.lift_lag_chords > 0), or with
                               unsteady_lift="sears" 2 NS lagged angles [rad], "theodorsen_sears"
                               4 NS (craft/layout.py); then 4 downwash-delay states with
                               HydroParams.downwash_delay
====== ======================= ===========================================

``aux`` (NA = 25 + NS) discrete flags and event counters, updated once per step (see
:mod:`hydrofoil_env.craft.layout`). Commands are ``(n, 5)``: four actuator commands [rad] and the
throttle [0, 1].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..craft.layout import (
    A_BROACH_COUNT,
    A_BROACH_NOW,
    A_HULL_COUNT,
    A_HULL_NOW,
    A_SAT_COUNT,
    A_SAT_NOW,
    A_STRIP_VENT,
    A_STRIP_VENT_COUNT,
    A_STRUT_VENT,
    A_STRUT_VENT_COUNT,
    C_PORT,
    C_RUDDER,
    C_SINGLE,
    C_STBD,
    C_THROTTLE,
    COMMAND_NAMES,
    I_DELTA,
    I_LIFT,
    IP,
    IPHI,
    IPSI,
    IQ,
    IR,
    ITHETA,
    IU,
    IV,
    IW,
    IX,
    IY,
    IZ,
    N_CMD,
    SENSOR_NAMES,
    STATE_NAMES,
    n_aux,
    n_diag,
    n_state,
)
from ..craft.model import P_DW_DELAY, P_SEARS, CraftModel
from ..craft.unsteady import N_DELAY

__all__ = [
    "A_BROACH_COUNT", "A_BROACH_NOW", "A_HULL_COUNT", "A_HULL_NOW", "A_SAT_COUNT", "A_SAT_NOW",
    "A_STRIP_VENT", "A_STRIP_VENT_COUNT", "A_STRUT_VENT", "A_STRUT_VENT_COUNT",
    "C_PORT", "C_RUDDER", "C_SINGLE", "C_STBD", "C_THROTTLE", "COMMAND_NAMES",
    "DELTA", "ETA", "I_DELTA", "I_LIFT", "IP", "IPHI", "IPSI", "IQ", "IR", "ITHETA", "IU", "IV", "IW",
    "IX", "IY", "IZ", "N_CMD", "NU", "SENSOR_NAMES", "STATE_NAMES",
    "CoreState", "StateLayout", "layout", "validate_command", "validate_state",
]

ETA = slice(0, 6)
"""eta = [x, y, z, phi, theta, psi] in ``x``."""
NU = slice(6, 12)
"""nu = [u, v, w, p, q, r] in ``x``."""
DELTA = slice(12, 16)
"""Actuator positions in ``x``."""


class StateLayout(NamedTuple):
    """Sizes of the per-craft arrays of one model (``lift``, ``delay``: the unsteady-lift and downwash-delay states)."""

    n_strips: int
    n_state: int
    n_aux: int
    n_diag: int
    lift: slice
    delay: slice


def layout(model: CraftModel) -> StateLayout:
    """Array sizes and the lift-state slice of ``model``."""
    ns = model.strip.shape[0]
    nl = (1, 2, 4)[int(model.scal[P_SEARS])]
    nd = N_DELAY if model.scal[P_DW_DELAY] > 0.5 else 0
    return StateLayout(ns, n_state(ns, nl, nd), n_aux(ns), n_diag(ns), slice(I_LIFT, I_LIFT + nl * ns),
                       slice(I_LIFT + nl * ns, I_LIFT + nl * ns + nd))


class CoreState(NamedTuple):
    """State of n craft.

    Attributes:
        x: (n, NX) continuous state.
        aux: (n, NA) discrete flags and event counters.
    """

    x: np.ndarray
    aux: np.ndarray

    def copy(self) -> CoreState:
        """Deep copy."""
        return CoreState(self.x.copy(), self.aux.copy())


def _name(j: int) -> str:
    return STATE_NAMES[j] if j < len(STATE_NAMES) else f"lift[{j - I_LIFT}]"


def validate_state(model: CraftModel, state: CoreState) -> CoreState:
    """Check shapes and finiteness; return C-contiguous float64 copies.

    Raises:
        ValueError: naming the first bad entry (e.g. ``state.x[3, 'theta']``).
    """
    lay = layout(model)
    if not isinstance(state, CoreState):
        raise ValueError(f"state must be a CoreState, got {type(state).__name__}")
    x = np.array(state.x, dtype=float, order="C", ndmin=2)
    aux = np.array(state.aux, dtype=float, order="C", ndmin=2)
    if x.ndim != 2 or x.shape[1] != lay.n_state:
        raise ValueError(f"state.x must have shape (n, {lay.n_state}), got {np.shape(state.x)}")
    if aux.shape != (x.shape[0], lay.n_aux):
        raise ValueError(f"state.aux must have shape ({x.shape[0]}, {lay.n_aux}), got {np.shape(state.aux)}")
    bad = ~np.isfinite(x)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise ValueError(f"state.x[{i}, {_name(j)!r}] must be finite, got {x[i, j]!r}")
    if (~np.isfinite(aux)).any():
        i, j = np.argwhere(~np.isfinite(aux))[0]
        raise ValueError(f"state.aux[{i}, {j}] must be finite, got {aux[i, j]!r}")
    return CoreState(x, aux)


def validate_command(command: np.ndarray, n: int) -> np.ndarray:
    """Broadcast a command to (n, 5) float64 and check it (finite; throttle in [0, 1]).

    Raises:
        ValueError: naming the bad entry.
    """
    u = np.asarray(command, dtype=float)
    if u.ndim == 1:
        u = u[None, :]
    if u.ndim != 2 or u.shape[1] != N_CMD or u.shape[0] not in (1, n):
        raise ValueError(f"command must have shape (5,) or ({n}, 5), got {np.shape(command)}")
    u = np.array(np.broadcast_to(u, (n, N_CMD)), dtype=float, order="C")  # writeable: one numba signature
    bad = ~np.isfinite(u)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise ValueError(f"command[{i}, {COMMAND_NAMES[j]!r}] must be finite, got {u[i, j]!r}")
    th = u[:, C_THROTTLE]
    if ((th < 0.0) | (th > 1.0)).any():
        i = int(np.argmax((th < 0.0) | (th > 1.0)))
        raise ValueError(f"command[{i}, 'throttle'] must be in [0, 1], got {th[i]!r}")
    return u
