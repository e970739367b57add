#!/usr/bin/python3
"""Serial against MPI (2 workers, expansion level) on the paper's mission at
spacing 0.1, side by side: the issue's MPI speed-up target.

Runs are interleaved (serial, MPI, serial, MPI, ...) so that a change in the
machine's load hits both alike; each row prints the load average (1 min)
before the run. Prints the medians of the search time (JSON summary's
search_seconds, wall), the speed-up of the medians, and with --profile the
medians of where the MPI ranks' time went (AUVPLAN_MPI_PROFILE=1, see
docs/parallel.md, "Where the time goes"). Extra arguments after `--` go to
the MPI run only (e.g. -- --lookahead 4).

With --baseline-binary B (an auvplan built from another commit) B's MPI run
is interleaved too, for a before/after at the same load.

Usage: bench/mpi_speedup.py [--repeats 5] [--ranks 3] [--spacing 0.1] [--profile] [--baseline-binary B]
       [-- EXTRA...]
"""
import argparse
import atexit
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


def load():
    return float(Path("/proc/loadavg").read_text().split()[0])


def run(cmd, env=None):
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=900)
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
    return json.loads(p.stdout), p.stderr


NUMBER = r"([0-9.]+)"


def parse_profile(text):
    """{'master_wait': s, 'master_cpu': s, 'worker_compute': [..], 'worker_idle': [..], ...} of one run."""
    out = {"worker_compute": [], "worker_idle": [], "worker_cpu": [], "worker_bundles": []}
    for line in text.splitlines():
        m = re.search(r"mpi-profile master: search ([0-9.]+) s, waiting ([0-9.]+) s in (\d+) waits, (\d+) sleeps, "
                      r"(\d+) bundles, (\d+) tickets, cpu ([0-9.]+) s \(([0-9.]+) s in searches\)", line)
        b = re.search(r"(\d+) backup bundles", line)
        if b:
            out["backups"] = int(b[1])
        if m:
            out.update(master_search=float(m[1]), master_wait=float(m[2]), master_waits=int(m[3]),
                       master_sleeps=int(m[4]), bundles=int(m[5]), master_cpu=float(m[8]))
        m = re.search(r"mpi-profile worker (\d+): computing ([0-9.]+) s of ([0-9.]+) s from first to last task, "
                      r"waiting for work ([0-9.]+) s \((\d+) waits over 20 us\), (\d+) bundles, (\d+) chunks, "
                      r"cpu [0-9.]+ s \(([0-9.]+) s from first to last task\)", line)
        if m:
            out["worker_compute"].append(float(m[2]))
            out["worker_idle"].append(float(m[3]) - float(m[2]))
            out["worker_bundles"].append(int(m[6]))
            out["worker_cpu"].append(float(m[8]))
    return out


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--ranks", type=int, default=3, help="MPI ranks: a master and ranks-1 workers")
    ap.add_argument("--spacing", type=float, default=0.1, help="grid spacing (the mission's units)")
    ap.add_argument("--profile", action="store_true", help="report where the MPI ranks' time went")
    ap.add_argument("--binary", default=str(ROOT / "build/ci/bin/auvplan"))
    ap.add_argument("--baseline-binary", help="another build's auvplan: its MPI run is interleaved too")
    args = ap.parse_args(argv)

    tmp = Path(tempfile.mkdtemp(prefix="auvplan-mpi-speedup-"))
    atexit.register(shutil.rmtree, tmp, True)
    mission = tmp / "paper.xml"
    paper = (ROOT / "examples/paper-meandering-jet.xml").read_text()
    mission.write_text(re.sub(r'spacing="[^"]*"', f'spacing="{args.spacing}"', paper))
    base = [args.binary, "plan", str(mission), "--json", "-q", "--refine", "off"]
    mpi = ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", str(args.ranks)]
    if args.profile:
        mpi += ["-x", "AUVPLAN_MPI_PROFILE"]
    env = dict(MPI_ENV, AUVPLAN_MPI_PROFILE="1") if args.profile else MPI_ENV
    mpi_cmd = mpi + base + ["--executor", "mpi", "--level", "expansion", *extra]

    base_cmd = None
    if args.baseline_binary:
        base_cmd = [args.baseline_binary if c == args.binary else c for c in mpi_cmd]
    serial_t, mpi_t, base_t, loads, profiles = [], [], [], [], []
    reference = None
    for i in range(args.repeats):
        l0 = load()
        s, _ = run(base)
        m, err = run(mpi_cmd, env)
        if base_cmd:
            b, _ = run(base_cmd, MPI_ENV)
            if b["arrival_time"] != s["arrival_time"]:
                sys.exit("the baseline's MPI route differs from the serial one")
            base_t.append(b["stats"]["search_seconds"])
        loads.append(l0)
        if reference is None:
            reference = s
        if m["arrival_time"] != s["arrival_time"] or m["legs"] != s["legs"]:
            sys.exit("the MPI route differs from the serial one")
        serial_t.append(s["stats"]["search_seconds"])
        mpi_t.append(m["stats"]["search_seconds"])
        line = (f"run {i + 1}: load {l0:5.2f}  serial {serial_t[-1]:.3f} s  MPI {mpi_t[-1]:.3f} s  "
                f"speed-up {serial_t[-1] / mpi_t[-1]:.2f}")
        if base_t:
            line += f"  baseline MPI {base_t[-1]:.3f} s ({serial_t[-1] / base_t[-1]:.2f})"
        if args.profile:
            p = parse_profile(err)
            profiles.append(p)
            line += (f"  | master wait {p['master_wait']:.3f} s cpu {p['master_cpu']:.3f} s sleeps "
                     f"{p['master_sleeps']} bundles {p['bundles']} backups {p.get('backups', 0)} | workers compute "
                     + " ".join(f"{c:.3f}" for c in p["worker_compute"]) + " idle "
                     + " ".join(f"{c:.3f}" for c in p["worker_idle"]) + " cpu "
                     + " ".join(f"{c:.3f}" for c in p["worker_cpu"]))
        print(line, flush=True)
    s_med, m_med = statistics.median(serial_t), statistics.median(mpi_t)
    st = reference["stats"]
    print(f"expanded {st['nodes_expanded']}, serial profile evaluations {st['profile_evaluations']}, "
          f"MPI extra args {' '.join(extra) or '(defaults)'}")
    print(f"median of {args.repeats}: serial {s_med:.3f} s  MPI {m_med:.3f} s  speed-up {s_med / m_med:.2f}  "
          f"(load average {min(loads):.2f}-{max(loads):.2f})")
    if base_t:
        b_med = statistics.median(base_t)
        print(f"baseline binary's MPI {b_med:.3f} s  speed-up {s_med / b_med:.2f}")
    if profiles:
        med = lambda key: statistics.median(p[key] for p in profiles)
        wmed = lambda key: statistics.median(sum(p[key]) / max(1, len(p[key])) for p in profiles)
        imb = statistics.median(max(p["worker_compute"]) - min(p["worker_compute"]) for p in profiles)
        print("(cpu: the master's during the searches, a worker's from its first task to its last)")
        print(f"profile medians: master waiting {med('master_wait'):.3f} s of {med('master_search'):.3f} s, "
              f"master cpu {med('master_cpu'):.3f} s, {med('master_sleeps'):.0f} sleeps, {med('bundles'):.0f} bundles; "
              f"per worker: computing {wmed('worker_compute'):.3f} s, idle between tasks {wmed('worker_idle'):.3f} s, "
              f"cpu {wmed('worker_cpu'):.3f} s; compute imbalance {imb:.3f} s")


if __name__ == "__main__":
    main()
