"""The training curve of a run: episode returns (monitor) and held-out evaluations, as a PNG.

``python -m agents.curve RUN_DIR [OUT.png]`` (default ``RUN_DIR/training_curve.png``).
"""

from __future__ import annotations

import csv
import glob
import os
import sys

import numpy as np

from .atomic import read_json
from .callbacks import load_history

__all__ = ["load_monitor", "plot_training_curve"]


def load_monitor(run_dir: str) -> tuple[np.ndarray, np.ndarray]:
    """(cumulative env steps of finished episodes, episode returns) over all segments of a run."""
    rets, lens = [], []
    for path in sorted(glob.glob(os.path.join(run_dir, "monitor", "*.monitor.csv"))):
        with open(path, encoding="utf-8") as f:
            next(f)  # JSON header line
            rows = sorted(csv.DictReader(f), key=lambda r: float(r["t"]))
        rets += [float(r["r"]) for r in rows]
        lens += [int(r["l"]) for r in rows]
    return np.cumsum(np.asarray(lens, dtype=np.int64)), np.asarray(rets)


def _title(run_dir: str) -> str:
    c = read_json(os.path.join(run_dir, "config.json"))
    if c is None:
        return f"training curve: {os.path.basename(os.path.abspath(run_dir))}"
    ss = c.get("randomize_sea_states")
    sea = f"SS {ss[0]}-{ss[1]} random" if ss else f"SS {c.get('sea_state')}"
    return f"{c['algo'].upper()} {c['control']}, {sea}, {c['n_envs']} envs, seed {c['seed']}"


def plot_training_curve(run_dir: str, out: str | None = None) -> str:
    """Write the curve PNG (returns its path)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = out or os.path.join(run_dir, "training_curve.png")
    steps, rets = load_monitor(run_dir)
    hist = load_history(run_dir)
    ref = read_json(os.path.join(run_dir, "eval_acs_reference.json"))
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    if rets.size:
        ax1.plot(steps, rets, ".", ms=2, alpha=0.3, color="0.5", label="training episodes")
        w = min(50, rets.size)
        ax1.plot(steps[w - 1:], np.convolve(rets, np.ones(w) / w, mode="valid"), color="C0",
                 label=f"training, mean of {w}")
    if hist:
        t = np.array([h["timesteps"] for h in hist])
        m = np.array([h["mean_reward"] for h in hist])
        s = np.array([h["std_reward"] for h in hist])
        ax1.errorbar(t, m, yerr=s, fmt="o-", color="C1", ms=3, capsize=2, label="held-out evaluation")
        ax2.plot(t, [h["rms_accel_steering_mps2"] for h in hist], "o-", color="C1", ms=3, label="policy (held-out)")
    if ref is not None:
        ax1.axhline(ref["mean_reward"], color="k", ls="--", lw=1, label="ACS alone (zero residual)")
        ax2.axhline(ref["rms_accel_steering_mps2"], color="k", ls="--", lw=1, label="ACS alone (zero residual)")
    ax1.set_ylabel("episode return [-]")
    if ax1.get_legend_handles_labels()[0]:
        ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.set_ylabel("RMS steering-station accel [m/s$^2$]")
    ax2.set_xlabel("env steps")
    if ax2.get_legend_handles_labels()[0]:
        ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.suptitle(_title(run_dir))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: python -m agents.curve RUN_DIR [OUT.png]")
    print(plot_training_curve(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else None))
