"""Side and bow views of one craft, its foils and struts, and the local wave profile (matplotlib, lazy).

:func:`render_frame` draws one frame into an RGB array (``render_mode="rgb_array"``); a
:class:`HumanViewer` shows the same figure in a window (``render_mode="human"``). matplotlib is
imported only when the first frame is drawn.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..craft.layout import IPHI, IPSI, ITHETA, IX, IY, IZ
from ..craft.model import S_FOIL, S_X, S_Y, S_Z, CraftModel
from ..frames import rzyx
from ..sea.core_view import SeaView, sea_at

__all__ = ["HumanViewer", "render_frame"]

_HULL_LEN = 22.7
_HULL_BEAM = 6.55
_KEEL_Z = 2.0
_DECK_Z = -1.5


def _elevation(view: SeaView, i: int, t: float, xs: np.ndarray, ys: np.ndarray, x0: float, y0: float,
               R: np.ndarray) -> np.ndarray:
    out = np.empty(xs.size)
    for k in range(xs.size):
        # body-frame offset of the point from the CG (for the shaped-noise delays)
        d = R.T @ np.array([xs[k] - x0, ys[k] - y0, 0.0])
        out[k] = sea_at(*view, i, t, float(xs[k]), float(ys[k]), 0.0, float(d[0]), float(d[1]))[0]
    return out


def _figure(width: int, height: int):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width / 100.0, height / 100.0), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def draw(fig: Any, model: CraftModel, x: np.ndarray, view: SeaView, i: int, t: float, title: str = "") -> None:
    """Draw the side (x-z) and bow (y-z) views of craft row ``x`` (NX,) at time t into ``fig``."""
    fig.clear()
    grid = fig.add_gridspec(1, 2, width_ratios=(2.5, 1.0), wspace=0.25)
    ax1 = fig.add_subplot(grid[0])
    ax2 = fig.add_subplot(grid[1])
    R = rzyx(float(x[IPHI]), float(x[ITHETA]), float(x[IPSI]))
    pos = np.array([x[IX], x[IY], x[IZ]])

    def world(pts_b: np.ndarray) -> np.ndarray:
        return pos[None, :] + pts_b @ R.T

    c, s = math.cos(float(x[IPSI])), math.sin(float(x[IPSI]))
    # side view: along the course, elevation up (= -z)
    along = np.linspace(-25.0, 25.0, 101)
    wx, wy = pos[0] + along * c, pos[1] + along * s
    zeta = _elevation(view, i, t, wx, wy, pos[0], pos[1], R)
    ax1.fill_between(along, zeta, -8.0, color="#9ecae1", zorder=0)
    ax1.plot(along, zeta, color="#3182bd", lw=1.0)
    hx = _HULL_LEN / 2.0
    hull = np.array([[hx, 0, _DECK_Z], [hx, 0, _KEEL_Z * 0.3], [hx - 3.0, 0, _KEEL_Z], [-hx, 0, _KEEL_Z],
                     [-hx, 0, _DECK_Z], [hx, 0, _DECK_Z]])
    hw = world(hull)

    def side(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        d = p[:, :2] - pos[None, :2]
        return d[:, 0] * c + d[:, 1] * s, -p[:, 2]

    ax1.fill(*side(hw), color="#636363", zorder=2)
    strip = model.strip
    for f in range(3):
        m = strip[:, S_FOIL] == f
        if not m.any():
            continue
        xb = float(strip[m, S_X].mean())
        zb = float(strip[m, S_Z].mean())
        strut = world(np.array([[xb, 0.0, _KEEL_Z], [xb, 0.0, zb]]))
        ax1.plot(*side(strut), color="#252525", lw=2.0, zorder=3)
        foil = world(np.array([[xb + 0.6, 0.0, zb], [xb - 0.6, 0.0, zb]]))
        ax1.plot(*side(foil), color="#de2d26", lw=4.0, zorder=4)
    ax1.set_xlim(-25, 25)
    ax1.set_ylim(-8, 8)
    ax1.set_aspect("equal")
    ax1.set_title("side view (bow right)")
    ax1.set_xlabel("along course [m]")
    ax1.set_ylabel("height above mean water [m]")
    # bow view: across the course at the CG
    across = np.linspace(-10.0, 10.0, 61)
    wx2, wy2 = pos[0] - across * s, pos[1] + across * c
    zeta2 = _elevation(view, i, t, wx2, wy2, pos[0], pos[1], R)
    ax2.fill_between(across, zeta2, -8.0, color="#9ecae1", zorder=0)
    ax2.plot(across, zeta2, color="#3182bd", lw=1.0)
    hb = _HULL_BEAM / 2.0
    sect = world(np.array([[0, -hb, _DECK_Z], [0, -hb, _KEEL_Z * 0.5], [0, 0, _KEEL_Z], [0, hb, _KEEL_Z * 0.5],
                           [0, hb, _DECK_Z], [0, -hb, _DECK_Z]]))

    def front(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        d = p[:, :2] - pos[None, :2]
        return -d[:, 0] * s + d[:, 1] * c, -p[:, 2]

    ax2.fill(*front(sect), color="#636363", zorder=2)
    for k in range(strip.shape[0]):
        p = world(np.array([[strip[k, S_X], strip[k, S_Y], strip[k, S_Z]]]))
        ax2.plot(*front(p), "s", color="#de2d26", ms=3, zorder=4)
    ax2.set_xlim(-10, 10)
    ax2.set_ylim(-8, 8)
    ax2.set_aspect("equal")
    ax2.set_title("bow view (starboard right)")
    ax2.set_xlabel("across course [m]")
    fig.suptitle(title or f"t = {t:.2f} s")


def render_frame(model: CraftModel, x: np.ndarray, view: SeaView, i: int, t: float, *, width: int = 960,
                 height: int = 400, title: str = "") -> np.ndarray:
    """One RGB frame (height, width, 3) uint8 of craft row ``x`` (NX,) in sea row i at time t [s]."""
    fig = _figure(width, height)
    draw(fig, model, x, view, i, t, title)
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()


class HumanViewer:
    """A matplotlib window showing the same views (``render_mode="human"``)."""

    def __init__(self) -> None:
        import matplotlib.pyplot as plt

        self._plt = plt
        self._fig = plt.figure(figsize=(9.6, 4.0))

    def show(self, model: CraftModel, x: np.ndarray, view: SeaView, i: int, t: float, fps: float) -> None:
        """Redraw and pause for one frame."""
        draw(self._fig, model, x, view, i, t)
        self._fig.canvas.draw_idle()
        self._plt.pause(1.0 / fps)

    def close(self) -> None:
        """Close the window."""
        self._plt.close(self._fig)
