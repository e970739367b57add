#!/usr/bin/python3
"""Reproduces the paper's Figures 8-11 on this machine: runtime, search time,
speedup and CPU time (the energy proxy) against the number of workers, for
S-TVE (serial), P-TVE at the profiles level (the paper's), P-TVE at the
expansion level, on threads and on MPI, plus MPI-NOOP (launch overhead alone).

There is no power meter here, so CPU seconds of all processes stand in for
energy; where the machine exposes Intel RAPL (/sys/class/powercap) the package
energy in joules is recorded too.

The hardware's own ceiling is measured too: W copies of the serial search
run at once, each alone on a core, take longer than one alone wherever cores
share caches, memory bandwidth or a physical core (W * serial / concurrent is
the best speedup any executor could reach; ceiling.csv, and the dotted line
of fig10).

Usage: bench/parallel_scaling.py [--max-workers N] [--repeats R] [--spacing S]
Writes out/bench/parallel.csv, ceiling.csv, idle.csv, lookahead.csv and the
fig8-11 PNGs in out/bench. The executors run with their default lookahead (4
expansions at the expansion level: batches on threads, a window on MPI; 1
otherwise); lookahead.csv sweeps it and, on MPI, both modes.
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
RAPL = Path("/sys/class/powercap/intel-rapl:0/energy_uj")


def rapl_uj():
    try:
        return int(RAPL.read_text())
    except OSError:
        return None


def run(cmd, env=None):
    """Runs cmd, returns (wall seconds, parsed JSON or None, joules or None)."""
    e0 = rapl_uj()
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
    wall = time.perf_counter() - t0
    e1 = rapl_uj()
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    data = json.loads(p.stdout) if p.stdout.strip().startswith("{") else None
    joules = (e1 - e0) / 1e6 if e0 is not None and e1 is not None and e1 >= e0 else None
    return wall, data, joules


def median_run(cmd, repeats, env=None):
    runs = [run(cmd, env) for _ in range(repeats)]
    walls = [r[0] for r in runs]
    mid = sorted(range(repeats), key=lambda i: walls[i])[repeats // 2]
    return runs[mid]


def concurrent_serial(cmd, copies, repeats):
    """Median over repeats of the mean search time of `copies` serial runs at once (s)."""
    means = []
    for _ in range(repeats):
        procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(copies)]
        times = []
        for proc in procs:
            text, _ = proc.communicate(timeout=900)
            if proc.returncode != 0:
                sys.exit(f"failed ({proc.returncode}): {' '.join(cmd)}")
            times.append(json.loads(text)["stats"]["search_seconds"])
        means.append(statistics.mean(times))
    return statistics.median(means)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=str(ROOT / os.environ.get("AUVPLAN_BUILD_DIR", "build/release") / "bin/auvplan"))
    ap.add_argument("--max-workers", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--spacing", type=float, default=0.1, help="grid spacing of the benchmark mission (paper: 0.4)")
    ap.add_argument("--out-dir", default=str(ROOT / "out/bench"))
    ap.add_argument("--no-mpi", action="store_true")
    args = ap.parse_args()

    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    mission_text = (ROOT / "examples/paper-meandering-jet.xml").read_text()
    mission_text = re.sub(r'spacing="[^"]*"', f'spacing="{args.spacing}"', mission_text)
    mission = out / f"paper-spacing-{args.spacing}.xml"
    mission.write_text(mission_text)
    plan = [args.binary, "plan", str(mission), "--json"]
    mpirun = ["mpirun", "--oversubscribe", "--bind-to", "none"]

    rows = []

    def record(variant, workers, wall, data, joules):
        stats = data["stats"] if data else {}
        rows.append({
            "variant": variant, "workers": workers, "cores": workers + (1 if variant.startswith("mpi") else 0),
            "total_seconds": round(wall, 4),
            "search_seconds": round(stats.get("search_seconds", 0.0), 4),
            "cpu_seconds": round(stats.get("cpu_seconds", 0.0), 4),
            "dispatch_rounds": stats.get("dispatch_rounds", 0),
            "arrival_time": repr(data["arrival_time"]) if data else "",
            "rapl_joules": "" if joules is None else round(joules, 3),
        })
        print(f"{variant:22s} W={workers:2d} total {wall:7.3f} s  search {rows[-1]['search_seconds']:7.3f} s  "
              f"cpu {rows[-1]['cpu_seconds']:7.3f} s", flush=True)

    record("serial", 1, *median_run(plan, args.repeats))
    for w in range(1, args.max_workers + 1):
        for level in ("profiles", "expansion"):
            record(f"threads-{level}", w,
                   *median_run(plan + ["--executor", "threads", "--workers", str(w), "--level", level], args.repeats))
    if not args.no_mpi:
        for w in range(1, args.max_workers + 1):
            np_ = str(w + 1)
            for level in ("profiles", "expansion"):
                record(f"mpi-{level}", w, *median_run(
                    mpirun + ["-np", np_] + plan + ["--executor", "mpi", "--level", level], args.repeats, MPI_ENV))
            record("mpi-noop", w, *median_run(mpirun + ["-np", np_, args.binary, "mpi-noop"], args.repeats, MPI_ENV))

    ceiling_rows = []
    alone = None
    for w in range(1, args.max_workers + 1):
        concurrent = concurrent_serial(plan, w, args.repeats)
        alone = alone or concurrent
        ceiling_rows.append({"workers": w, "serial_alone_seconds": round(alone, 4),
                             "concurrent_seconds": round(concurrent, 4),
                             "ceiling_speedup": round(w * alone / concurrent, 3)})
        print(f"ceiling W={w:2d}: {w} serial searches at once take {concurrent:7.3f} s each "
              f"-> best possible speedup {ceiling_rows[-1]['ceiling_speedup']:.3f}", flush=True)
    with open(out / "ceiling.csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(ceiling_rows[0].keys()))
        wr.writeheader()
        wr.writerows(ceiling_rows)

    arrivals = {r["arrival_time"] for r in rows if r["arrival_time"]}
    if len(arrivals) != 1:
        sys.exit(f"results differ between executors: {arrivals}")
    serial_search = rows[0]["search_seconds"]
    for r in rows:
        r["speedup"] = round(serial_search / r["search_seconds"], 3) if r["search_seconds"] > 0 else ""
    with open(out / "parallel.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    idle_rows = []
    if not args.no_mpi:
        w = min(2, args.max_workers)
        for idle in ("busy", "sleep:1", "sleep:10", "sleep:100"):
            wall, data, joules = median_run(
                mpirun + ["-np", str(w + 1)] + plan + ["--executor", "mpi", "--idle", idle], args.repeats, MPI_ENV)
            s = data["stats"]
            idle_rows.append({"idle": idle, "workers": w, "total_seconds": round(wall, 4),
                              "search_seconds": round(s["search_seconds"], 4), "cpu_seconds": round(s["cpu_seconds"], 4),
                              "rapl_joules": "" if joules is None else round(joules, 3)})
            print(f"idle {idle:10s} total {wall:7.3f} s search {s['search_seconds']:7.3f} s cpu {s['cpu_seconds']:7.3f} s")
        with open(out / "idle.csv", "w", newline="") as f:
            wr = csv.DictWriter(f, fieldnames=list(idle_rows[0].keys()))
            wr.writeheader()
            wr.writerows(idle_rows)
    # Lookahead (expansions per batch): fewer synchronisations against
    # speculative work that may be wasted. 1 is the paper's expansion batch.
    look_rows = []
    w = min(2, args.max_workers)
    for lookahead in (1, 2, 4, 8):
        runs = [("serial", plan), ("threads", plan + ["--executor", "threads", "--workers", str(w)])]
        if not args.no_mpi:
            for mode in ("window", "batch"):
                runs.append((f"mpi-{mode}", mpirun + ["-np", str(w + 1)] + plan +
                             ["--executor", "mpi", "--lookahead-mode", mode]))
        for name, cmd in runs:
            wall, data, _ = median_run(cmd + ["--lookahead", str(lookahead)], args.repeats,
                                       MPI_ENV if name.startswith("mpi") else None)
            s = data["stats"]
            look_rows.append({"executor": name, "workers": 1 if name == "serial" else w, "lookahead": lookahead,
                              "lookahead_mode": s["lookahead_mode"],
                              "search_seconds": round(s["search_seconds"], 4),
                              "speedup": round(serial_search / s["search_seconds"], 3),
                              "dispatch_rounds": s["dispatch_rounds"], "lookahead_hits": s["lookahead_hits"],
                              "edges_evaluated": s["edges_evaluated"], "arrival_time": repr(data["arrival_time"])})
            print(f"lookahead {lookahead} {name:8s} search {s['search_seconds']:7.3f} s  "
                  f"rounds {s['dispatch_rounds']:6d}  edges {s['edges_evaluated']}", flush=True)
    if len({r["arrival_time"] for r in look_rows} | arrivals) != 1:
        sys.exit("results differ between lookaheads")
    with open(out / "lookahead.csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(look_rows[0].keys()))
        wr.writeheader()
        wr.writerows(look_rows)
    plot(rows, ceiling_rows, out)
    print(f"wrote {out / 'parallel.csv'} and the figures in {out}")


def plot(rows, ceiling_rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    variants = []
    for r in rows:
        if r["variant"] not in variants:
            variants.append(r["variant"])
    figures = [("fig8-runtime.png", "total_seconds", "Total runtime (s)", "Runtime of planning and MPI-NOOP"),
               ("fig9-search.png", "search_seconds", "Search runtime (s)", "Runtime of the search alone"),
               ("fig10-speedup.png", "speedup", "Search speedup over S-TVE", "Speedup of the search"),
               ("fig11-cpu.png", "cpu_seconds", "CPU time, all processes (s)", "CPU time (energy proxy; no power meter)")]
    for name, key, ylabel, title in figures:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for v in variants:
            pts = [(r["workers"], r[key]) for r in rows if r["variant"] == v and r[key] not in ("", 0, 0.0)]
            if not pts or (key in ("search_seconds", "speedup", "cpu_seconds") and v == "mpi-noop"):
                continue
            xs, ys = zip(*pts)
            style = "--" if v == "serial" else "-"
            if v == "serial":
                xs, ys = [1, max(r["workers"] for r in rows)], [ys[0], ys[0]]
            ax.plot(xs, ys, style, marker="o", label="S-TVE (serial)" if v == "serial" else v)
        if key == "speedup":
            ax.plot([c["workers"] for c in ceiling_rows], [c["ceiling_speedup"] for c in ceiling_rows], ":k",
                    label="ceiling: W serial searches at once")
        ax.set_xlabel("workers (MPI: ranks - 1)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
