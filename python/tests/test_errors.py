"""Bad input raises InputError (a ValueError) with the CLI's message; output failures OutputError."""
import pytest

import auvplan
from conftest import EXAMPLES, mission_variant, run_cli


def test_bad_mission_names_the_element(tmp_path):
    text = (EXAMPLES / "paper-meandering-jet.xml").read_text()
    bad = text.replace('spacing="0.4"', 'spacing="-1"')
    with pytest.raises(auvplan.InputError, match="<grid") as info:
        auvplan.Mission.from_xml(bad)
    assert isinstance(info.value, ValueError)
    path = tmp_path / "bad.xml"
    path.write_text(bad)
    cli = run_cli("plan", path, check=False)
    assert cli.returncode == 2
    with pytest.raises(auvplan.InputError) as from_file:
        auvplan.plan(path)
    assert f"auvplan: error: {from_file.value}" in cli.stderr


def test_bad_options_are_input_errors():
    mission = EXAMPLES / "paper-meandering-jet.xml"
    with pytest.raises(auvplan.InputError, match="executor"):
        auvplan.plan(mission, executor="gpu")
    with pytest.raises(auvplan.InputError, match="depart-window"):
        auvplan.plan(mission, depart_window="0:1")
    with pytest.raises(auvplan.InputError, match="netcdf"):
        auvplan.plan(mission, current=EXAMPLES / "data" / "Nordic_subset.nc")


def test_missing_forecast_is_an_input_error(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms")
    with pytest.raises(auvplan.InputError, match="no such file"):
        auvplan.plan(mission, current=tmp_path / "missing.nc")


def test_export_failures(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms", spacing=6000)
    result = auvplan.plan(mission, refine=False)
    with pytest.raises(auvplan.InputError, match="export"):
        result.export("nonsense:route")
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(auvplan.OutputError):
        result.export(f"csv:{blocker / 'route.csv'}")
    assert issubclass(auvplan.OutputError, auvplan.Error)
    assert issubclass(auvplan.WorkerError, auvplan.Error)
