"""Top-level cell functions for the sweep tests (importable by worker processes)."""

from __future__ import annotations

import os

import numpy as np

EVAL_GRID = ["--sea", "spectral", "--sea-state", "3", "upper-4", "--heading-deg", "0", "180", "--duration-s", "20",
             "--warmup-s", "5", "--seed", "7", "--no-progress"]
"""The 2 x 2 hydrofoil-eval grid of the equality tests (spectral sea: a bit-reproducible generator)."""


def seeded_draw(cell: dict) -> dict:
    """A seeded random draw and the worker's pid."""
    rng = np.random.default_rng(cell["seed"])
    return {"seed": cell["seed"], "x": rng.standard_normal(3).tolist(), "pid": os.getpid()}


def fails_on_three(cell: dict) -> int:
    """Raise for seed 3 (a failing cell), else return seed squared."""
    if cell["seed"] == 3:
        raise ZeroDivisionError(f"cell with seed {cell['seed']} divides by zero")
    return cell["seed"] ** 2
