#!/usr/bin/env python3
"""Measures the route refinement against its targets (docs/design.md, "Refinement").

For each case it plans with --refine off and --refine on (serial, one run each:
the machine's load shows in the seconds, so compare the two of one case) and
flies the straight line (evaluate --straight), and prints one row:
  case, graph time, refined time, straight-line time, closed-form or reference
  optimum and the refined gap to it, refine edge evaluations, plan seconds
  (process wall time) off and on and their ratio, and the same for the
  process's CPU time (user + system: less disturbed by other jobs on a
  shared machine than the wall time).
Cases: the paper's mission (reference 7.85945, the continuous optimum of a
level-set solution), Zermelo's linear shear on the 4-sector grid of spacing
0.03125 and 4x coarser (closed form), a strong jet crossed south to north,
and the two real-data examples.

Usage: bench/refine_targets.py [path/to/auvplan]  (default build/ci/bin/auvplan)
Writes out/bench/refine.csv as well.
"""
import csv
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/ci/bin/auvplan")


def zermelo_time(L, s, V):
    """Optimal time from (0,0) to (L,0) in u = s*y (tests/test_zermelo.cpp derives it)."""
    def rng(a):
        sec = 1.0 / math.cos(a)
        return (V / s) * (sec * math.tan(a) + math.log(sec + math.tan(a)))
    lo, hi = 0.0, math.pi / 2 - 1e-12
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if rng(mid) < L:
            lo = mid
        else:
            hi = mid
    return 2.0 * math.tan(0.5 * (lo + hi)) / s


def zermelo_xml(spacing):
    return f"""<mission name="zermelo-{spacing}">
  <region xmin="0" xmax="4" ymin="-1" ymax="2"/>
  <start x="0" y="0" time="0"/>
  <goal x="4" y="0"/>
  <grid sectors="4" spacing="{spacing}"/>
  <vehicle speed="1"/>
  <current model="linear_shear" shear="1"/>
  <search algorithm="astar"/>
</mission>
"""


# Across the paper's jet, south to north, with a jet twice as strong (B0 larger
# widens the meander): the straight line is a strong contender.
STRONG_JET = """<mission name="strong-jet-crossing">
  <region xmin="0" xmax="6" ymin="-4" ymax="4"/>
  <start x="3" y="-3.5" time="0"/>
  <goal x="3" y="3.5"/>
  <grid sectors="3" spacing="0.5"/>
  <vehicle speed="0.5"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <current model="meandering_jet" B0="2.0"/>
  <search algorithm="astar"/>
</mission>
"""


def cpu_of_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(args, allow_bad_input=False, cpu=None):
    t0 = time.monotonic()
    c0 = cpu_of_children()
    p = subprocess.run([CLI] + args, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if cpu is not None:
        cpu.append(cpu_of_children() - c0)
    if allow_bad_input and p.returncode == 2:  # a straight line over land
        return {"travel_time": None}, wall
    if p.returncode not in (0, 3):
        sys.exit(f"{' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return json.loads(p.stdout), wall


def main():
    tmp = tempfile.mkdtemp(prefix="auvplan_refine_bench_")
    cases = [("paper", os.path.join(ROOT, "examples/paper-meandering-jet.xml"), 7.85945)]
    for spacing in (0.03125, 0.125):
        path = os.path.join(tmp, f"zermelo-{spacing}.xml")
        with open(path, "w") as f:
            f.write(zermelo_xml(spacing))
        cases.append((f"zermelo_{spacing}", path, zermelo_time(4.0, 1.0, 1.0)))
    path = os.path.join(tmp, "strong-jet.xml")
    with open(path, "w") as f:
        f.write(STRONG_JET)
    cases.append(("strong_jet", path, None))
    cases.append(("lofoten", os.path.join(ROOT, "examples/lofoten-roms.xml"), None))
    cases.append(("arctic", os.path.join(ROOT, "examples/arctic-zlevels.xml"), None))

    rows = []
    header = ["case", "graph", "refined", "straight", "optimum", "refined_gap_pct", "graph_gap_pct",
              "refine_evaluations", "plan_s_off", "plan_s_on", "ratio", "cpu_s_off", "cpu_s_on", "cpu_ratio"]
    print(",".join(header))
    for name, mission, optimum in cases:
        cpu = []
        off, wall_off = run(["plan", mission, "--json", "-q", "--refine", "off"], cpu=cpu)
        on, wall_on = run(["plan", mission, "--json", "-q", "--refine", "on"], cpu=cpu)
        line, _ = run(["evaluate", mission, "--straight", "--json"], allow_bad_input=True)
        graph = off["travel_time"]
        refined = on["travel_time"]
        straight = line["travel_time"]
        assert on["graph_travel_time"] == graph, name
        row = {
            "case": name,
            "graph": graph,
            "refined": refined,
            "straight": straight,
            "optimum": optimum if optimum is not None else "",
            "refined_gap_pct": f"{100 * (refined / optimum - 1):.4f}" if optimum else "",
            "graph_gap_pct": f"{100 * (graph / optimum - 1):.4f}" if optimum else "",
            "refine_evaluations": on["stats"]["refine_evaluations"],
            "plan_s_off": f"{wall_off:.3f}",
            "plan_s_on": f"{wall_on:.3f}",
            "ratio": f"{wall_on / wall_off:.2f}",
            "cpu_s_off": f"{cpu[0]:.3f}",
            "cpu_s_on": f"{cpu[1]:.3f}",
            "cpu_ratio": f"{cpu[1] / cpu[0]:.2f}",
        }
        rows.append(row)
        print(",".join(str(row[h]) for h in header), flush=True)
    out_dir = os.path.join(ROOT, "out/bench")
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "refine.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
