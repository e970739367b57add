#!/usr/bin/python3
"""Parallel speed-up of the robust search (docs/design.md, "Robust routes"; target >= 1.7 on 2 workers).

Builds the K-scenario mission of bench/robust_scaling.py (K variants of the
paper's meandering jet) and plans it serially and with the threads executor,
alternating serial and parallel runs --repeat times so that both meet the same
machine load. Every parallel run must give the serial route bit for bit (legs,
profiles, every scenario's arrival, the labels kept and expanded); the script
exits 1 if one does not. Prints per run: the 1-minute load average before it,
wall seconds (of the process), CPU seconds (all threads), profile evaluations
(speculation on the next labels flies some that serial does not); and the
speed-up: median serial wall over median parallel wall, per lookahead.

Usage: bench/robust_parallel.py --auvplan build/ci/bin/auvplan --out-dir out/bench-robust-parallel
       [--mission examples/paper-meandering-jet.xml] [--k 10] [--max-labels 4] [--refine off]
       [--workers 2] [--lookaheads 0,1] [--repeat 3]
(--lookaheads: the executor's --lookahead values; 0 is auto.) Writes robust_parallel.json into --out-dir.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from robust_scaling import ROOT, VARIANTS, k_jets  # noqa: E402


def plan(auvplan: str, mission: str, extra: list[str]) -> dict:
    cmd = [auvplan, "plan", mission, "-q", "--json"] + extra
    load = os.getloadavg()[0]
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    if p.returncode not in (0, 3):
        sys.stderr.write(p.stderr)
        raise SystemExit(f"robust_parallel: {' '.join(cmd)} exited {p.returncode}")
    j = json.loads(p.stdout)
    j["_wall"] = wall
    j["_load"] = load
    return j


def route_of(j: dict) -> dict:
    """What must be bit-identical: the route, its profiles and times, the labels."""
    s = j["stats"]
    return {"status": j["status"], "objective": j.get("objective"), "scenarios": j.get("scenarios"),
            "legs": [(leg["from"], leg["to"], leg["profile"], leg["depart"], leg["arrive"]) for leg in j["legs"]],
            "labels": (s.get("labels_created"), s.get("labels_expanded"), s.get("nodes_labelled"))}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--auvplan", required=True)
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--mission", default=os.path.join(ROOT, "examples", "paper-meandering-jet.xml"))
    ap.add_argument("--k", type=int, default=10, help=f"scenarios, 2..{len(VARIANTS)}")
    ap.add_argument("--max-labels", type=int, default=4, help="label cap (0: exact)")
    ap.add_argument("--refine", default="off")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--lookaheads", default="0,1", help="comma-separated --lookahead values (0: auto)")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    if not 2 <= a.k <= len(VARIANTS):
        raise SystemExit(f"--k: 2..{len(VARIANTS)}")
    os.makedirs(a.out_dir, exist_ok=True)
    path = os.path.join(a.out_dir, f"jets-k{a.k}.xml")
    k_jets(path, a.mission, a.k)
    common = ["--refine", a.refine, "--max-labels", str(a.max_labels)]
    configs = [("serial", ["--executor", "serial"])]
    for la in a.lookaheads.split(","):
        configs.append((f"threads-{a.workers}-lookahead-{la}",
                        ["--executor", "threads", "--workers", str(a.workers), "--lookahead", la]))
    report: dict = {"mission": os.path.relpath(a.mission, ROOT), "k": a.k, "max_labels": a.max_labels,
                    "refine": a.refine, "workers": a.workers, "runs": []}
    print(f"mission {report['mission']}, K = {a.k}, --max-labels {a.max_labels}, --refine {a.refine}")
    print("  run  config                          load  wall s   CPU s   profile evals  identical")
    reference = None
    same = True
    walls: dict[str, list[float]] = {name: [] for name, _ in configs}
    cpus: dict[str, list[float]] = {name: [] for name, _ in configs}
    for rep in range(a.repeat):
        for name, extra in configs:
            j = plan(a.auvplan, path, common + extra)
            r = route_of(j)
            if reference is None:
                reference = r
            identical = r == reference
            same = same and identical
            s = j["stats"]
            walls[name].append(j["_wall"])
            cpus[name].append(s["cpu_seconds"])
            report["runs"].append({"repeat": rep, "config": name, "load_1min": j["_load"], "wall_seconds": j["_wall"],
                                   "cpu_seconds": s["cpu_seconds"], "search_seconds": s["search_seconds"],
                                   "profile_evaluations": s["profile_evaluations"],
                                   "dispatch_rounds": s.get("dispatch_rounds"), "identical": identical})
            print(f"  {rep:3d}  {name:30s} {j['_load']:5.2f} {j['_wall']:7.2f} {s['cpu_seconds']:7.2f} "
                  f"{s['profile_evaluations']:15d}  {'yes' if identical else 'NO'}")
    base = statistics.median(walls["serial"])
    report["speedup"] = {}
    for name, _ in configs[1:]:
        speedup = base / statistics.median(walls[name])
        report["speedup"][name] = speedup
        print(f"{name}: median wall {statistics.median(walls[name]):.2f} s (serial {base:.2f} s), "
              f"median CPU {statistics.median(cpus[name]):.2f} s (serial {statistics.median(cpus['serial']):.2f} s), "
              f"speed-up {speedup:.2f}")
    report["identical"] = same
    out = os.path.join(a.out_dir, "robust_parallel.json")
    json.dump(report, open(out, "w"), indent=2)
    print(out)
    if not same:
        print("robust_parallel: a parallel run differs from the serial route", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
