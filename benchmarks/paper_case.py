"""Paper case (upper SS4, 40 kn, head sea, Neumann, 600 s): ACS default/paper tunings, shaped-noise and
spectral seas, and trim held; prints a table and writes JSON.

    python benchmarks/paper_case.py --json /tmp/paper_case.json [--duration-s 600] [--seeds 1 2 3]
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from baselines.cli_eval import _jsonable, table
from baselines.paper import PAPER, paper_case


def main(argv=None) -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--duration-s", type=float, default=600.0)
    p.add_argument("--seeds", type=int, nargs="+", default=[1])
    p.add_argument("--cases", nargs="+", default=["acs:default:shaped_noise", "acs:default:spectral",
                                                  "acs:paper:shaped_noise", "acs:paper:spectral",
                                                  "none:default:shaped_noise"])
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    runs = []
    for case in a.cases:
        ctrl, tun, sea = case.split(":")
        for seed in a.seeds:
            t0 = time.perf_counter()
            r = paper_case(controller=ctrl, tuning=tun, sea=sea, duration=a.duration_s, seed=seed)
            r.metrics["wall_s"] = time.perf_counter() - t0
            runs.append(r.metrics)
            print(f"{case} seed {seed}: {r.metrics['wall_s']:.1f} s wall", file=sys.stderr, flush=True)
    print(table(runs))
    print(f"paper: {PAPER}")
    for m in runs:
        print(f"{m['controller']:>5} {m['acs_tuning'] or '-':>8} {m['sea']:>12} seed {m['seed']}: "
              f"rms a {m['rms_accel_steering_ftps2']:.2f} ft/s2 ({m['rms_accel_steering_mps2']:.3f} m/s2), "
              f"2sig {m['sig_accel_steering_g']:.3f} g, max {m['max_accel_steering_g']:.3f} g, "
              f"peak {m['accel_peak_hz']:.2f} Hz, pitch {m['rms_pitch_deg']:.2f} deg @ {m['pitch_peak_hz']:.2f} Hz, "
              f"broach {m['broaches']}, hull {m['hull_contacts']}, min foil depth {m['min_foil_depth_m']:.2f} m, "
              f"wall {m['wall_s']:.1f} s")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({"runs": _jsonable(runs)}, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
