"""Accuracy of ``sea_sampling="step"`` (sea held over the RK4 step) against ``"stage"`` (exact per stage).

1. Paper case: upper sea state 4 Neumann spectral sea (200 components), 40 kn, head sea, the ACS
   (default tuning) through ``simulate(..., command=callable, control_dt=0.05)``, 60 s at
   dt = 0.01 s. Reported: RMS of the steering-station acceleration and of the pitch deviation in
   each mode and the RMS of their difference as a % of the stage-mode RMS; for scale, the same
   difference between stage mode at dt = 0.01 s and dt = 0.005 s.
2. Convergence order of step mode in regular waves (the RK4 test case: 1 m / 40 m head sea,
   2 s, dt = 0.02, 0.01, 0.005, 0.0025 s): max state difference between successive halvings.

Usage::

    python benchmarks/sea_sampling_accuracy.py [--json OUT.json] [--duration 60] [--seed 1]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydrofoil_env.constants import DEG, G, kn_to_mps  # noqa: E402
from hydrofoil_env.control import acs_command, acs_params, acs_reset  # noqa: E402
from hydrofoil_env.craft import build_model, ref70  # noqa: E402
from hydrofoil_env.craft.layout import D_SENS, SENSOR_NAMES  # noqa: E402
from hydrofoil_env.sea.core_view import calm_view, components_view  # noqa: E402
from hydrofoil_env.sea.sea_states import resolve_spectrum  # noqa: E402
from hydrofoil_env.sea.spectral import SpectralSea  # noqa: E402
from hydrofoil_env.sim import CoreState, advance, evaluate, simulate, trim  # noqa: E402

AZ = SENSOR_NAMES.index("az_steering")
BOW = SENSOR_NAMES.index("bow_height")


def paper_case(model, duration: float, seed: int, dt: float, mode: str):
    tr = trim(model, speed=kn_to_mps(40.0))
    _, d = evaluate(model, tr.state, tr.command, calm_view(1))
    h_set = float(d[0, D_SENS + BOW])
    spec = resolve_spectrum("neumann", sea_state="upper-4")
    sea = SpectralSea(spec, heading=0.0, rng=np.random.default_rng(seed), n=1, n_components=200)
    p = acs_params(model)
    state = {"s": acs_reset(p, tr.command[None])}
    setpoint = np.array([[h_set, 0.0, tr.speed]])

    def acs(t, measured, st):
        u, state["s"] = acs_command(p, state["s"], measured, setpoint, 0.05)
        return u

    trj = simulate(model, sea, acs, duration=duration, dt=dt, initial=tr, control_dt=0.05, sea_sampling=mode)
    every = int(round(0.01 / dt))  # compare on the 100 Hz grid
    return trj.sensors[0, ::every, AZ], trj.x[0, ::every, 4] - tr.pitch


def _rms(a):
    return float(np.sqrt(np.mean(np.square(a))))


def regular_order(model, mode: str):
    tr = trim(model)
    k = 2 * np.pi / 40.0
    w = np.sqrt(G * k)
    sea = components_view(np.full((1, 1), 0.5), np.full((1, 1), w), np.full((1, 1), -k), np.zeros((1, 1)),
                          np.full((1, 1), 0.4))
    x = tr.state.x.copy()
    x[0, 3] = 0.5 * DEG
    x[0, 8] = 0.2
    st = CoreState(x, tr.state.aux)
    cmd = tr.command.copy()
    cmd[3] = 0.5 * DEG
    idx = [2, 3, 4, 6, 7, 8, 9, 10, 11]
    dts = [0.02, 0.01, 0.005, 0.0025]
    xs = [advance(model, st, cmd, sea, 0.0, dt, int(round(2.0 / dt)), sea_sampling=mode).state.x[0, idx]
          for dt in dts]
    errs = [float(np.abs(a - b).max()) for a, b in zip(xs[:-1], xs[1:], strict=True)]
    orders = [float(np.log2(a / b)) for a, b in zip(errs[:-1], errs[1:], strict=True)]
    return {"dt": dts[:-1], "max_diff_to_half_dt": errs, "observed_order": orders}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    model = build_model(ref70())
    az_s, th_s = paper_case(model, args.duration, args.seed, 0.01, "stage")
    az_p, th_p = paper_case(model, args.duration, args.seed, 0.01, "step")
    az_h, th_h = paper_case(model, args.duration, args.seed, 0.005, "stage")
    res = {
        "paper_case": {
            "duration_s": args.duration, "seed": args.seed, "dt": 0.01,
            "rms_az_steering_stage": _rms(az_s), "rms_az_steering_step": _rms(az_p),
            "rms_pitch_dev_deg_stage": _rms(th_s) / DEG, "rms_pitch_dev_deg_step": _rms(th_p) / DEG,
            "az_diff_step_vs_stage_pct": 100 * _rms(az_p - az_s) / _rms(az_s),
            "pitch_diff_step_vs_stage_pct": 100 * _rms(th_p - th_s) / _rms(th_s),
            "az_diff_stage_dt_vs_dt2_pct": 100 * _rms(az_h - az_s) / _rms(az_s),
            "pitch_diff_stage_dt_vs_dt2_pct": 100 * _rms(th_h - th_s) / _rms(th_s),
            "az_diff_step_vs_stage_dt2_pct": 100 * _rms(az_p - az_h) / _rms(az_h),
            "pitch_diff_step_vs_stage_dt2_pct": 100 * _rms(th_p - th_h) / _rms(th_h),
        },
        "regular_convergence": {m: regular_order(model, m) for m in ("stage", "step")},
    }
    print(json.dumps(res, indent=2))
    if args.json is not None:
        args.json.write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
