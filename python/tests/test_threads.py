"""Plans release the GIL: two plans in two Python threads run at the same time."""
import threading

import auvplan
from conftest import EXAMPLES


def test_two_threads_plan_concurrently():
    text = (EXAMPLES / "paper-meandering-jet.xml").read_text().replace('spacing="0.4"', 'spacing="0.8"')
    mission = auvplan.Mission.from_xml(text)
    barrier = threading.Barrier(2)
    results = [None, None]

    def run(i):
        barrier.wait()
        results[i] = auvplan.plan(mission)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    # Each plan's C++ part ran between these instants of the monotonic clock,
    # without the GIL and without Python callbacks: holding the GIL, the two
    # intervals could not overlap.
    (a0, a1), (b0, b1) = (r._native.interval_ns for r in results)
    assert a0 < b1 and b0 < a1
    assert results[0].to_dict()["legs"] == results[1].to_dict()["legs"]
    assert results[0].to_dict()["legs"] == auvplan.plan(mission).to_dict()["legs"]


def test_progress_is_called_and_may_stop_the_plan():
    mission = EXAMPLES / "paper-meandering-jet.xml"
    seen = []

    class Stop(Exception):
        pass

    def progress(info):
        seen.append(info)
        if len(seen) == 3:
            raise Stop()

    try:
        auvplan.plan(mission, progress=progress)
        raise AssertionError("the plan was not stopped")
    except Stop:
        pass
    assert len(seen) == 3
    assert seen[0]["stage"] == "search" and seen[0]["expanded"] > 0
