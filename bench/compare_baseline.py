#!/usr/bin/python3
"""Side-by-side speed of a baseline commit (default 451813c) and the current
tree, on the cases of issue 14:

  paper-serial   the paper's mission (spacing 0.4), serial graph search
  nordic-2t      Nordic ROMS, 12.8-15.0 E, 66.9-67.8 N, 100 m spacing (about a
                 million nodes), 3 sectors, 20 profiles, A*, threads executor, 2 workers
  mpi-2w         the paper's mission at spacing 0.1: MPI with 2 workers at the
                 expansion level against serial (speed-up of each build)

The baseline is built from `git archive` of the commit into a temporary folder
(release preset, only the auvplan program); the current tree in build/ci (the
ci preset: release with warnings as errors, the same code). The baseline has no refinement: the current build runs with
--refine off, so both compare the graph search. Times are the JSON summary's
search_seconds (wall, the median of --repeats runs), beside the process's CPU
seconds (steadier on a shared machine; for MPI the master's only); the
arrival times' relative difference is printed. Prints a table and writes out/bench/compare_baseline.csv.

Usage: bench/compare_baseline.py [--baseline 451813c] [--repeats 3] [--skip-nordic] [--skip-mpi]
       [--nordic-spacing 100] [--keep-baseline DIR]
"""
import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")

NORDIC = """<mission name="nordic-grid">
  <region lon_min="12.8" lon_max="15.0" lat_min="66.9" lat_max="67.8"/>
  <start lon="13.45" lat="66.95" time="2016-02-02T12:00:00Z"/>
  <goal lon="13.0" lat="67.2"/>
  <grid sectors="3" spacing="{spacing}"/>
  <vehicle speed="0.35" bottom_margin="10"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <current model="netcdf">
    <file path="{data}"/>
  </current>
  <search algorithm="astar"/>
</mission>
"""


def sh(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run(cmd, check=True, **kw)


def build(source: Path, build_dir: Path, preset: str):
    env = dict(os.environ, CMAKE_CXX_COMPILER_LAUNCHER=os.environ.get("CMAKE_CXX_COMPILER_LAUNCHER", "ccache"))
    sh(["nice", "cmake", "-S", str(source), "-B", str(build_dir), "--preset", preset], cwd=source, env=env)
    sh(["nice", "cmake", "--build", str(build_dir), "--target", "auvplan"], cwd=source, env=env)
    return build_dir / "bin/auvplan"


def plan_once(cmd, env=None):
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=3600)
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
    return json.loads(p.stdout)


def plan(cmd, repeats, env=None):
    """Median search seconds (wall), median process CPU seconds, first run's JSON."""
    runs = [plan_once(cmd, env) for _ in range(repeats)]
    times = [r["stats"]["search_seconds"] for r in runs]
    cpu = [r["stats"].get("cpu_seconds", float("nan")) for r in runs]
    return statistics.median(times), statistics.median(cpu), runs[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", default="451813c")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--nordic-spacing", type=float, default=100.0, help="m")
    ap.add_argument("--nordic-repeats", type=int, default=1)
    ap.add_argument("--skip-nordic", action="store_true")
    ap.add_argument("--skip-mpi", action="store_true")
    ap.add_argument("--keep-baseline", help="build the baseline here and keep it (reused when it exists)")
    ap.add_argument("--out-dir", default=str(ROOT / "out/bench"))
    args = ap.parse_args()

    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix="auvplan-baseline-"))
    base_root = Path(args.keep_baseline) if args.keep_baseline else tmp
    try:
        base_src = base_root / "src"
        if not (base_src / "CMakeLists.txt").exists():
            base_src.mkdir(parents=True, exist_ok=True)
            archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.baseline], check=True,
                                     capture_output=True).stdout
            subprocess.run(["tar", "-x", "-C", str(base_src)], input=archive, check=True)
            # The forecast files may be Git LFS pointers in an archive: use the checkout's.
            shutil.copytree(ROOT / "examples/data", base_src / "examples/data", dirs_exist_ok=True)
        old = build(base_src, base_root / "build", "release")
        new = build(ROOT, ROOT / "build/ci", "ci")

        missions = tmp / "missions"
        missions.mkdir()
        paper = (ROOT / "examples/paper-meandering-jet.xml").read_text()
        (missions / "paper.xml").write_text(paper)
        (missions / "paper-0.1.xml").write_text(re.sub(r'spacing="[^"]*"', 'spacing="0.1"', paper))
        (missions / "nordic.xml").write_text(
            NORDIC.format(spacing=args.nordic_spacing, data=ROOT / "examples/data/Nordic_subset.nc"))

        def cmd(binary, mission, *extra):
            c = [str(binary), "plan", str(missions / mission), "--json", "-q", *extra]
            return c + (["--refine", "off"] if binary == new else [])

        rows = []

        def compare(case, mission, extra, repeats, env=None, prefix=()):
            t_old, c_old, r_old = plan(list(prefix) + cmd(old, mission, *extra), repeats, env)
            t_new, c_new, r_new = plan(list(prefix) + cmd(new, mission, *extra), repeats, env)
            a_old, a_new = r_old["arrival_time"], r_new["arrival_time"]
            rel = abs(a_new - a_old) / max(abs(r_old["travel_time"]), 1e-300)
            row = {"case": case, "old_seconds": round(t_old, 4), "new_seconds": round(t_new, 4),
                   "ratio": round(t_old / t_new, 3), "old_cpu_seconds": round(c_old, 4),
                   "new_cpu_seconds": round(c_new, 4), "cpu_ratio": round(c_old / c_new, 3), "old_expanded": r_old["stats"]["nodes_expanded"],
                   "new_expanded": r_new["stats"]["nodes_expanded"],
                   "old_profile_evaluations": r_old["stats"]["profile_evaluations"],
                   "new_profile_evaluations": r_new["stats"]["profile_evaluations"],
                   "old_steps": r_old["stats"]["integration_steps"], "new_steps": r_new["stats"]["integration_steps"],
                   "grid_nodes": r_new["stats"].get("grid_nodes", ""), "travel_time_rel_diff": f"{rel:.2e}"}
            rows.append(row)
            print(f"{case:15s} search old {t_old:9.3f} s  new {t_new:9.3f} s  ratio {row['ratio']:6.2f}  "
                  f"(process CPU old {c_old:8.3f} s  new {c_new:8.3f} s  ratio {row['cpu_ratio']:6.2f})  "
                  f"expanded {row['old_expanded']} -> {row['new_expanded']}  "
                  f"travel time rel. diff {rel:.1e}", flush=True)
            return t_old, t_new

        compare("paper-serial", "paper.xml", [], args.repeats)
        if not args.skip_nordic:
            compare("nordic-2t", "nordic.xml", ["--executor", "threads", "--workers", "2"], args.nordic_repeats)
        if not args.skip_mpi:
            s_old, s_new = compare("paper0.1-serial", "paper-0.1.xml", [], args.repeats)
            mpirun = ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", "3"]
            m_old, m_new = compare("paper0.1-mpi2", "paper-0.1.xml", ["--executor", "mpi", "--level", "expansion"],
                                   args.repeats, MPI_ENV, mpirun)
            print(f"MPI 2 workers, expansion level, speed-up over serial: old {s_old / m_old:.3f}  "
                  f"new {s_new / m_new:.3f}", flush=True)
            rows.append({"case": "mpi2-speedup", "old_seconds": round(s_old / m_old, 3),
                         "new_seconds": round(s_new / m_new, 3), "ratio": ""})
        with open(out / "compare_baseline.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), extrasaction="ignore")
            w.writeheader()
            for r in rows:
                w.writerow(r)
        print("load:", os.getloadavg())
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
