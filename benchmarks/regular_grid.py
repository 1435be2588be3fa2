"""ACS in regular waves over heights x lengths (paper Fig 2: 40 kn, following sea) and the 360-deg turn
in 5 ft / 75 ft waves (Fig 3); prints tables and writes JSON.

    python benchmarks/regular_grid.py --json /tmp/regular.json [--heading-deg 180] [--duration-s 60]
"""

from __future__ import annotations

import argparse
import json
import sys

from baselines.cli_eval import _jsonable
from baselines.paper import regular_grid, summary_markdown, turn_case


def main(argv=None) -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--heights-ft", type=float, nargs="+", default=[2.5, 5.0, 7.5])
    p.add_argument("--lengths-ft", type=float, nargs="+", default=[75.0, 150.0, 300.0])
    p.add_argument("--heading-deg", type=float, default=180.0)
    p.add_argument("--duration-s", type=float, default=60.0)
    p.add_argument("--turn-rate-dps", type=float, default=4.0)
    p.add_argument("--no-turn", action="store_true")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    grid = regular_grid(heights_ft=a.heights_ft, lengths_ft=a.lengths_ft, heading_deg=a.heading_deg,
                        duration=a.duration_s)
    turn = None if a.no_turn else turn_case(turn_rate_dps=a.turn_rate_dps,
                                            duration=20.0 + 360.0 / abs(a.turn_rate_dps))
    print(summary_markdown({}, grid, turn))
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(_jsonable({"regular": [r.metrics for r in grid], "turn": None if turn is None else turn.metrics}),
                      fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
