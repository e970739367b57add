"""plan() of a mission with <guidance> chooses the flyable list as `auvplan plan` does:
the same `guidance` block, and the exports write the same list."""
import json

import auvplan
from conftest import mission_variant, run_cli, without_timings


def guided_mission(tmp_path):
    path = mission_variant(tmp_path, "lofoten-roms", spacing=8000)
    text = path.read_text().replace("</mission>", '  <guidance model="slocum"/>\n</mission>')
    path.write_text(text)
    return path


def test_guided_plan_equals_cli(tmp_path):
    mission = guided_mission(tmp_path)
    cli_goto = tmp_path / "cli-goto"
    cli_kml = tmp_path / "cli.kml"
    out = run_cli("plan", mission, "--json", "-q", "--refine", "off", "--export", f"goto:{cli_goto}/",
                  "--export", f"kml:{cli_kml}")
    reference = json.loads(out.stdout)
    assert "guidance" in reference

    result = auvplan.plan(mission, refine=False)
    doc = result.to_dict()
    for d in (doc, reference):
        d["guidance"].pop("seconds")  # the time spent choosing the list: this run's
    assert doc["guidance"] == reference["guidance"]
    assert without_timings(doc) == without_timings(reference)
    for key in ("ideal_travel_time", "best_travel_time", "lists_tried", "route_travel_time", "route_surfacings"):
        assert key in doc["guidance"]

    py_goto = tmp_path / "py-goto"
    py_kml = tmp_path / "py.kml"
    result.export(f"goto:{py_goto}/", f"kml:{py_kml}")
    cli_files = sorted(p.name for p in cli_goto.iterdir())
    assert cli_files and cli_files == sorted(p.name for p in py_goto.iterdir())
    for name in cli_files:
        assert (py_goto / name).read_bytes() == (cli_goto / name).read_bytes()
    assert py_kml.read_bytes() == cli_kml.read_bytes()
    assert result.to_kml() == cli_kml.read_text()
