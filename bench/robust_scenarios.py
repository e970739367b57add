#!/usr/bin/python3
"""Benchmarks of robust planning over scenarios (docs/design.md, "Robust routes").

  1. K = 3 on the paper mission (examples/robust-meandering-jet.xml): the robust
     worst-case arrival against each scenario's own optimum flown in all three
     (its profiles committed), and the robust route's per-scenario times
     re-simulated by `auvplan evaluate` (must agree to 1e-6).
  2. K = 10 variants of the paper's jet (omega and theta varied) against the
     single-scenario paper mission, both serial: the time ratio (target < 10).
  3. The K = 10 mission on the threads executor with 2 workers against serial:
     the speed-up (target >= 1.7) and the same route.
  4. The Nordic forecast's three daily records as three steady scenarios
     (examples/robust-nordic-days.xml): the regret table (tools/robust_regret.py).

Usage: bench/robust_scenarios.py --auvplan build/release/bin/auvplan --out-dir out/bench-robust
Each run is timed once (the machine may be shared: see the printed load).
Writes robust_bench.json and the regret tables into --out-dir.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd: list[str], ok=(0,), timeout=None) -> tuple[int, str]:
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return -1, ""
    if p.returncode not in ok:
        sys.stderr.write(p.stderr)
        raise SystemExit(f"robust_scenarios: {' '.join(cmd)} exited {p.returncode}")
    return p.returncode, p.stdout


def ten_jets(path: str, base_mission: str) -> None:
    """The paper mission with ten jets: meander frequency and phase varied."""
    variants = [(0.4, math.pi / 2), (0.3, math.pi / 2), (0.35, math.pi / 2), (0.45, math.pi / 2), (0.5, math.pi / 2),
                (0.4, 0.0), (0.4, math.pi / 4), (0.4, 3 * math.pi / 4), (0.4, math.pi), (0.35, math.pi / 3)]
    base = open(base_mission).read()
    currents = "\n".join(f'    <current name="omega-{o:g}-theta-{t:.4f}" model="meandering_jet" omega="{o!r}" theta="{t!r}"/>'
                         for o, t in variants)
    start = base.index("<current")
    end = base.index("\n", start)
    text = base[:start] + '<scenarios objective="worst">\n' + currents + "\n  </scenarios>" + base[end:]
    text = text.replace('name="paper-meandering-jet', 'name="ten-jets')
    open(path, "w").write(text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--auvplan", required=True)
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--timeout", type=float, default=1800.0, help="seconds allowed per K = 10 run")
    ap.add_argument("--skip-k3", action="store_true", help="skip benchmark 1")
    ap.add_argument("--max-labels", type=int, default=8, help="label cap of the approximate K = 10 run on the paper grid")
    ap.add_argument("--nordic-max-labels", type=int, default=0,
                    help="label cap of the Nordic robust route (0: exact)")
    ap.add_argument("--k10-paper-exact", action="store_true", help="also run K = 10 exactly on the paper grid")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    out = lambda name: os.path.join(a.out_dir, name)  # noqa: E731
    report: dict = {"load_average": os.getloadavg()}
    print(f"load average at start: {report['load_average']}")

    # 1. K = 3 on the paper mission.
    k3 = os.path.join(ROOT, "examples", "robust-meandering-jet.xml")
    if a.skip_k3:
        k3 = None
    if k3 is not None:

        _, t = run([a.auvplan, "plan", k3, "-q", "--json", "-o", out("k3-robust.xml")])
        robust = json.loads(t)
        _, t = run([a.auvplan, "evaluate", k3, out("k3-robust.xml"), "--json"])
        again = json.loads(t)
        resim = max(abs(x["arrival_time"] - y["arrival_time"]) for x, y in zip(robust["scenarios"], again["scenarios"]))
        singles = []
        for i, s in enumerate(robust["scenarios"]):
            own_xml = out(f"k3-own-{i + 1}.xml")
            run([a.auvplan, "plan", k3, "-q", "--scenario", s["name"], "--refine", "off", "-o", own_xml])
            c, t = run([a.auvplan, "evaluate", k3, own_xml, "--json"], ok=(0, 3))
            j = json.loads(t)
            singles.append({"scenario": s["name"], "worst_arrival": j["objective"]["value"],
                            "arrivals": [x["arrival_time"] for x in j["scenarios"]]})
        finite = [s["worst_arrival"] for s in singles if s["worst_arrival"] is not None]
        best_single = min(finite) if finite else None
        report["k3"] = {"robust_worst_arrival": robust["objective"]["value"],
                        "robust_arrivals": [x["arrival_time"] for x in robust["scenarios"]],
                        "best_single_route_worst_arrival": best_single, "singles": singles,
                        "resimulation_max_difference": resim,
                        "labels_created": robust["stats"]["labels_created"],
                        "nodes_labelled": robust["stats"]["nodes_labelled"],
                        "max_labels_per_node": robust["stats"]["max_labels_per_node"],
                        "search_seconds": robust["stats"]["search_seconds"]}
        ok1 = best_single is None or robust["objective"]["value"] <= best_single
        print(f"[1] K=3 robust worst arrival {robust['objective']['value']:.6f}; best single-scenario route flown in all "
              f"three: {best_single}; {'met' if ok1 else 'MISSED'}. Re-simulation max |diff| {resim:.3g} "
              f"({'met' if resim <= 1e-6 else 'MISSED'}); labels {robust['stats']['labels_created']} on "
              f"{robust['stats']['nodes_labelled']} nodes (max {robust['stats']['max_labels_per_node']} at one node)")

    # 2. and 3. K = 10 serial against the single-scenario mission, then on 2
    # threads: on the paper's grid (spacing 0.4), and on the coarse one (0.8).
    # The exact search on the paper's grid is far beyond the target (see
    # benchmark 1 for K = 3); it runs there only with --k10-paper-exact.
    missions = [("coarse", os.path.join(ROOT, "tests", "data", "paper-coarse.xml"), 0),
                ("paper", os.path.join(ROOT, "examples", "paper-meandering-jet.xml"), a.max_labels)]
    if a.k10_paper_exact:
        missions.append(("paper", os.path.join(ROOT, "examples", "paper-meandering-jet.xml"), 0))
    for label, base, cap in missions:
        k10 = out(f"ten-jets-{label}.xml")
        ten_jets(k10, base)
        _, t = run([a.auvplan, "plan", base, "-q", "--json", "--refine", "off"])
        single = json.loads(t)
        label = f"{label}-exact" if cap == 0 else f"{label}-cap{cap}"
        c, t = run([a.auvplan, "plan", k10, "-q", "--json", "-o", out(f"k10-{label}.xml"), "--max-labels", str(cap)],
                   ok=(0, 3), timeout=a.timeout)
        entry: dict = {"single_total_seconds": single["stats"]["total_seconds"],
                       "single_profile_evaluations": single["stats"]["profile_evaluations"],
                       "single_integration_steps": single["stats"]["integration_steps"]}
        report[f"k10_{label}"] = entry
        if c == -1:
            entry["status"] = f"did not finish in {a.timeout} s"
            print(f"[2] K=10 ({label} grid) serial: did not finish in {a.timeout} s against single "
                  f"{single['stats']['total_seconds']:.2f} s: MISSED (target < 10x)")
            continue
        ten = json.loads(t)
        ratio = ten["stats"]["total_seconds"] / single["stats"]["total_seconds"]
        entry.update({"status": ten["status"], "robust_total_seconds": ten["stats"]["total_seconds"],
                      "robust_search_seconds": ten["stats"]["search_seconds"], "ratio": ratio,
                      "objective": ten["objective"], "labels_created": ten["stats"]["labels_created"],
                      "labels_expanded": ten["stats"]["labels_expanded"],
                      "nodes_labelled": ten["stats"]["nodes_labelled"],
                      "max_labels_per_node": ten["stats"]["max_labels_per_node"],
                      "profile_evaluations": ten["stats"]["profile_evaluations"],
                      "integration_steps": ten["stats"]["integration_steps"]})
        if cap:
            entry["lower_bound"] = ten["objective"].get("lower_bound")
            print(f"    approximate: objective {ten['objective']['value']}, optimum >= {ten['objective']['lower_bound']}")
        print(f"[2] K=10 ({label} grid) serial {ten['stats']['total_seconds']:.2f} s against single "
              f"{single['stats']['total_seconds']:.2f} s: {ratio:.1f}x ({'met' if ratio < 10 else 'MISSED'}, target "
              f"< 10x); status {ten['status']}, labels {ten['stats']['labels_created']} on "
              f"{ten['stats']['nodes_labelled']} nodes, {ten['stats']['labels_expanded']} expanded")
        c, t = run([a.auvplan, "plan", k10, "-q", "--json", "--executor", "threads", "--workers", "2",
                    "--max-labels", str(cap)], ok=(0, 3), timeout=a.timeout)
        if c == -1:
            continue
        threads = json.loads(t)
        speedup = ten["stats"]["search_seconds"] / threads["stats"]["search_seconds"]
        same = threads["objective"] == ten["objective"] and threads["legs"] == ten["legs"]
        entry["threads2"] = {"search_seconds": threads["stats"]["search_seconds"], "speedup": speedup,
                             "same_route": same, "load_average_after": os.getloadavg()}
        print(f"[3] K=10 ({label} grid) threads x2 {threads['stats']['search_seconds']:.2f} s against serial "
              f"{ten['stats']['search_seconds']:.2f} s: speed-up {speedup:.2f} "
              f"({'met' if speedup >= 1.7 else 'MISSED'}, target >= 1.7); same route: {same}; "
              f"load average now {os.getloadavg()}")

    # 4. The Nordic days.
    nordic_dir = out("nordic")
    _, t = run([sys.executable, os.path.join(ROOT, "tools", "robust_regret.py"), "--auvplan", a.auvplan,
                "--mission", os.path.join(ROOT, "examples", "robust-nordic-days.xml"), "--out-dir", nordic_dir,
                "--no-plot", "--max-labels", str(a.nordic_max_labels)])
    report["nordic_regret_table"] = open(os.path.join(nordic_dir, "regret.md")).read()
    print("[4] Nordic daily records as three steady scenarios (travel times in h):")
    print(report["nordic_regret_table"], end="")

    json.dump(report, open(out("robust_bench.json"), "w"), indent=2)
    print(out("robust_bench.json"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
