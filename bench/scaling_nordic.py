#!/usr/bin/python3
"""Scaling of the planner with the grid: plan time and profile evaluations
against grid nodes on the Nordic ROMS forecast (region 12.8-15.0 E,
66.9-67.8 N, 3 sectors, 20 profiles, A*, graph search), spacing from 800 m
down, on the threads executor with 2 workers. Fits log(y) = a + b log(nodes)
by least squares (the exponent b) and draws both on log-log axes.

The sweep stops after the first spacing whose run took longer than
--max-seconds (the next one, about 4x the nodes, would take several times as
long), and says so.

Usage: bench/scaling_nordic.py [--binary build/ci/bin/auvplan] [--spacings 800,400,200,100,50]
                               [--max-seconds 120] [--out-dir out/bench]
Writes scaling_nordic.csv and scaling_nordic.png into --out-dir.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))
from compare_baseline import NORDIC  # noqa: E402  (the same mission as the comparison)


def fit(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((a - mx) ** 2 for a in lx)
    b = sum((a - mx) * (c - my) for a, c in zip(lx, ly)) / sxx
    return my - b * mx, b


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=str(ROOT / "build/ci/bin/auvplan"))
    ap.add_argument("--spacings", default="800,400,200,100,50")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--max-seconds", type=float, default=120.0)
    ap.add_argument("--out-dir", default=str(ROOT / "out/bench"))
    ap.add_argument("--from-csv", help="redraw the figure from an earlier scaling_nordic.csv instead of planning")
    args = ap.parse_args()
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    if args.from_csv:
        with open(args.from_csv) as f:
            rows = [{k: (float(v) if k not in ("grid_nodes", "nodes_expanded", "profile_evaluations",
                                                 "integration_steps") else int(v)) for k, v in r.items()}
                    for r in csv.DictReader(f)]
    with tempfile.TemporaryDirectory() as tmp:
        for spacing in [] if args.from_csv else [float(s) for s in args.spacings.split(",")]:
            mission = Path(tmp) / f"nordic-{spacing:g}.xml"
            mission.write_text(NORDIC.format(spacing=spacing, data=ROOT / "examples/data/Nordic_subset.nc"))
            cmd = [args.binary, "plan", str(mission), "--json", "-q", "--refine", "off",
                   "--executor", "threads", "--workers", str(args.workers)]
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode == 2 and rows:
                # Bad input: the mission reader's search-effort guard refuses the grid. Keep what was measured.
                print(f"stopped: {spacing:g} m refused as input: {p.stderr.strip()[-300:]}", flush=True)
                break
            if p.returncode != 0:
                sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
            j = json.loads(p.stdout)
            s = j["stats"]
            row = {"spacing_m": spacing, "grid_nodes": s["grid_nodes"], "nodes_expanded": s["nodes_expanded"],
                   "profile_evaluations": s["profile_evaluations"], "integration_steps": s["integration_steps"],
                   "search_seconds": round(s["search_seconds"], 3), "cpu_seconds": round(s.get("cpu_seconds", 0.0), 3),
                   "travel_time_s": j["travel_time"], "load_1min": round(os.getloadavg()[0], 2)}
            rows.append(row)
            print(row, flush=True)
            if s["search_seconds"] > args.max_seconds:
                print(f"stopped: {spacing:g} m took {s['search_seconds']:.1f} s > --max-seconds {args.max_seconds:g}",
                      flush=True)
                break
    with open(out / "scaling_nordic.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    if len(rows) < 2:
        return
    nodes = [r["grid_nodes"] for r in rows]
    _, b_time = fit(nodes, [r["search_seconds"] for r in rows])
    _, b_cpu = fit(nodes, [r["cpu_seconds"] for r in rows])
    _, b_eval = fit(nodes, [r["profile_evaluations"] for r in rows])
    _, b_exp = fit(nodes, [r["nodes_expanded"] for r in rows])
    print(f"fitted exponents (y ~ nodes^b): search time {b_time:.3f}, process CPU time {b_cpu:.3f}, "
          f"profile evaluations {b_eval:.3f}, "
          f"nodes expanded {b_exp:.3f}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].loglog(nodes, [r["search_seconds"] for r in rows], "o-", label=f"search time, wall (b = {b_time:.2f})")
    ax[0].loglog(nodes, [r["cpu_seconds"] for r in rows], "d-", label=f"process CPU time (b = {b_cpu:.2f})")
    ax[0].set_xlabel("grid nodes")
    ax[0].set_ylabel("seconds, threads executor x2")
    ax[0].legend()
    ax[1].loglog(nodes, [r["profile_evaluations"] for r in rows], "s-", label=f"profile evaluations (b = {b_eval:.2f})")
    ax[1].loglog(nodes, [r["nodes_expanded"] for r in rows], "^-", label=f"nodes expanded (b = {b_exp:.2f})")
    ax[1].set_xlabel("grid nodes")
    ax[1].legend()
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        for r in rows:
            a.annotate(f"{r['spacing_m']:g} m", (r["grid_nodes"], a.get_lines()[0].get_ydata()[rows.index(r)]),
                       fontsize=7)
    fig.suptitle("Nordic ROMS, 12.8-15.0 E, 66.9-67.8 N, 3 sectors, 20 profiles, A*")
    fig.tight_layout()
    fig.savefig(out / "scaling_nordic.png", dpi=120)


if __name__ == "__main__":
    main()
