"""The algorithms leaderboard (issue 15 item 5): hydrofoil-benchmark JSONs of several trained policies, one table.

Each entry is ``NAME=BENCHMARK_JSON[:RUN_DIR]``; ``RUN_DIR`` (a hydrofoil-train run folder or a shipped
policy folder) supplies the training wall time and env steps from its ``run_state.json``. Every JSON
must come from the same benchmark command (sea states, headings, seeds, duration, simulation): the
script refuses entries whose cells or seeds differ. Per sea state, over all its headings and seeds:
crashed runs, the mean RMS steering-station acceleration of the surviving runs [m/s^2], broaches and
hull contacts; and the number of (sea state, heading) cells where the policy is smoother than the ACS
with both surviving every seed. The ACS row is the ``acs`` controller of the first JSON that has one.

    P=agents/policies
    python benchmarks/algorithms_table.py \\
        "PPO (mirror)=$P/ppo_residual_mirror_ss2345/benchmark.json:$P/ppo_residual_mirror_ss2345" \\
        "SAC=$P/sac_residual_ss2345/benchmark.json:$P/sac_residual_ss2345" [--json OUT.json]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np


def _load(entry: str) -> tuple[str, dict, dict | None]:
    name, sep, rest = entry.partition("=")
    if not sep or not name:
        raise SystemExit(f"entry must be NAME=BENCHMARK_JSON[:RUN_DIR], got {entry!r}")
    path, _, run_dir = rest.partition(":")
    with open(path, encoding="utf-8") as f:
        bench = json.load(f)
    state = None
    if run_dir:
        with open(os.path.join(run_dir, "run_state.json"), encoding="utf-8") as f:
            state = json.load(f)
    return name, bench, state


def _cells(bench: dict) -> set:
    return {(r["sea_state"], r["heading_deg"], r["seed"]) for r in bench["runs"]}


def per_sea_state(runs: list[dict], controller: str) -> dict[int, dict]:
    """Crashes, surviving-run mean RMS a_z, broaches and contacts per sea state for one controller."""
    out = {}
    for ss in sorted({r["sea_state"] for r in runs}):
        rs = [r for r in runs if r["controller"] == controller and r["sea_state"] == ss]
        alive = [r["rms_accel_steering_mps2"] for r in rs if not r["terminated"]]
        out[ss] = {"runs": len(rs), "crashed": sum(r["terminated"] for r in rs),
                   "rms_accel_mps2": float(np.mean(alive)) if alive else None,
                   "broaches": sum(r["broaches"] for r in rs), "hull_contacts": sum(r["hull_contacts"] for r in rs)}
    return out


def smoother_cells(runs: list[dict], acs_runs: list[dict]) -> tuple[int, int]:
    """(cells smoother than the ACS, cells where both survive every seed)."""
    better = both = 0
    for ss, hd in sorted({(r["sea_state"], r["heading_deg"]) for r in runs}):
        m = [r for r in runs if r["sea_state"] == ss and r["heading_deg"] == hd]
        a = [r for r in acs_runs if r["sea_state"] == ss and r["heading_deg"] == hd]
        if not m or not a or any(r["terminated"] for r in m + a):
            continue
        both += 1
        better += np.mean([r["rms_accel_steering_mps2"] for r in m]) < np.mean([r["rms_accel_steering_mps2"]
                                                                              for r in a])
    return int(better), both


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("entries", nargs="+", help="NAME=BENCHMARK_JSON[:RUN_DIR]")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    loaded = [_load(e) for e in a.entries]
    ref = _cells(loaded[0][1])
    for name, bench, _ in loaded[1:]:
        if _cells(bench) != ref:
            raise SystemExit(f"{name}: its cells or seeds differ from {loaded[0][0]}'s; run the same benchmark command")
    acs = next((b["runs"] for _, b, _ in loaded if any(r["controller"] == "acs" for r in b["runs"])), None)
    acs_runs = [r for r in acs if r["controller"] == "acs"] if acs else []
    rows = []
    if acs_runs:
        rows.append({"name": "ACS (baseline)", "wall_min": None, "steps": None,
                     "per_sea_state": per_sea_state(acs_runs, "acs"), "smoother": None})
    for name, bench, state in loaded:
        model = [r for r in bench["runs"] if r["controller"] == "model"]
        rows.append({"name": name, "wall_min": None if state is None else state["wall_s_total"] / 60.0,
                     "steps": None if state is None else state["num_timesteps"],
                     "per_sea_state": per_sea_state(model, "model"),
                     "smoother": smoother_cells(model, acs_runs) if acs_runs else None})
    sss = sorted(rows[0]["per_sea_state"])
    n = rows[0]["per_sea_state"][sss[0]]["runs"]
    print("| controller | training wall [min] | env steps | " + " | ".join(
        f"SS{s}: crashed/{n}, RMS a_z [m/s^2], broaches/contacts" for s in sss) + " | smoother than ACS (cells) |")
    print("|---|---|---|" + "---|" * len(sss) + "---|")
    for r in rows:
        cells = []
        for s in sss:
            c = r["per_sea_state"][s]
            rms = "-" if c["rms_accel_mps2"] is None else f"{c['rms_accel_mps2']:.3f}"
            cells.append(f"{c['crashed']}, {rms}, {c['broaches']}/{c['hull_contacts']}")
        wall = "-" if r["wall_min"] is None else f"{r['wall_min']:.1f}"
        steps = "-" if r["steps"] is None else f"{r['steps'] / 1e6:.2f} M"
        sm = "-" if r["smoother"] is None else f"{r['smoother'][0]} of {r['smoother'][1]}"
        print(f"| {r['name']} | {wall} | {steps} | " + " | ".join(cells) + f" | {sm} |")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump({"command": sys.argv, "rows": rows}, f, indent=2,
                      default=lambda o: None if isinstance(o, float) and math.isnan(o) else o)
    return 0


if __name__ == "__main__":
    sys.exit(main())
