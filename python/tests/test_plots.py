"""tools/auvplan_plots: each figure from a small coarse mission, its data through the module."""
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

import auvplan  # noqa: E402
from conftest import EXAMPLES, SOURCE, mission_variant, run_cli  # noqa: E402

sys.path.insert(0, str(SOURCE / "tools"))
import auvplan_plots  # noqa: E402
from auvplan_plots import model  # noqa: E402
from auvplan_plots.cli import wanted_samples  # noqa: E402
from auvplan_plots.departures import departure_sweep  # noqa: E402
from auvplan_plots.dive_profiles import fig7, geo_dive_profiles  # noqa: E402
from auvplan_plots.forecast import read_forecast, read_mission_info  # noqa: E402
from auvplan_plots.guided import guided_track  # noqa: E402
from auvplan_plots.robust import robust_routes  # noqa: E402
from auvplan_plots.samples import FIG5_FILE, STRAIGHT_FILE, sample_through_module  # noqa: E402
from auvplan_plots.snapshots import fig6, geo_snapshots  # noqa: E402
from auvplan_plots.surface_current import fig5  # noqa: E402
from auvplan_plots.versus_straight import fig_versus_straight  # noqa: E402


def visible_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible()]


def route_lines(fig, colour):
    """The lines of a colour on the figure's axes, as (x, y) lists."""
    out = []
    for ax in fig.axes:
        for line in ax.get_lines():
            if matplotlib.colors.same_color(line.get_color(), colour) and len(line.get_xdata()) > 1:
                out.append((list(line.get_xdata()), list(line.get_ydata())))
    return out


@pytest.fixture(scope="module")
def jet(tmp_path_factory):
    """The paper's mission on a coarse grid: route, straight line, samples."""
    tmp = tmp_path_factory.mktemp("jet")
    mission = mission_variant(tmp, "paper-meandering-jet", spacing=0.8)
    result = auvplan.plan(mission, refine=False)
    assert result.status == "ok"
    straight = auvplan.evaluate(mission, straight=True)
    route = model.from_auvplan(result)
    line = model.from_auvplan(straight, allow_infeasible=True)
    wind = model.Wind(0.5, 2.0, 0.4)
    wanted = wanted_samples(route, read_mission_info(str(mission)), line, wind, snapshots=2)
    return dict(mission=mission, result=result, route=route, line=line, wind=wind, wanted=wanted,
                samples=sample_through_module(str(mission), wanted))


def test_route_from_the_module_is_the_plan(jet):
    route, result = jet["route"], jet["result"]
    assert len(route.legs) == len(result.legs)
    assert route.travel_time == result.travel_time
    assert (route.legs[0].x0, route.legs[0].y0) == tuple(result.legs[0]["from"])
    assert [l.profile for l in route.legs] == [leg["profile"] for leg in result.legs]
    assert len(route.profiles) == 20  # Result.profiles: the mission's table


def test_read_result_equals_the_plan(jet, tmp_path):
    xml = tmp_path / "result.xml"
    jet["result"].export(output=xml)
    back = auvplan.read_result(xml)
    assert back.status == "ok"
    assert back.legs == jet["result"].legs
    assert back.profiles == jet["result"].profiles
    assert back.start_epoch is None  # an analytic mission


def test_samples_through_the_module_equal_the_cli(jet, tmp_path):
    name, times, band, *_ = jet["wanted"][0]
    assert name == FIG5_FILE
    out = tmp_path / name
    run_cli("sample", jet["mission"], "--times", ",".join(repr(t) for t in times), "--band", band, "--nx", "121",
            "--ny", "97", "-o", out)
    from_file = model.read_sample(str(out))
    mine = jet["samples"][name]
    assert mine.times == from_file.times and mine.band == from_file.band
    assert (mine.u[~(mine.u != mine.u)] == from_file.u[~(from_file.u != from_file.u)]).all()


def test_surface_current_figure(jet):
    fig = fig5(jet["route"], jet["samples"][FIG5_FILE], jet["wind"])
    axes = visible_axes(fig)
    assert len(axes) == 3  # two panels and the colour bar
    assert axes[0].get_title().startswith("Headwind") and axes[1].get_title().startswith("Tailwind")
    assert axes[0].collections, "the speed mesh and streamlines"
    plt.close(fig)


def test_route_snapshots_figure(jet):
    snaps = [jet["samples"][name] for name, *_ in jet["wanted"][1:] if name != STRAIGHT_FILE]
    fig = fig6(jet["route"], snaps, jet["wind"], 2, "leg")
    panels = [ax for ax in visible_axes(fig) if ax.get_title().startswith("t = ")]
    assert len(panels) == 2
    # The route travelled in red ends at the vehicle: the last panel's reaches the goal.
    done = route_lines(fig, auvplan_plots.style.ROUTE_DONE)
    assert done and done[-1][0][-1] == pytest.approx(jet["route"].goal[0])
    plt.close(fig)


def test_dive_profile_figure(jet):
    fig = fig7(jet["route"], jet["wind"], 15.0, None)
    ax_w, ax = fig.axes[:2]
    assert ax.get_ylabel() == "depth (m)"
    assert ax.get_xlim()[1] == pytest.approx(jet["route"].distance, rel=1e-9)
    assert ax.get_ylim()[0] > ax.get_ylim()[1]  # depth grows downwards
    plt.close(fig)


def test_versus_straight_figure(jet):
    fig = fig_versus_straight(jet["route"], jet["line"], jet["samples"][STRAIGHT_FILE], None, None)
    assert any("progress towards the goal" in ax.get_title() or "straight line" in ax.get_title()
               for ax in fig.axes)
    legend_texts = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert any(t.startswith("time-optimal route") for t in legend_texts)
    assert any(t.startswith("straight line") for t in legend_texts)
    plt.close(fig)


@pytest.fixture(scope="module")
def lofoten(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("lofoten")
    mission = mission_variant(tmp, "lofoten-roms", spacing=8000)
    result = auvplan.plan(mission, refine=False)
    assert result.status == "ok"
    return dict(mission=mission, result=result, route=model.from_auvplan(result),
                info=read_mission_info(str(mission)))


def test_geodetic_snapshots_and_profiles(lofoten):
    route, info = lofoten["route"], lofoten["info"]
    assert route.geo is not None and route.geo.start_epoch == lofoten["result"].start_epoch
    wanted = wanted_samples(route, info, None, model.Wind(0.5, 2.0, 0.4), snapshots=2)
    wanted = [(name, times, band, 40, 30) for name, times, band, *_ in wanted]  # a small lattice
    samples = list(sample_through_module(str(lofoten["mission"]), wanted).values())
    assert samples[0].lon is not None and samples[0].land is not None
    forecast = read_forecast(info.files[0], (route.geo.origin_lon, route.geo.origin_lat))
    fig = geo_snapshots(route, samples, forecast, info, 2, "leg")
    titles = [ax.get_title() for ax in visible_axes(fig)]
    assert sum("UTC" in t for t in titles) == 2
    plt.close(fig)
    fig = geo_dive_profiles(route, forecast, info)
    assert fig.axes[1].get_xlabel() == "distance along the route (km)"
    assert fig.axes[1].get_xlim()[1] == pytest.approx(route.distance / 1000, rel=1e-9)
    plt.close(fig)


def test_guided_track_figure(lofoten):
    flown = auvplan.evaluate(lofoten["mission"], [(leg["from_xy"][0], leg["from_xy"][1]) for leg in
                                                  lofoten["result"].legs] + [tuple(lofoten["result"].legs[-1]["to_xy"])],
                             guidance="slocum")
    fig = guided_track(flown)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any(t.startswith("guided track (slocum") for t in labels)
    assert any(t.startswith("waypoints given") for t in labels)
    plt.close(fig)


def test_departure_sweep_figure(lofoten):
    swept = auvplan.plan(lofoten["mission"], refine=False,
                         depart_window=("2016-02-02T12:00:00Z", "2016-02-02T18:00:00Z", "6h"))
    fig = departure_sweep(swept)
    ax = fig.axes[0]
    assert len(ax.get_lines()[0].get_xdata()) == 2
    assert ax.get_ylabel() == "travel time (h)"
    plt.close(fig)


def test_plot_mission_command_line(jet, tmp_path):
    """The entry point run-examples calls: result XMLs in, PNGs out, the samples either
    drawn through the module or read from `auvplan sample` files (--fields-dir)."""
    mission = jet["mission"]
    run_cli("plan", mission, "-q", "--refine", "off", "-o", tmp_path / "result.xml")
    run_cli("evaluate", mission, "--straight", "-o", tmp_path / "straight.xml")
    tool = [sys.executable, str(SOURCE / "tools" / "plot_mission.py"), "--result", str(tmp_path / "result.xml"),
            "--mission", str(mission), "--straight", str(tmp_path / "straight.xml"), "--snapshots", "2"]
    env = dict(os.environ)
    out = subprocess.run(tool + ["--out-dir", str(tmp_path / "module")], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    names = sorted(os.path.basename(p) for p in out.stdout.split())
    assert names == ["fig5_surface_current.png", "fig6_route_snapshots.png", "fig7_dive_profiles.png",
                     "route_vs_straight.png"]
    assert all((tmp_path / "module" / n).stat().st_size > 10000 for n in names)
    listed = subprocess.run(tool + ["--list-samples"], capture_output=True, text=True, env=env, check=True)
    fields = tmp_path / "fields"
    fields.mkdir()
    for line in listed.stdout.splitlines():
        name, times, band = line.split()[:3]
        run_cli("sample", mission, "--times", times, "--band", band, "--nx", "121", "--ny", "97", "-o", fields / name)
    out = subprocess.run(tool + ["--fields-dir", str(fields), "--out-dir", str(tmp_path / "files")],
                         capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert sorted(os.path.basename(p) for p in out.stdout.split()) == names


def test_plot_guided_command_line(lofoten, tmp_path):
    doc = tmp_path / "guided.json"
    out = run_cli("evaluate", lofoten["mission"], "--straight", "--guidance", "slocum", "--json")
    doc.write_text(out.stdout)
    png = tmp_path / "guided.png"
    proc = subprocess.run([sys.executable, str(SOURCE / "tools" / "plot_guided.py"), str(doc), str(png)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert png.stat().st_size > 10000
    assert json.loads(doc.read_text())["guidance"]["model"] == "slocum"


def test_plot_all(lofoten, tmp_path):
    pngs = auvplan_plots.plot_all(lofoten["result"], lofoten["mission"], str(tmp_path), snapshots=2)
    assert sorted(os.path.basename(p) for p in pngs) == ["dive_profiles.png", "route_snapshots.png"]


def test_robust_routes_figure(tmp_path):
    mission = mission_variant(tmp_path, "robust-meandering-jet", spacing=0.8)
    robust = auvplan.plan(mission, refine=False)
    assert robust.status == "ok"
    doc = robust.to_dict()
    times = [s["travel_time"] for s in doc["scenarios"]]
    straight = auvplan.evaluate(mission, straight=True).to_dict()
    rows = [("robust", robust, times), ("straight", straight, [s["travel_time"] for s in straight["scenarios"]])]
    fig = robust_routes(doc, rows)
    left, right = fig.axes
    assert len(right.patches) == 2 * len(times)  # one bar per route and scenario
    assert [t.get_text() for t in right.get_xticklabels()] == [s["name"] for s in doc["scenarios"]]
    assert left.get_lines()[0].get_xdata()[-1] == pytest.approx(doc["legs"][-1]["to"][0])
    plt.close(fig)
