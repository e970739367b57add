"""The command line of tools/plot_mission.py (the package's docstring describes it)."""
from __future__ import annotations

import argparse
import os
import sys

import matplotlib.pyplot as plt

from .dive_profiles import fig7, geo_dive_profiles
from .forecast import MissionInfo, read_forecast, read_mission_info
from .model import Result, Sample, Wind, band_arg, main_band, read_result, read_sample, straight_background_time
from .model import times_arg, unflyable_straight
from .samples import FIG5_FILE, STRAIGHT_FILE, geo_list_samples, lattice_for, list_samples, sample_through_module
from .snapshots import fig6, geo_snapshots
from .surface_current import fig5
from .versus_straight import fig_versus_straight


def wanted_samples(result: Result, mission: MissionInfo | None, straight: Result | None, wind: Wind,
                   snapshots: int = 6, snapshot_band: str = "leg") -> list:
    """The samples the figures need: (FILE, TIMES, "TOP:BOTTOM"[, NX, NY]) per entry,
    the surface ones first (cartesian: Fig. 5's, then the snapshots'; the straight
    line's background last)."""
    if result.geo is not None:
        return geo_list_samples(result, snapshots, snapshot_band, straight, lattice_for(mission))
    wanted = list_samples(result, wind, snapshots, snapshot_band)
    if straight is not None:
        wanted.append((STRAIGHT_FILE, [straight_background_time(result)], band_arg(main_band(result))))
    return wanted


def write_figures(result: Result, out_dir: str, *, snapshots: list[Sample], surface: Sample | None = None,
                  straight: Result | None = None, straight_background: Sample | None = None,
                  mission: MissionInfo | None = None, wind: Wind | None = None, count: int = 6,
                  snapshot_band: str = "leg", z_surface: float = 15.0, z_max: float | None = None,
                  dpi: int = 130) -> list[str]:
    """Writes every figure of the route into out_dir (created); returns their paths.
    Cartesian missions need `surface` (Fig. 5's band 0:0 sample)."""
    wind = wind or Wind(0.5, 2.0, 0.4)
    os.makedirs(out_dir, exist_ok=True)
    plt.rcParams.update({"font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11})
    written = []
    if result.geo is not None:
        forecast = None
        if mission is not None and mission.files:
            forecast = read_forecast(mission.files[0], (result.geo.origin_lon, result.geo.origin_lat))
        if any(s.lon is None for s in snapshots):
            sys.exit("plot_mission: the field samples have no lon/lat: they are not of this (geodetic) mission")
        out = os.path.join(out_dir, "route_snapshots.png")
        geo_snapshots(result, snapshots, forecast, mission, count, snapshot_band, out, dpi)
        written.append(out)
        if straight is not None:
            out = os.path.join(out_dir, "route_vs_straight.png")
            fig_versus_straight(result, straight, straight_background or snapshots[0], forecast, mission, out, dpi)
            written.append(out)
        out = os.path.join(out_dir, "dive_profiles.png")
        geo_dive_profiles(result, forecast, mission, out, dpi)
        written.append(out)
    else:
        out = os.path.join(out_dir, "fig5_surface_current.png")
        fig5(result, surface, wind, out, dpi)
        written.append(out)
        out = os.path.join(out_dir, "fig6_route_snapshots.png")
        fig6(result, snapshots, wind, count, snapshot_band, out, dpi)
        written.append(out)
        out = os.path.join(out_dir, "fig7_dive_profiles.png")
        fig7(result, wind, z_surface, z_max, out, dpi)
        written.append(out)
        if straight is not None:
            out = os.path.join(out_dir, "route_vs_straight.png")
            fig_versus_straight(result, straight, straight_background, None, mission, out, dpi)
            written.append(out)
    return written


def main(argv: list[str] | None = None, description: str = "Plots a planned auvplan route.") -> int:
    p = argparse.ArgumentParser(description=description.split("\n\n")[0],
                                epilog="See the docstring of tools/auvplan_plots/__init__.py for the workflow.")
    p.add_argument("--result", required=True, help="result XML of `auvplan plan -o`")
    p.add_argument("--mission", help="the mission XML: region, vehicle, forecast file (sea floor, land, ice)")
    p.add_argument("--straight", help="result XML of `auvplan evaluate MISSION --straight -o` (may be infeasible)")
    p.add_argument("--fields-dir", help="folder with the samples --list-samples names (default: sampled through the auvplan module)")
    p.add_argument("--surface-json", help="band 0:0 sample at a headwind and a tailwind time (Fig. 5)")
    p.add_argument("--snapshots-json", action="append", default=[],
                   help="sample(s) at the snapshot times (Fig. 6); repeatable, any bands")
    p.add_argument("--straight-unflyable", metavar="REASON",
                   help="instead of --straight: `auvplan evaluate --straight` refused the line (exit 2), because REASON")
    p.add_argument("--straight-json", help="background sample of route_vs_straight.png")
    p.add_argument("--out-dir", help="where the PNGs go (created)")
    p.add_argument("--list-samples", action="store_true",
                   help="print the samples the plots need (FILE TIMES TOP:BOTTOM [NX NY] per line) and exit")
    p.add_argument("--snapshots", type=int, default=6, help="panels in Fig. 6 / route_snapshots.png (default 6)")
    p.add_argument("--snapshot-band", choices=("leg", "surface"), default="leg",
                   help="snapshot field: the band of the vehicle's current leg (default) or the surface")
    p.add_argument("--W0", type=float, default=0.5, help="surface current amplitude W0 (default 0.5)")
    p.add_argument("--d", type=float, default=2.0, help="wind frequency multiple d (default 2)")
    p.add_argument("--omega", type=float, default=0.4, help="meander frequency omega (default 0.4)")
    p.add_argument("--z-surface", type=float, default=15.0, help="depth where the wind layer ends, m (default 15)")
    p.add_argument("--z-max", type=float, help="deepest depth on the Fig. 7 axis, m (default: deepest dive-to)")
    p.add_argument("--dpi", type=int, default=130)
    a = p.parse_args(argv)

    if a.snapshots < 1:
        p.error("--snapshots must be >= 1")
    result = read_result(a.result)
    geodetic = result.geo is not None
    mission = read_mission_info(a.mission) if a.mission else None
    straight = read_result(a.straight, allow_infeasible=True) if a.straight else None
    if straight is None and a.straight_unflyable:
        straight = unflyable_straight(result, a.straight_unflyable)
    wind = Wind(a.W0, a.d, a.omega)
    wanted = wanted_samples(result, mission, straight, wind, a.snapshots, a.snapshot_band)
    if a.list_samples:
        for name, times, band, *lattice in wanted:
            print(name, times_arg(times), band, *lattice)
        return 0

    if not a.out_dir:
        p.error("--out-dir is needed (or --list-samples)")
    from_files = bool(a.fields_dir or a.surface_json or a.snapshots_json or a.straight_json)
    if not from_files:
        # The samples drawn here through the auvplan module (auvplan.sample).
        if not a.mission:
            p.error("give --mission (the samples are then drawn with the auvplan module), or --fields-dir, or "
                    "--surface-json and --snapshots-json")
        sampled = sample_through_module(a.mission, wanted)
        surface = sampled.get(FIG5_FILE)
        snapshots = [sampled[name] for name, *_ in wanted[0 if geodetic else 1:] if name != STRAIGHT_FILE]
        background = sampled.get(STRAIGHT_FILE)
    else:
        surface_path = a.surface_json
        snapshot_paths = list(a.snapshots_json)
        straight_path = a.straight_json
        if a.fields_dir:
            if surface_path is None and not geodetic:
                surface_path = os.path.join(a.fields_dir, FIG5_FILE)
            if not snapshot_paths:
                for name, *_ in wanted[0 if geodetic else 1:]:
                    candidate = os.path.join(a.fields_dir, name)
                    if name != STRAIGHT_FILE and os.path.exists(candidate):
                        snapshot_paths.append(candidate)
            if straight_path is None and os.path.exists(os.path.join(a.fields_dir, STRAIGHT_FILE)):
                straight_path = os.path.join(a.fields_dir, STRAIGHT_FILE)
        if (surface_path is None and not geodetic) or not snapshot_paths:
            p.error("give --fields-dir, or --surface-json and --snapshots-json" if not geodetic
                    else "give --fields-dir or --snapshots-json")
        surface = read_sample(surface_path) if surface_path else None
        snapshots = [read_sample(s) for s in snapshot_paths]
        background = read_sample(straight_path) if straight_path else None

    written = write_figures(result, a.out_dir, snapshots=snapshots, surface=surface, straight=straight,
                            straight_background=background, mission=mission, wind=wind, count=a.snapshots,
                            snapshot_band=a.snapshot_band, z_surface=a.z_surface, z_max=a.z_max, dpi=a.dpi)
    for w in written:
        print(w)
    return 0
