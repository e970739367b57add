"""A plan over <scenarios> can be stopped partway: its robust search reports progress,
and a progress callable raising, or Ctrl-C, stops it with nothing written."""
import json
import subprocess
import sys
import textwrap

import pytest

import auvplan
from conftest import mission_variant, run_cli, without_timings


@pytest.fixture(scope="module")
def robust(tmp_path_factory):
    return mission_variant(tmp_path_factory.mktemp("robust"), "robust-meandering-jet", spacing=0.8)


def test_progress_exception_stops_the_robust_search(robust, tmp_path):
    calls = []
    full = auvplan.plan(robust, refine=False, progress=calls.append)
    assert full.status == "ok"
    # The scenarios' own optima first (the incumbent: each search reports at its
    # end), then the robust search: every 64 labels expanded, up to its last.
    labels = full.to_dict()["stats"]["labels_expanded"]
    n = labels // 64
    assert n >= 3
    assert [c["expanded"] for c in calls[-n:]] == [64 * (k + 1) for k in range(n)]
    assert all(c["stage"] == "search" for c in calls[-n:])
    assert len(calls) > n  # the incumbent's searches reported too

    stop_at = len(calls) - n + n // 2  # halfway through the robust search
    seen = []

    def stop(info):
        seen.append(info)
        if len(seen) == stop_at + 1:
            raise KeyboardInterrupt

    out = tmp_path / "route.csv"
    with pytest.raises(KeyboardInterrupt):
        auvplan.plan(robust, refine=False, progress=stop).export(out)
    assert seen == calls[:stop_at + 1]  # stopped at once, where it was raised
    assert not out.exists()


def test_progress_error_is_raised(robust):
    class Stop(Exception):
        pass

    def fail(info):
        raise Stop(info["stage"])

    with pytest.raises(Stop):
        auvplan.plan(robust, refine=False, progress=fail)


SCRIPT = textwrap.dedent("""
    import os, signal, sys, threading
    import auvplan
    threading.Timer(0.3, os.kill, args=(os.getpid(), signal.SIGINT)).start()
    try:
        auvplan.plan(sys.argv[1]).export(sys.argv[2])
        print("finished")
    except KeyboardInterrupt:
        print("interrupted")
""")


def test_ctrl_c_stops_a_scenario_plan(tmp_path):
    # The shipped spacing (0.4): seconds of robust planning, however fast the machine.
    mission = mission_variant(tmp_path, "robust-meandering-jet", spacing=0.25)
    out = tmp_path / "route.csv"
    proc = subprocess.run([sys.executable, "-c", SCRIPT, str(mission), str(out)], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "interrupted", proc.stdout
    assert not out.exists()


def test_scenario_plan_replans_from_a_point_as_the_cli(robust):
    # from_ and at on a mission with <scenarios>: the CLI's --from/--at document.
    args = dict(from_="1.5,0.5", at="0.5")
    doc = auvplan.plan(robust, refine=False, **args).to_dict()
    cli = run_cli("plan", robust, "--refine", "off", "--from", "1.5,0.5", "--at", "0.5", "--json", "-q")
    assert without_timings(doc) == without_timings(json.loads(cli.stdout))
    assert doc["legs"][0]["from"] == [1.5, 0.5]
    assert doc["depart_time"] == 0.5
