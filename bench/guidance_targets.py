#!/usr/bin/python3
"""Targets of the guidance model (docs/guidance.md): ideal, guided and
straight-line guided times of the jet case and of the examples, and the time
of `evaluate --guidance slocum`.

  /usr/bin/python3 bench/guidance_targets.py [--auvplan build/ci/bin/auvplan] [--out DIR]

The jet case: background -0.15 m/s, a jet of +0.20 m/s at its core
(u = -0.15 + 0.35 sech^2(y / 1300 m)), vehicle 0.265 m/s, start and goal 30 km
apart along it and 3 km either side of its axis; written as a cartesian CF
NetCDF forecast (steady, 10 days) so that it runs like any forecast mission.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import netCDF4
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_jet(path):
    xs = np.arange(-4000.0, 34000.0 + 1, 250.0)
    ys = np.arange(-10000.0, 10000.0 + 1, 250.0)
    with netCDF4.Dataset(path, "w") as d:
        d.createDimension("time", 2)
        d.createDimension("depth", 2)
        d.createDimension("y", len(ys))
        d.createDimension("x", len(xs))
        for name, dim, attrs in (("x", "x", {"standard_name": "projection_x_coordinate", "units": "m", "axis": "X"}),
                                 ("y", "y", {"standard_name": "projection_y_coordinate", "units": "m", "axis": "Y"}),
                                 ("depth", "depth", {"standard_name": "depth", "units": "m", "positive": "down"}),
                                 ("time", "time", {"standard_name": "time", "units": "seconds since 2020-01-01 00:00:00"})):
            v = d.createVariable(name, "f8", (dim,))
            v.setncatts(attrs)
        d["x"][:] = xs
        d["y"][:] = ys
        d["depth"][:] = [0.0, 200.0]
        d["time"][:] = [0.0, 10 * 86400.0]
        u = d.createVariable("uo", "f8", ("time", "depth", "y", "x"))
        u.setncatts({"standard_name": "eastward_sea_water_velocity", "units": "m s-1"})
        v = d.createVariable("vo", "f8", ("time", "depth", "y", "x"))
        v.setncatts({"standard_name": "northward_sea_water_velocity", "units": "m s-1"})
        prof = -0.15 + 0.35 / np.cosh(ys / 1300.0) ** 2
        u[:] = np.broadcast_to(prof[None, None, :, None], (2, 2, len(ys), len(xs)))
        v[:] = 0.0


JET_MISSION = """<mission name="jet">
  <region xmin="-3000" xmax="33000" ymin="-9000" ymax="9000"/>
  <start x="0" y="-3000" time="2020-01-01T00:00:00Z"/>
  <goal x="30000" y="3000"/>
  <grid sectors="3" spacing="500"/>
  <vehicle speed="0.265"/>
  <current model="netcdf"><file path="{nc}"/></current>
  <guidance model="slocum"/>
</mission>
"""


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode not in (0, 3):
        sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr))
    return json.loads(p.stdout), wall


def hours(s):
    return "-" if s is None else "%.2f h" % (s / 3600.0)


def case(auvplan, name, mission, line_csv, out):
    plan, plan_wall = run([auvplan, "plan", mission, "--json", "--quiet"])
    g = plan["guidance"]
    line, line_wall = run([auvplan, "evaluate", mission, line_csv, "--guidance", "slocum", "--json"])
    straight, _ = run([auvplan, "evaluate", mission, "--straight", "--guidance", "slocum", "--json"])
    _, ideal_wall = run([auvplan, "evaluate", mission, line_csv, "--guidance", "ideal", "--json"])
    row = {
        "case": name,
        "ideal_plan": plan["travel_time"],
        "route_guided": g.get("route_travel_time"),
        "export_guided": g["travel_time"],
        "export_ideal": g["ideal_travel_time"],
        "export_waypoints": len(g["waypoints"]) - 1,
        "export_surfacings": g["surfacings"],
        "line_ideal": line["travel_time"],
        "line_guided": line["guidance"]["travel_time"],
        "straight_cut_guided": straight["guidance"]["travel_time"],
        "plan_wall_s": plan_wall,
        "evaluate_wall_s": line_wall,
        "evaluate_ideal_wall_s": ideal_wall,
        "flight_s": line["guidance"]["seconds"],
    }
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--auvplan", default=os.path.join(ROOT, "build/ci/bin/auvplan"))
    ap.add_argument("--out", default="/tmp/auvplan-guidance-bench")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    nc = os.path.join(a.out, "jet.nc")
    write_jet(nc)
    jet = os.path.join(a.out, "jet.xml")
    with open(jet, "w") as f:
        f.write(JET_MISSION.format(nc=nc))
    jet_line = os.path.join(a.out, "jet-line.csv")
    with open(jet_line, "w") as f:
        f.write("x,y\n0,-3000\n30000,3000\n")
    rows = [case(a.auvplan, "jet", jet, jet_line, a.out)]
    for name, lon0, lat0, lon1, lat1 in (("lofoten-roms", 13.45, 66.95, 13.0, 67.2),
                                         ("arctic-zlevels", 11.2, 68.4, 14.2, 69.0)):
        src = os.path.join(ROOT, "examples", name + ".xml")
        text = open(src).read().replace('path="data/', 'path="%s/examples/data/' % ROOT)
        text = text.replace("</mission>", '  <guidance model="slocum"/>\n</mission>')
        mission = os.path.join(a.out, name + ".xml")
        with open(mission, "w") as f:
            f.write(text)
        line = os.path.join(a.out, name + "-line.csv")
        with open(line, "w") as f:
            f.write("lon,lat\n%s,%s\n%s,%s\n" % (lon0, lat0, lon1, lat1))
        rows.append(case(a.auvplan, name, mission, line, a.out))
    print("| case | ideal plan | planned route, guided | export, guided | export, ideal | export waypoints / surfacings "
          "| straight line (2 waypoints), ideal / guided | evaluate --straight, guided | plan s "
          "| evaluate s: guided (flight) / ideal |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s | %s | %s | %s | %d / %d | %s / %s | %s | %.2f | %.3f (%.4f) / %.3f |" % (
            r["case"], hours(r["ideal_plan"]), hours(r["route_guided"]), hours(r["export_guided"]),
            hours(r["export_ideal"]), r["export_waypoints"], r["export_surfacings"], hours(r["line_ideal"]),
            hours(r["line_guided"]), hours(r["straight_cut_guided"]), r["plan_wall_s"], r["evaluate_wall_s"],
            r["flight_s"], r["evaluate_ideal_wall_s"]))
    for r in rows:
        print("%s: export guided / ideal plan = %.3f; export guided / straight line guided = %s" % (
            r["case"], r["export_guided"] / r["ideal_plan"],
            "%.3f" % (r["export_guided"] / r["line_guided"]) if r["line_guided"] else "line not reached"))
    json.dump(rows, open(os.path.join(a.out, "guidance_targets.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
