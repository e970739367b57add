#!/usr/bin/python3
"""Plots a planned auvplan route: the paper's Figures 5-7, and real (lon/lat) missions.

The command line of the auvplan_plots package (tools/auvplan_plots/, one module
per figure; its docstring and docs/plots.md describe the figures). It reads the
result XML of `auvplan plan MISSION -o RESULT.xml` (and of `auvplan evaluate
MISSION --straight -o STRAIGHT.xml`, exit 0 or 3) through the auvplan Python
module (PYTHONPATH=build/release/python, docs/python.md), and samples the current
the figures need with it (auvplan.sample):

  /usr/bin/python3 tools/plot_mission.py --result RESULT.xml --mission MISSION.xml
      [--straight STRAIGHT.xml | --straight-unflyable REASON] --out-dir DIR

For a cartesian mission (the paper's meandering jet) it writes
fig5_surface_current.png, fig6_route_snapshots.png and fig7_dive_profiles.png;
for a geodetic mission route_snapshots.png and dive_profiles.png; with
--straight (or --straight-unflyable, when `evaluate --straight` refused the line,
exit 2) also route_vs_straight.png.

The samples may instead come from files written earlier by `auvplan sample`:
`--list-samples` prints them, one per line as `FILE TIMES TOP:BOTTOM` (geodetic
missions add `NX NY`), for

  auvplan sample MISSION --times TIMES --band TOP:BOTTOM [--nx NX --ny NY] -o FIELDS_DIR/FILE

(--nx 121 --ny 97 where no NX NY is given), then `--fields-dir FIELDS_DIR`; or
explicit files: --surface-json (band 0:0 at a headwind and a tailwind time),
--snapshots-json (any number, any bands) and --straight-json.

--mission gives the region, the vehicle and the forecast file, whose land mask,
bottom depth (h) and sea ice are read with `ncdump` (netcdf-bin). The paper's
wind-driven surface current is W(t) = W0 cos(d omega t) (paper eq. 5): pass the
mission's W0, d and omega when they differ from the paper's (0.5, 2, 0.4).

Needs matplotlib and numpy (Debian's /usr/bin/python3) and the auvplan module.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from auvplan_plots.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main(description=__doc__))
