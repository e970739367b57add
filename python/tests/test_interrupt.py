"""Ctrl-C during a plan raises KeyboardInterrupt promptly and leaves no output."""
import subprocess
import sys
import textwrap

from conftest import EXAMPLES, mission_variant

SCRIPT = textwrap.dedent("""
    import os, signal, sys, threading
    import auvplan
    out = sys.argv[2]
    calls = []
    def progress(info):
        calls.append(info)
        if len(calls) == 1:  # the search is running: Ctrl-C from another thread
            threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT)).start()
    try:
        result = auvplan.plan(sys.argv[1], progress=progress if sys.argv[3] == "progress" else None)
        result.export(out)
        print("finished")
    except KeyboardInterrupt:
        print("interrupted after", len(calls), "progress calls")
""")


def run(tmp_path, mode):
    out = tmp_path / f"route-{mode}.csv"
    script = SCRIPT
    mission = EXAMPLES / "paper-meandering-jet.xml"
    if mode == "signal-only":
        # No progress callable: the signal arrives while the plan runs (a finer
        # grid: seconds of planning however fast the machine).
        mission = mission_variant(tmp_path, "paper-meandering-jet", spacing=0.05)
        script = script.replace("try:", "threading.Timer(0.3, os.kill, args=(os.getpid(), signal.SIGINT)).start()\ntry:")
    proc = subprocess.run([sys.executable, "-c", script, str(mission), str(out), mode],
                          capture_output=True, text=True, timeout=600)
    return proc, out


def test_ctrl_c_with_progress(tmp_path):
    proc, out = run(tmp_path, "progress")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("interrupted after"), proc.stdout
    calls = int(proc.stdout.split()[2])
    assert calls < 20  # stopped at once, not at the end of the search (thousands of expansions)
    assert not out.exists()


def test_ctrl_c_without_progress(tmp_path):
    proc, out = run(tmp_path, "signal-only")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("interrupted"), proc.stdout
    assert not out.exists()
