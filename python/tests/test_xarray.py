"""current= an xarray.Dataset: the same detection and the same route as the file."""
import math

import numpy as np
import pytest
import xarray as xr

import auvplan
from conftest import DATA, mission_variant


def same_route(a, b):
    assert a.status == b.status == "ok"
    assert math.isclose(a.travel_time, b.travel_time, rel_tol=1e-6)
    assert len(a.legs) == len(b.legs)
    for la, lb in zip(a.legs, b.legs):
        assert la["profile"] == lb["profile"]
        assert np.allclose(la["to"], lb["to"], rtol=1e-6, atol=1e-3)


def test_roms_dataset_plans_as_the_file(tmp_path):
    mission = mission_variant(tmp_path, "lofoten-roms", spacing=4000)
    from_file = auvplan.plan(mission, refine=False)
    refined_file = auvplan.plan(mission)
    with xr.open_dataset(DATA / "Nordic_subset.nc") as ds:
        assert np.issubdtype(ds["ocean_time"].dtype, np.datetime64)  # xarray decoded the times
        from_dataset = auvplan.plan(mission, current=ds, refine=False)
        refined_dataset = auvplan.plan(mission, current=ds)
    same_route(from_dataset, from_file)
    # The refinement's accepted moves follow differences in the last bits of
    # the data (the waypoints drift apart by up to ~400 m along equally fast
    # routes): the refined times agree, not the waypoints.
    assert math.isclose(refined_dataset.travel_time, refined_file.travel_time, rel_tol=1e-6)


def test_cf_zlevels_dataset_plans_as_the_file(tmp_path):
    mission = mission_variant(tmp_path, "arctic-zlevels", spacing=20000)
    from_file = auvplan.plan(mission, refine=False)
    with xr.open_dataset(DATA / "Arctic20_1to5Feb_2016.nc") as ds:
        from_dataset = auvplan.plan(mission, current=ds, refine=False)
    same_route(from_dataset, from_file)


def test_dataset_description_matches_the_file():
    with xr.open_dataset(DATA / "Nordic_subset.nc") as ds:
        d = auvplan.describe(ds)
    f = auvplan.describe(DATA / "Nordic_subset.nc")
    for key in ("grid_type", "nx", "ny", "records", "time_begin_utc", "time_end_utc", "vertical", "levels"):
        assert d[key] == f[key], key
    assert d["files"][0].startswith("memory:")


def uniform_dataset(u=0.2, v=0.0):
    """A CF lon/lat forecast built from numpy arrays: a uniform current over 3 days."""
    lon = np.linspace(4.0, 6.0, 21)
    lat = np.linspace(60.0, 61.0, 11)
    depth = np.array([0.0, 50.0, 100.0, 200.0])
    time = np.array(["2020-05-01T00:00", "2020-05-02T00:00", "2020-05-03T00:00"], dtype="datetime64[ns]")
    shape = (len(time), len(depth), len(lat), len(lon))
    return xr.Dataset(
        {
            "uo": (("time", "depth", "lat", "lon"), np.full(shape, u, dtype=np.float32),
                   {"standard_name": "eastward_sea_water_velocity", "units": "m s-1"}),
            "vo": (("time", "depth", "lat", "lon"), np.full(shape, v, dtype=np.float32),
                   {"standard_name": "northward_sea_water_velocity", "units": "m s-1"}),
        },
        coords={
            "time": ("time", time, {"standard_name": "time"}),
            "depth": ("depth", depth, {"standard_name": "depth", "units": "m", "positive": "down"}),
            "lat": ("lat", lat, {"standard_name": "latitude", "units": "degrees_north"}),
            "lon": ("lon", lon, {"standard_name": "longitude", "units": "degrees_east"}),
        },
    )


MISSION = """<mission name="numpy-current">
  <region lon_min="4.2" lon_max="5.8" lat_min="60.2" lat_max="60.8"/>
  <start lon="4.4" lat="60.5" time="2020-05-01T06:00:00Z"/>
  <goal lon="5.4" lat="60.5"/>
  <grid sectors="2" spacing="5000"/>
  <vehicle speed="0.4"/>
  <current model="netcdf"><file path="{path}"/></current>
</mission>"""


def test_numpy_dataset_plans(tmp_path):
    ds = uniform_dataset(u=0.2)
    path = tmp_path / "uniform.nc"
    ds.to_netcdf(path)
    mission = auvplan.Mission.from_xml(MISSION.format(path=path))
    from_memory = auvplan.plan(mission, current=ds)
    from_file = auvplan.plan(mission)
    same_route(from_memory, from_file)
    # Eastward with the current: faster than still water (0.4 m/s), slower than 0.6 m/s.
    distance = sum(leg["length"] for leg in from_memory.legs)
    assert distance / 0.6 < from_memory.travel_time < distance / 0.4
    against = auvplan.plan(mission, current=uniform_dataset(u=-0.2))
    assert against.travel_time > from_memory.travel_time


def test_dataset_without_velocity_is_an_input_error(tmp_path):
    ds = uniform_dataset().drop_vars(["uo"])
    with pytest.raises(auvplan.InputError, match="memory:"):
        auvplan.describe(ds)
