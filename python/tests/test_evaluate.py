"""evaluate() is the CLI's evaluate: the same JSON document (timings aside)."""
import json

import pytest

import auvplan
from conftest import EXAMPLES, mission_variant, run_cli, without_timings


def cli_json(*args):
    return json.loads(run_cli("evaluate", *args, "--json").stdout)


def test_route_files_and_waypoints_equal_cli(tmp_path):
    mission = EXAMPLES / "paper-meandering-jet.xml"
    planned = auvplan.plan(mission)
    planned.export(tmp_path / "route.csv", output=tmp_path / "route.xml")
    for route in (tmp_path / "route.xml", tmp_path / "route.csv"):
        flown = auvplan.evaluate(mission, route)
        assert flown.status == "ok"
        assert without_timings(flown.to_dict()) == without_timings(cli_json(mission, route))
    # The result XML is flown on its own profiles and frame coordinates: the plan, bit for bit.
    assert auvplan.evaluate(mission, tmp_path / "route.xml").travel_time == planned.travel_time
    # Waypoints given in the frame fly as the same route's file.
    points = [tuple(planned.legs[0]["from"])] + [tuple(leg["to"]) for leg in planned.legs]
    by_points = auvplan.evaluate(mission, points)
    assert by_points.status == "ok"
    assert by_points.travel_time == pytest.approx(planned.travel_time, rel=1e-6)


def test_straight_line_profile_and_guidance_equal_cli(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms", spacing=6000)
    line = auvplan.evaluate(mission, straight=True)
    assert without_timings(line.to_dict()) == without_timings(cli_json(mission, "--straight"))
    band = auvplan.evaluate(mission, straight=True, profile=(0, 50), at="6h")
    assert without_timings(band.to_dict()) == without_timings(
        cli_json(mission, "--straight", "--profile", "0:50", "--at", "6h"))
    assert all(leg["dive_to"] <= 50 for leg in band.legs)
    guided = auvplan.evaluate(mission, straight=True, guidance="slocum")
    doc = guided.to_dict()
    cli = cli_json(mission, "--straight", "--guidance", "slocum")
    for d in (doc, cli):
        d["guidance"].pop("seconds")  # the simulation's wall time
    assert without_timings(doc) == without_timings(cli)
    assert doc["guidance"]["model"] == "slocum"
    assert len(doc["surfacings"]) > 0 and len(doc["track"]) > 0


def test_bad_evaluations_are_input_errors(tmp_path):
    mission = EXAMPLES / "paper-meandering-jet.xml"
    with pytest.raises(auvplan.InputError, match="either a route or straight"):
        auvplan.evaluate(mission)
    with pytest.raises(auvplan.InputError, match="either a route or straight"):
        auvplan.evaluate(mission, [(0, 0), (1, 1)], straight=True)
    with pytest.raises(auvplan.InputError, match="outside"):
        auvplan.evaluate(mission, [(0.5, 0.5), (500.0, 0.5)])
    with pytest.raises(auvplan.InputError, match="unknown guidance model"):
        auvplan.evaluate(mission, straight=True, guidance="seaglider")
    with pytest.raises(auvplan.InputError, match="none.csv"):
        auvplan.evaluate(mission, tmp_path / "none.csv")
