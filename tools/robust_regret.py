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
import os
import subprocess
import sys


def run(cmd: list[str], ok=(0,)) -> tuple[int, str]:
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in ok:
        sys.stderr.write(p.stderr)
        raise SystemExit(f"robust_regret: {' '.join(cmd)} exited {p.returncode}")
    return p.returncode, p.stdout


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
        rows.append((label, j, times))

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
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from auvplan_plots.robust import robust_routes  # the figure (tools/auvplan_plots/robust.py)

    robust_routes(robust, rows, out("robust_routes.png"))
    print(out("robust_routes.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
