#!/usr/bin/python3
"""The robust route of a mission with <scenarios> beside each scenario's own optimum.

Runs auvplan itself:

  auvplan plan MISSION -o robust.xml --json           the robust route
  auvplan plan MISSION --scenario NAME -o own-N.xml   each scenario's own optimum (refined,
                                                      as the robust route is)
  auvplan evaluate MISSION ROUTE.xml --json           each route flown in every
                                                      scenario, its profiles committed

and writes into --out-dir

  regret.csv / regret.md    the regret table: each route's travel time in every
                            scenario, its worst and weighted mean, and its regret
                            (time minus the scenario's own optimum) per scenario
  robust_routes.png         the routes over the region (lon/lat for geodetic
                            missions), and their travel times per scenario
  robust.json, own-N.json, flown-*.json   the JSON summaries used

Exit status 0 when every route was planned and flown (a route that cannot be
flown in some scenario is a result: "cannot be flown" in the table).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET


def run(cmd: list[str], ok=(0,)) -> tuple[int, str]:
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in ok:
        sys.stderr.write(p.stderr)
        raise SystemExit(f"robust_regret: {' '.join(cmd)} exited {p.returncode}")
    return p.returncode, p.stdout


def route_points(result_xml: str) -> list[tuple[float, float]]:
    """Positions of a result XML's route: lon/lat when geodetic, else x/y."""
    root = ET.parse(result_xml).getroot()
    legs = root.find("route").findall("leg")
    if not legs:
        return []
    geo = root.find("geo") is not None
    fx, fy, tx, ty = ("from_lon", "from_lat", "to_lon", "to_lat") if geo else ("from_x", "from_y", "to_x", "to_y")
    pts = [(float(legs[0].get(fx)), float(legs[0].get(fy)))]
    pts += [(float(leg.get(tx)), float(leg.get(ty))) for leg in legs]
    return pts


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--auvplan", required=True, help="the auvplan program")
    ap.add_argument("--mission", required=True, help="a mission with <scenarios>")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--no-plot", action="store_true", help="write the tables only")
    ap.add_argument("--max-labels", type=int, default=0,
                    help="plan the robust route with at most N labels per node (an approximation; 0: exact)")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    out = lambda name: os.path.join(a.out_dir, name)  # noqa: E731

    code, text = run([a.auvplan, "plan", a.mission, "-q", "-o", out("robust.xml"), "--json",
                      "--max-labels", str(a.max_labels)], ok=(0, 3))
    robust = json.loads(text)
    open(out("robust.json"), "w").write(text)
    if code == 3:
        print(f"robust_regret: no robust route (scenario {robust.get('no_route_scenario') or 'all'})")
        return 3
    scenarios = [s["name"] for s in robust["scenarios"]]
    weights = [s["weight"] for s in robust["scenarios"]]
    geo = "start_utc" in robust

    routes = [("robust", out("robust.xml"))]
    own = {}
    for i, name in enumerate(scenarios):
        path = out(f"own-{i + 1}.xml")
        c, t = run([a.auvplan, "plan", a.mission, "-q", "--scenario", name, "-o", path, "--json"], ok=(0, 3))
        open(out(f"own-{i + 1}.json"), "w").write(t)
        if c == 0:
            own[name] = json.loads(t)["travel_time"]
            routes.append((f"optimum of {name}", path))

    rows = []
    for label, path in routes:
        _, t = run([a.auvplan, "evaluate", a.mission, path, "--json"], ok=(0, 3))
        j = json.loads(t)
        open(out(f"flown-{len(rows)}.json"), "w").write(t)
        times = [s["travel_time"] for s in j["scenarios"]]
        rows.append((label, path, times))

    scale, unit = (3600.0, "h") if geo else (1.0, "")
    fmt = lambda v: "cannot be flown" if v is None else f"{v / scale:.4f}"  # noqa: E731
    header = ["route"] + [f"{s} ({unit or 'T'})" for s in scenarios] + ["worst", "expected"] + \
             [f"regret {s}" for s in scenarios]
    table = []
    for label, _, times in rows:
        finite = [t for t in times if t is not None]
        worst = max(finite) if len(finite) == len(times) else None
        mean = sum(w * t for w, t in zip(weights, times)) if worst is not None else None
        regret = [None if t is None or s not in own else t - own[s] for s, t in zip(scenarios, times)]
        table.append([label] + [fmt(t) for t in times] + [fmt(worst), fmt(mean)] +
                     ["-" if r is None else f"{r / scale:.4f}" for r in regret])
    with open(out("regret.csv"), "w", newline="") as f:
        csv.writer(f).writerows([header] + table)
    with open(out("regret.md"), "w") as f:
        f.write("| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n")
        for r in table:
            f.write("| " + " | ".join(r) + " |\n")
    if robust["objective"].get("label_cap"):
        with open(out("regret.md"), "a") as f:
            f.write(f"\nThe robust route is approximate (at most {robust['objective']['label_cap']} labels per node): "
                    f"the optimum worst/expected arrival is at least {robust['objective']['lower_bound']}.\n")
    print(open(out("regret.md")).read(), end="")

    if a.no_plot:
        return 0
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [3, 2]})
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
               "#bcbd22", "#17becf"]
    for i, (label, path, _) in enumerate(rows):
        pts = route_points(path)
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        if i == 0:
            left.plot(xs, ys, "-", color="black", lw=3, label=label, zorder=3)
        else:
            left.plot(xs, ys, "--", color=colours[(i - 1) % len(colours)], lw=1.6, label=label, zorder=2)
    if rows:
        pts = route_points(rows[0][1])
        left.plot(*pts[0], "o", color="green", ms=8)
        left.plot(*pts[-1], "*", color="red", ms=12)
    left.set_xlabel("longitude (deg)" if geo else "x")
    left.set_ylabel("latitude (deg)" if geo else "y")
    left.set_title(f"robust route ({robust['objective']['kind']}) and each scenario's own optimum")
    left.legend(fontsize=8)
    if geo:
        lats = [p[1] for p in route_points(rows[0][1])]
        left.set_aspect(1.0 / max(0.1, math.cos(math.radians(sum(lats) / len(lats)))), adjustable="datalim")
    else:
        left.set_aspect("equal", adjustable="datalim")
    width = 0.8 / len(rows)
    for i, (label, _, times) in enumerate(rows):
        xs = [k + (i - (len(rows) - 1) / 2) * width for k in range(len(scenarios))]
        vals = [0 if t is None else t / scale for t in times]
        bars = right.bar(xs, vals, width, label=label, color="black" if i == 0 else colours[(i - 1) % len(colours)])
        for b, t in zip(bars, times):
            if t is None:  # at the foot of the axis, whatever its limits
                right.text(b.get_x() + b.get_width() / 2, 0.01, "x", ha="center", va="bottom", color="red",
                           transform=right.get_xaxis_transform())
    right.set_xticks(range(len(scenarios)))
    right.set_xticklabels(scenarios, rotation=20)
    right.set_ylabel(f"travel time ({unit or 'time units'})")
    right.set_title("each route flown in every scenario (x: cannot be flown)")
    finite = [t / scale for _, _, ts in rows for t in ts if t is not None]
    if finite:
        right.set_ylim(0.9 * min(finite), 1.05 * max(finite))
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out("robust_routes.png"), dpi=120)
    print(out("robust_routes.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
