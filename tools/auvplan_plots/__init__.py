"""auvplan_plots: the figures of a planned auvplan route, one module per figure.

The figures take their data from the auvplan Python package (python/,
docs/python.md): routes from auvplan.plan / evaluate / read_result (their
to_dict() is the CLI's JSON document), current samples from auvplan.sample.
tools/plot_mission.py is the command line; docs/plots.md describes the figures.

  surface_current   fig5: the surface current at the strongest headwind and
                    tailwind times of the paper's mission (paper Fig. 5)
  snapshots         fig6 / geo_snapshots: the route map over the current at
                    times spread over the mission (paper Fig. 6; lon/lat missions:
                    speed and streamlines over the yo-yo band, land, coast, sea ice)
  dive_profiles     fig7 / geo_dive_profiles: the depth section, the yo-yo band
                    of each leg against the distance along the route, with head-
                    and tailwind (paper Fig. 7) or the sea floor and ground speed
  versus_straight   fig_versus_straight: the route against the straight line
                    start-goal, positions at regular times, the distance left
  guided            guided_track: the planned path, the waypoint list given to the
                    glider and the track a guidance model flies (docs/guidance.md)
  departures        departure_sweep: travel time against departure time of a
                    departure window (plan(depart_window=...))
  robust            robust_routes: the robust route of a mission with <scenarios>
                    beside each scenario's own optimum, times per scenario
                    (tools/robust_regret.py)

and the pieces they share: model (routes and samples), samples (which samples
the figures need), style, geomap (lon/lat axes), forecast (the forecast file's
sea floor, land mask and sea ice, read with ncdump). Each figure function
returns its matplotlib Figure and writes it when given a path.

From Python, with the package on sys.path (tools/) and the module's
(PYTHONPATH=build/release/python):

    import auvplan, auvplan_plots
    result = auvplan.plan("examples/lofoten-roms.xml")
    auvplan_plots.plot_all(result, "examples/lofoten-roms.xml", "out/lofoten")
"""
from __future__ import annotations

from .cli import wanted_samples, write_figures
from .departures import departure_sweep
from .forecast import read_mission_info
from .guided import guided_track
from .robust import robust_routes
from .model import Result, Sample, Wind, from_auvplan, read_result, result_from_dict, sample_from_dataset
from .samples import FIG5_FILE, STRAIGHT_FILE, sample_through_module

__all__ = ["plot_all", "from_auvplan", "read_result", "result_from_dict", "sample_from_dataset",
           "sample_through_module", "wanted_samples", "write_figures", "guided_track", "departure_sweep", "robust_routes",
           "Result", "Sample", "Wind"]


def plot_all(result, mission, out_dir: str, *, straight=None, snapshots: int = 6, snapshot_band: str = "leg",
             wind: Wind | None = None, dpi: int = 130) -> list[str]:
    """Every figure of an auvplan.Result planned for `mission` (a mission file path):
    the current sampled with auvplan.sample, `straight` an auvplan.Result of
    evaluate(mission, straight=True) (may have status no_route). Returns the PNGs."""
    route = from_auvplan(result)
    line = from_auvplan(straight, allow_infeasible=True) if straight is not None else None
    info = read_mission_info(str(mission))
    wind = wind or Wind(0.5, 2.0, 0.4)
    wanted = wanted_samples(route, info, line, wind, snapshots, snapshot_band)
    sampled = sample_through_module(str(mission), wanted)
    geodetic = route.geo is not None
    field = [sampled[name] for name, *_ in wanted[0 if geodetic else 1:] if name != STRAIGHT_FILE]
    return write_figures(route, out_dir, snapshots=field, surface=sampled.get(FIG5_FILE), straight=line,
                         straight_background=sampled.get(STRAIGHT_FILE), mission=info, wind=wind, count=snapshots,
                         snapshot_band=snapshot_band, dpi=dpi)
