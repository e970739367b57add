#!/usr/bin/python3
"""The guided flight over the planned path: what a Slocum will fly.

  tools/plot_guided.py GUIDED.json OUT.png [--sample FIELD.json] [--title TEXT]

GUIDED.json is the JSON of `auvplan evaluate ... --guidance slocum --json` or
of `auvplan plan --json` with a <guidance> element (docs/guidance.md), the
to_dict() of auvplan.evaluate(..., guidance="slocum"); the figure is
auvplan_plots.guided.guided_track (tools/auvplan_plots/guided.py). FIELD.json
(`auvplan sample`) adds the current as arrows (its first time).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from auvplan_plots.guided import guided_track  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("guided")
    ap.add_argument("out")
    ap.add_argument("--sample")
    ap.add_argument("--title")
    a = ap.parse_args()
    with open(a.guided) as f:
        guided = json.load(f)
    sample = None
    if a.sample:
        with open(a.sample) as f:
            sample = json.load(f)
    guided_track(guided, a.out, sample, a.title)
    print(a.out)


if __name__ == "__main__":
    main()
