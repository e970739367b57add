#!/usr/bin/python3
"""How the robust search scales with the number of scenarios K (docs/design.md, "Robust routes").

Builds, from a single-scenario mission (default: the paper mission,
examples/paper-meandering-jet.xml), missions of K = 2..10 variants of its
meandering jet (meander frequency omega, phase theta and mean amplitude B0 varied;
the first variant is the mission's own jet), and plans each serially with the
refinement off and on, beside the single-scenario mission itself (K = 1; a <scenarios>
element needs two or more). Prints per
run: wall and CPU seconds, the ratio of CPU time to the single-scenario
plan's (the target for K = 10 is < 10x), labels kept / expanded / labelled
nodes / mean and most per node, profile evaluations and integration steps
(counts that do not depend on the machine's load). A run longer than
--timeout is reported as such.

Usage: bench/robust_scaling.py --auvplan build/ci/bin/auvplan --out-dir out/bench-robust-scaling
       [--mission tests/data/paper-coarse.xml] [--ks 2,3,5,10] [--refine off,on] [--max-labels N]
       [--executor threads --workers 2]
Writes robust_scaling.json into --out-dir.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (omega, theta, amplitude): the first is the paper's own jet.
VARIANTS = [(0.4, math.pi / 2, 1.2), (0.3, math.pi / 2, 1.2), (0.35, math.pi / 2, 1.2), (0.45, math.pi / 2, 1.2),
            (0.5, math.pi / 2, 1.2), (0.4, math.pi / 4, 1.2), (0.4, 3 * math.pi / 4, 1.2), (0.4, math.pi / 2, 1.0),
            (0.4, math.pi / 2, 1.4), (0.35, math.pi / 3, 1.1)]


def k_jets(path: str, base_mission: str, k: int) -> None:
    """The base mission with its <current> replaced by <scenarios> of the first k variants."""
    base = open(base_mission).read()
    currents = "\n".join(f'    <current name="jet-{i + 1}" model="meandering_jet" omega="{o!r}" theta="{t!r}" B0="{a!r}"/>'
                         for i, (o, t, a) in enumerate(VARIANTS[:k]))
    start = base.index("<current")
    end = base.index("\n", start)
    text = base[:start] + '<scenarios objective="worst">\n' + currents + "\n  </scenarios>" + base[end:]
    open(path, "w").write(text)


def plan(auvplan: str, mission: str, extra: list[str], timeout: float) -> dict | None:
    cmd = [auvplan, "plan", mission, "-q", "--json"] + extra
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if p.returncode not in (0, 3):
        sys.stderr.write(p.stderr)
        raise SystemExit(f"robust_scaling: {' '.join(cmd)} exited {p.returncode}")
    j = json.loads(p.stdout)
    j["_wall"] = time.monotonic() - t0
    return j


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--auvplan", required=True)
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--mission", default=os.path.join(ROOT, "examples", "paper-meandering-jet.xml"))
    ap.add_argument("--ks", default="2,3,5,10", help="comma-separated scenario counts (2..10)")
    ap.add_argument("--refine", default="off,on", help="refinement settings to run: off, on or both")
    ap.add_argument("--max-labels", type=int, default=0, help="label cap (0: exact)")
    ap.add_argument("--executor", default="serial")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds allowed per run")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    ks = [int(k) for k in a.ks.split(",")]
    if any(k < 2 or k > len(VARIANTS) for k in ks):
        raise SystemExit(f"--ks: each in 2..{len(VARIANTS)} (K = 1 is the single-scenario line)")
    report: dict = {"mission": os.path.relpath(a.mission, ROOT), "load_average_start": os.getloadavg(), "runs": []}
    print(f"mission {report['mission']}; load average at start {report['load_average_start']}")
    exec_args = ["--executor", a.executor] + (["--workers", str(a.workers)] if a.executor != "serial" else [])
    for refine in a.refine.split(","):
        single = plan(a.auvplan, a.mission, ["--refine", refine], a.timeout)
        if single is None:
            raise SystemExit("robust_scaling: the single-scenario plan timed out")
        base_cpu = single["stats"]["cpu_seconds"]
        print(f"refine {refine}: single scenario {single['stats']['total_seconds']:.2f} s wall, {base_cpu:.2f} s CPU, "
              f"travel {single['travel_time']:.6f}, {single['stats']['profile_evaluations']} profile evaluations")
        print("   K  status     wall s    CPU s  ratio  objective   labels kept/expanded/nodes  mean  most"
              "   profile evals  integration steps")
        for k in ks:
            path = os.path.join(a.out_dir, f"jets-k{k}.xml")
            k_jets(path, a.mission, k)
            r = plan(a.auvplan, path, ["--refine", refine, "--max-labels", str(a.max_labels)] + exec_args, a.timeout)
            entry: dict = {"k": k, "refine": refine, "single_cpu_seconds": base_cpu,
                           "single_total_seconds": single["stats"]["total_seconds"],
                           "single_profile_evaluations": single["stats"]["profile_evaluations"]}
            report["runs"].append(entry)
            if r is None:
                entry["status"] = f"timeout {a.timeout} s"
                print(f"{k:4d}  did not finish in {a.timeout:.0f} s")
                continue
            s = r["stats"]
            nodes = max(1, s["nodes_labelled"])
            entry.update({"status": r["status"], "wall_seconds": r["_wall"], "cpu_seconds": s["cpu_seconds"],
                          "search_seconds": s["search_seconds"], "ratio": s["cpu_seconds"] / base_cpu,
                          "objective": r["objective"], "labels_created": s["labels_created"],
                          "labels_expanded": s["labels_expanded"], "nodes_labelled": s["nodes_labelled"],
                          "max_labels_per_node": s["max_labels_per_node"],
                          "profile_evaluations": s["profile_evaluations"],
                          "integration_steps": s["integration_steps"]})
            value = r["objective"]["value"]
            print(f"{k:4d}  {r['status']:8s} {r['_wall']:8.2f} {s['cpu_seconds']:8.2f} {entry['ratio']:6.1f}  "
                  f"{value if value is None else round(value, 6)!s:10s} {s['labels_created']:8d}/{s['labels_expanded']:d}"
                  f"/{s['nodes_labelled']:d}  {s['labels_created'] / nodes:5.1f} {s['max_labels_per_node']:5d}"
                  f"  {s['profile_evaluations']:14d} {s['integration_steps']:18d}")
    report["load_average_end"] = os.getloadavg()
    print(f"load average at end {report['load_average_end']}")
    out = os.path.join(a.out_dir, "robust_scaling.json")
    json.dump(report, open(out, "w"), indent=2)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
