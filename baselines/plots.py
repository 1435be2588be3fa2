"""Figures of evaluated runs in the paper's layout (matplotlib imported lazily, Agg backend).

* Fig 2: steering-station acceleration time histories in regular waves (grid of heights/lengths);
* Fig 3: a turn in regular waves (heading, roll, rudder, forward-foil depth, acceleration);
* Fig 4: time responses in a random sea (acceleration, pitch, roll, bow height, foil depth);
* Fig 5: wave-height encounter spectrum (under the bow sensor) against the target;
* Fig 6: steering-station vertical-acceleration spectrum;
* Fig 7: pitch-angle spectrum.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from hydrofoil_env.analysis.spectral import welch_psd
from hydrofoil_env.constants import DEG, FOOT, G

from .evaluate import EvalResult

__all__ = ["plot_fig2", "plot_run", "plot_spectra", "plot_time_random", "plot_turn"]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _title(r: EvalResult) -> str:
    m = r.metrics
    sea = m["sea"] if m["sea"] != "regular" else f"regular {m['wave_height_ft']:g} ft / {m['wave_length_ft']:g} ft"
    tun = f" ({m['acs_tuning']})" if m.get("acs_tuning") else ""
    return f"{m['controller']}{tun}, {sea}, {m['speed_kn']:g} kn, heading {m['heading_deg']:g} deg"


def plot_time_random(r: EvalResult, path: str, *, window_s: float = 60.0) -> None:
    """Fig 4: time responses in a random sea over the first ``window_s`` after the warm-up."""
    plt = _plt()
    trj = r.trajectory
    t = trj.t
    sel = (t >= r.warmup) & (t <= r.warmup + window_s)
    fig, ax = plt.subplots(5, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t[sel], r.sea_elevation_bow[sel] / FOOT)
    ax[0].set_ylabel("wave at bow [ft]")
    ax[1].plot(t[sel], trj.sensors[0, sel, 6] / G)
    ax[1].axhline(0.25, color="r", ls=":")
    ax[1].axhline(-0.25, color="r", ls=":")
    ax[1].set_ylabel("a_z steering [g]")
    ax[2].plot(t[sel], trj.eta[0, sel, 4] / DEG)
    ax[2].set_ylabel("pitch [deg]")
    ax[3].plot(t[sel], trj.foil_depth[0, sel, 0] / FOOT, label="fwd port")
    ax[3].plot(t[sel], trj.foil_depth[0, sel, 2] / FOOT, label="aft")
    ax[3].set_ylabel("foil depth [ft]")
    ax[3].legend(loc="upper right", fontsize=7)
    ax[4].plot(t[sel], trj.delta[0, sel, 0] / DEG, label="fwd port flap")
    ax[4].plot(t[sel], trj.delta[0, sel, 2] / DEG, label="aft flap")
    ax[4].set_ylabel("flap [deg]")
    ax[4].legend(loc="upper right", fontsize=7)
    ax[4].set_xlabel("time [s]")
    ax[0].set_title("Fig 4 (ours): " + _title(r), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_spectra(r: EvalResult, folder: str, tag: str = "", *, target_psd=None) -> list[str]:
    """Figs 5-7: wave, steering-acceleration and pitch spectra (Welch, encounter domain, per Hz)."""
    plt = _plt()
    trj = r.trajectory
    k0 = int(round(r.warmup / trj.dt))
    dt = trj.dt
    out = []
    specs = [
        ("fig5_wave_spectrum", r.sea_elevation_bow[k0:] / FOOT, "wave height PSD [ft$^2$/Hz]", None),
        ("fig6_accel_spectrum", trj.sensors[0, k0:, 6] / FOOT, "a_z steering PSD [(ft/s$^2$)$^2$/Hz]",
         (r.metrics["rms_accel_steering_ftps2"], "ft/s$^2$", 3.54, 0.4)),
        ("fig7_pitch_spectrum", trj.sensors[0, k0:, 1] / DEG, "pitch PSD [deg$^2$/Hz]",
         (r.metrics["rms_pitch_deg"], "deg", 1.04, 0.25)),
    ]
    for name, x, ylabel, ref in specs:
        f, p = welch_psd(x, dt, segment_s=min(60.0, 0.5 * x.size * dt))
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(f, p, label="ours (Welch, 60 s segments)")
        if name.startswith("fig5") and target_psd is not None:
            ax.plot(f, target_psd(f) / FOOT**2, "k--", label="target encounter spectrum")
        if ref is not None:
            ax.axvline(ref[3], color="r", ls=":", label=f"paper: rms {ref[2]} {ref[1]} centred {ref[3]} Hz")
            ax.set_title(f"{name.split('_')[0].upper()} (ours rms {ref[0]:.2f} {ref[1]}): " + _title(r), fontsize=8)
        else:
            ax.set_title(f"{name.split('_')[0].upper()}: " + _title(r), fontsize=8)
        ax.set_xlim(0, 2.0)
        ax.set_xlabel("encounter frequency [Hz]")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
        fig.tight_layout()
        pth = os.path.join(folder, f"{name}{tag}.png")
        fig.savefig(pth, dpi=110)
        plt.close(fig)
        out.append(pth)
    return out


def plot_turn(r: EvalResult, path: str) -> None:
    """Fig 3: a turn in regular waves."""
    plt = _plt()
    trj = r.trajectory
    t = trj.t
    fig, ax = plt.subplots(6, 1, figsize=(8, 10), sharex=True)
    ax[0].plot(t, np.unwrap(trj.eta[0, :, 5]) / DEG)
    ax[0].set_ylabel("heading [deg]")
    ax[1].plot(t, trj.eta[0, :, 3] / DEG)
    ax[1].set_ylabel("roll [deg]")
    ax[2].plot(t, trj.delta[0, :, 3] / DEG)
    ax[2].set_ylabel("rudder [deg]")
    ax[3].plot(t, trj.nu[0, :, 5] / DEG)
    ax[3].set_ylabel("yaw rate [deg/s]")
    ax[4].plot(t, trj.foil_depth[0, :, 0] / FOOT, label="fwd port")
    ax[4].plot(t, trj.foil_depth[0, :, 1] / FOOT, label="fwd stbd")
    ax[4].set_ylabel("fwd foil depth [ft]")
    ax[4].legend(fontsize=7)
    ax[5].plot(t, trj.sensors[0, :, 6] / G)
    ax[5].set_ylabel("a_z steering [g]")
    ax[5].set_xlabel("time [s]")
    ax[0].set_title("Fig 3 (ours): " + _title(r), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_fig2(results: Sequence[EvalResult], path: str, *, window_s: float = 15.0) -> None:
    """Fig 2: steering-station acceleration in regular waves, one panel per (height, length)."""
    plt = _plt()
    n = len(results)
    fig, ax = plt.subplots(n, 1, figsize=(8, 1.6 * n + 1), sharex=True, squeeze=False)
    for a, r in zip(ax[:, 0], results, strict=True):
        trj = r.trajectory
        t = trj.t
        t0 = t[-1] - window_s
        sel = t >= t0
        a.plot(t[sel] - t0, trj.sensors[0, sel, 6] / G)
        m = r.metrics
        a.set_ylabel("a_z [g]", fontsize=7)
        a.text(0.01, 0.8, f"H {m['wave_height_ft']:g} ft, lambda {m['wave_length_ft']:g} ft", transform=a.transAxes,
               fontsize=7)
    ax[-1, 0].set_xlabel("time [s]")
    ax[0, 0].set_title("Fig 2 (ours): steering-station acceleration in regular waves, "
                       f"{results[0].metrics['speed_kn']:g} kn, heading {results[0].metrics['heading_deg']:g} deg",
                       fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_run(r: EvalResult, folder: str, tag: str = "") -> list[str]:
    """All figures that apply to one run; returns the written paths."""
    out = []
    m = r.metrics
    if m.get("turn_rate_dps") is not None:
        p = os.path.join(folder, f"fig3_turn{tag}.png")
        plot_turn(r, p)
        out.append(p)
    elif m["sea"] == "regular":
        p = os.path.join(folder, f"fig2_regular{tag}.png")
        plot_fig2([r], p)
        out.append(p)
    else:
        p = os.path.join(folder, f"fig4_time{tag}.png")
        plot_time_random(r, p)
        out.append(p)
        out += plot_spectra(r, folder, tag)
    return out
