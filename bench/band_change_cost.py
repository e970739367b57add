#!/usr/bin/python3
"""What <guidance band_change_cost> does to the Lofoten example (docs/guidance.md,
"Band changes"): the plan's time and band changes, and the exported list's
guided time, band changes and surfacings, for a few costs.

  /usr/bin/python3 bench/band_change_cost.py [--auvplan build/ci/bin/auvplan] [--costs 0,600,1800]

Each cost is one `auvplan plan` of examples/lofoten-roms.xml with
<guidance band_change_cost="S"/> added (the default Slocum rules otherwise).
"""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def band_changes(legs):
    return sum(1 for a, b in zip(legs, legs[1:]) if (a["climb_to"], a["dive_to"]) != (b["climb_to"], b["dive_to"]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--auvplan", default=os.path.join(ROOT, "build", "ci", "bin", "auvplan"))
    parser.add_argument("--costs", default="0,600,1800")
    args = parser.parse_args()
    with open(os.path.join(ROOT, "examples", "lofoten-roms.xml")) as f:
        xml = f.read().replace('path="data/', 'path="' + os.path.join(ROOT, "examples", "data") + "/")
    print("cost_s  plan_h  plan_band_changes  guided_export_h  export_band_changes  surfacings")
    with tempfile.TemporaryDirectory() as tmp:
        for cost in args.costs.split(","):
            path = os.path.join(tmp, "lofoten.xml")
            with open(path, "w") as f:
                f.write(xml.replace("</mission>", '<guidance band_change_cost="%s"/></mission>' % cost))
            out = subprocess.run([args.auvplan, "plan", path, "--quiet", "--json"], check=True, capture_output=True,
                                 text=True).stdout
            j = json.loads(out)
            g = j["guidance"]
            print("%6s  %6.2f  %17d  %15.2f  %19d  %10d" % (cost, j["travel_time"] / 3600.0, band_changes(j["legs"]),
                                                            g["travel_time"] / 3600.0, g["band_changes"],
                                                            g["surfacings"]))


if __name__ == "__main__":
    main()
