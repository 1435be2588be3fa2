"""Port/starboard mirror of the env's observations and actions (a craft symmetric about its centreline).

Reflecting the world in the craft's centre plane (y -> -y) maps a flight at wave heading h onto the
flight at -h: roll, roll rate, yaw rate and heading error change sign, the forward port and starboard
flaps swap, the rudder changes sign, and every other channel (pitch, pitch rate, the centreline
accelerometers, bow height, speed, the aft flap) is unchanged. Both maps are their own inverse.
``tests/envs/test_mirror.py`` flies the env at +h and -h and checks the observations against them.
"""

from __future__ import annotations

import numpy as np

from ..craft.model import S_CHORD, S_X, S_Y, S_Z
from .spaces import ACTION_NAMES, OBS_NAMES

__all__ = ["ACTION_MIRROR", "OBS_MIRROR", "check_mirror_symmetric", "mirror_action", "mirror_obs"]

_OBS_RULE = {"phi": ("phi", -1.0), "p": ("p", -1.0), "r": ("r", -1.0), "heading_error": ("heading_error", -1.0),
             "delta_port": ("delta_stbd", 1.0), "delta_stbd": ("delta_port", 1.0),
             "delta_rudder": ("delta_rudder", -1.0)}
_ACT_RULE = {k: v for k, v in _OBS_RULE.items() if k in ACTION_NAMES}  # the actions are the surface channels


def _table(names: tuple[str, ...], rule: dict[str, tuple[str, float]]) -> tuple[np.ndarray, np.ndarray]:
    src = np.array([names.index(rule.get(n, (n, 1.0))[0]) for n in names], dtype=np.int64)
    sign = np.array([rule.get(n, (n, 1.0))[1] for n in names])
    return src, sign


OBS_MIRROR = _table(OBS_NAMES, _OBS_RULE)
"""(source channel, sign) of every mirrored observation channel: mirrored[k] = sign[k] * obs[src[k]]."""
ACTION_MIRROR = _table(ACTION_NAMES, _ACT_RULE)
"""(source channel, sign) of every mirrored action channel."""


def mirror_obs(obs: np.ndarray) -> np.ndarray:
    """Mirrored observations, (..., 16) -> (..., 16)."""
    src, sign = OBS_MIRROR
    return np.asarray(obs)[..., src] * sign.astype(np.asarray(obs).dtype)


def mirror_action(action: np.ndarray) -> np.ndarray:
    """Mirrored actions, (..., 4) -> (..., 4)."""
    src, sign = ACTION_MIRROR
    return np.asarray(action)[..., src] * sign.astype(np.asarray(action).dtype)


def _sorted_rows(a: np.ndarray) -> np.ndarray:
    """Rows sorted by (x, y)."""
    return a[np.lexsort((a[:, 1], a[:, 0]))]


def check_mirror_symmetric(model, *, atol: float = 1e-9) -> None:
    """Raise ``ValueError`` unless the craft is symmetric about its centreline (so the mirror maps hold).

    Checks the sensor stations (on the centreline), the strips (in mirror pairs of equal chord on
    mirrored foils) and the two forward servos (equal limits).
    """
    sens = np.asarray(model.sens, dtype=float)
    if np.abs(sens[:, 1]).max() > atol:
        raise ValueError("the mirror-symmetric policy needs a craft with its sensors on the centreline "
                         f"(sensor y = {sens[:, 1].tolist()} m)")
    a = np.asarray(model.strip, dtype=float)[:, [S_X, S_Y, S_Z, S_CHORD]]
    b = a * np.array([1.0, -1.0, 1.0, 1.0])  # the strips reflected in the centre plane
    if not np.allclose(_sorted_rows(a), _sorted_rows(b), atol=1e-6):
        raise ValueError("the mirror-symmetric policy needs a craft whose strips are symmetric about the centreline")
    servo = np.asarray(model.servo, dtype=float)
    if not np.allclose(servo[0], servo[1]):
        raise ValueError("the mirror-symmetric policy needs equal port and starboard flap servos")
