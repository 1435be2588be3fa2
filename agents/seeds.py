"""The seed scheme: training, in-training evaluation and benchmark seeds never overlap.

=============================== ==================================== ==========================
use                             seed of episode stream / run         range
=============================== ==================================== ==========================
training sub-env i, run seed S  ``S * 1000 + i``                     [0, 10^9)
held-out evaluation episode j   ``1_000_000_000 + S * 1000 + j``     [10^9, 2 * 10^9)
benchmark (hydrofoil-benchmark) ``2_000_000_000 + k``, k = 0, 1, ... [2 * 10^9, 2 * 10^9 + 1000)
=============================== ==================================== ==========================

with S in [0, 999999], i < 1000 sub-envs, j < 1000 evaluation episodes and k < 1000 benchmark
seeds. Training sub-env i draws its episodes (sea realisation, randomised sea state) from the
generator seeded with its seed; the held-out episodes are re-seeded identically before every
periodic evaluation; the benchmark seeds are the same for every controller and every run.
"""

from __future__ import annotations

from .checks import int_in

__all__ = ["BENCHMARK_BASE", "EVAL_BASE", "MAX_RUN_SEED", "MAX_STREAMS", "benchmark_seeds", "eval_seed", "train_seed"]

MAX_RUN_SEED = 999_999
"""Largest run seed ``S``."""

MAX_STREAMS = 1000
"""Sub-envs per run, evaluation episodes per run and benchmark seeds are each below this."""

EVAL_BASE = 1_000_000_000
BENCHMARK_BASE = 2_000_000_000


def train_seed(seed: int) -> int:
    """Seed of training sub-env 0 of run seed ``seed`` (sub-env i gets this + i)."""
    return int_in("--seed", seed, 0, MAX_RUN_SEED) * MAX_STREAMS


def eval_seed(seed: int) -> int:
    """Seed of held-out evaluation episode 0 of run seed ``seed`` (episode j gets this + j)."""
    return EVAL_BASE + train_seed(seed)


def benchmark_seeds(n: int) -> list[int]:
    """The ``n`` benchmark seeds (identical for every controller and model)."""
    int_in("--seeds", n, 1, MAX_STREAMS)
    return [BENCHMARK_BASE + k for k in range(n)]
