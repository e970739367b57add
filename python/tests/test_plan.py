"""plan() is the CLI's plan: the same JSON document, bit for bit (timings aside)."""
import json
import math

import pytest

import auvplan
from conftest import EXAMPLES, mission_variant, run_cli, without_timings


def cli_json(mission, *extra):
    out = run_cli("plan", mission, "--json", "-q", *extra)
    return json.loads(out.stdout)


def test_version_is_the_cli_version():
    assert run_cli("--version").stdout.strip() == f"auvplan {auvplan.__version__}"


def test_paper_mission_equals_cli_json():
    mission = EXAMPLES / "paper-meandering-jet.xml"
    result = auvplan.plan(mission)
    assert result.status == "ok"
    assert without_timings(result.to_dict()) == without_timings(cli_json(mission))
    # The dict is the JSON text's, and the attributes read it.
    doc = result.to_dict()
    assert result.travel_time == doc["travel_time"]
    assert result.legs == doc["legs"]
    assert math.isclose(result.arrival_time - result.depart_time, result.travel_time, rel_tol=1e-12)


def test_lofoten_roms_equals_cli_json(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms", spacing=4000)
    result = auvplan.plan(auvplan.Mission.from_xml(mission))
    assert result.status == "ok"
    assert without_timings(result.to_dict()) == without_timings(cli_json(mission))


def test_departure_window_and_threads_equal_cli(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms", spacing=6000)
    window = "2016-02-02T12:00:00Z:2016-02-02T18:00:00Z:6h"
    result = auvplan.plan(mission, depart_window=window, executor="threads", workers=2, level="missions",
                          refine=False)
    reference = cli_json(mission, "--depart-window", window, "--executor", "threads", "--workers", "2", "--level",
                         "missions", "--refine", "off")
    assert without_timings(result.to_dict()) == without_timings(reference)
    assert len(result.to_dict()["departure_sweep"]) == 2


def test_mission_from_text_round_trips():
    text = (EXAMPLES / "paper-meandering-jet.xml").read_text()
    mission = auvplan.Mission.from_xml(text)
    assert mission.to_xml() == text
    assert mission.name == auvplan.Mission.from_xml(EXAMPLES / "paper-meandering-jet.xml").name


def test_profiles_equal_cli():
    mission = EXAMPLES / "paper-meandering-jet.xml"
    assert auvplan.profiles(mission) == json.loads(run_cli("profiles", mission, "--json").stdout)
    assert len(auvplan.profiles(mission)) == 20


def test_describe_equals_cli():
    path = EXAMPLES / "data" / "Nordic_subset.nc"
    assert auvplan.describe(path) == json.loads(run_cli("field", path, "--json").stdout)


def test_sample_equals_cli(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms")
    ds = auvplan.sample(mission, ["2016-02-02T12:00:00Z", "6h"], nx=7, ny=5, band=(0, 50))
    reference = json.loads(run_cli("sample", mission, "--times", "2016-02-02T12:00:00Z,6h", "--nx", 7, "--ny", 5,
                                   "--band", "0:50").stdout)
    assert ds.u.shape == (2, 5, 7)
    assert list(ds.time.values) == reference["times"]
    for t in range(2):
        for k, value in enumerate(reference["u"][t]):
            got = float(ds.u.values[t].ravel()[k])
            assert (value is None and math.isnan(got)) or got == value
    assert list(ds.lon.values.ravel()) == reference["lon"]


def test_exports_equal_cli(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms", spacing=6000)
    result = auvplan.plan(mission, refine=False)
    result.export(f"kml:{tmp_path / 'py.kml'}", tmp_path / "py.csv", output=tmp_path / "py.xml")
    run_cli("plan", mission, "-q", "--refine", "off", "--export", f"kml:{tmp_path / 'cli.kml'}", "--export",
            tmp_path / "cli.csv")
    assert (tmp_path / "py.kml").read_text() == (tmp_path / "cli.kml").read_text()
    assert (tmp_path / "py.kml").read_text() == result.to_kml()
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "cli.csv").read_text()
    assert result.to_geojson()["type"] == "FeatureCollection"
    frame = result.to_dataframe()
    assert len(frame) == len(result.legs)
    assert list(frame["arrive"]) == [leg["arrive"] for leg in result.legs]
    assert "<auvplan_result" in (tmp_path / "py.xml").read_text()


def test_no_route_is_a_status(tmp_path):
    # A vehicle this slow cannot reach the goal before the forecast ends.
    text = mission_variant(tmp_path, "lofoten-roms", spacing=6000).read_text()
    text = text.replace('speed="0.35"', 'speed="0.05"')
    result = auvplan.plan(text)
    assert result.status == "no_route"
    assert result.reason != ""
    assert math.isinf(result.travel_time)
    with pytest.raises(auvplan.InputError, match="no route"):
        result.export(tmp_path / "x.csv")


def test_robust_mission_equals_cli_json(tmp_path):
    # <scenarios>: the robust route, on a coarser grid than the example's (which takes minutes).
    mission = mission_variant(tmp_path, "robust-meandering-jet", spacing=1.0)
    result = auvplan.plan(mission)
    doc = result.to_dict()
    assert "objective" in doc and len(doc["scenarios"]) == 3
    assert without_timings(doc) == without_timings(cli_json(mission))
