"""Which current samples the figures need (times and depth bands), and picking one per panel."""
from __future__ import annotations

import math
import sys

from .forecast import MissionInfo
from .model import Result, Sample, Wind, band_arg, band_file, leg_at, main_band, same_band, snapshot_times, straight_background_time


FIG5_FILE = "fig5_surface.json"


FIG6_SURFACE_FILE = "fig6_surface.json"


def list_samples(result: Result, wind: Wind, snapshots: int, snapshot_band: str) -> list[tuple[str, list[float], str]]:
    head, tail = wind.extreme_times(result.depart_time, result.arrival_time)
    times = snapshot_times(result, snapshots)
    wanted = [(FIG5_FILE, [head, tail], "0:0"), (FIG6_SURFACE_FILE, times, "0:0")]
    if snapshot_band == "leg":
        for band, ts in leg_bands_at(result, times).items():
            wanted.append((band_file(band), ts, band_arg(band)))
    return wanted


def leg_bands_at(result: Result, times: list[float]) -> dict[tuple[float, float], list[float]]:
    """The depth band of the leg flown at each time, below the surface: {band: [times]}."""
    bands: dict[tuple[float, float], list[float]] = {}
    for t in times:
        bands.setdefault(leg_at(result, t).band, []).append(t)
    bands.pop((0.0, 0.0), None)
    return bands


def pick_snapshot_sample(samples: list[Sample], band: tuple[float, float], t: float, prefer: str) -> Sample:
    def usable(s: Sample) -> bool:
        return s.has_time(t, tol=1e-3)

    surface = [s for s in samples if s.band == (0.0, 0.0) and usable(s)]
    matching = [s for s in samples if same_band(s.band, band) and usable(s)]
    for group in ((matching, surface) if prefer == "leg" else (surface, matching)):
        if group:
            return group[0]
    return min(samples, key=lambda s: min(abs(x - t) for x in s.times))


def snapshot_panels(result: Result, samples: list[Sample], count: int, prefer: str, unit: str = ""):
    """(t, leg, sample, u, v) of each snapshot: the field sample nearest in time to the leg's depth band.
    Where no sample holds t, the nearest time it holds is shown instead, with a warning."""
    panels = []
    for t in snapshot_times(result, count):
        leg = leg_at(result, t)
        s = pick_snapshot_sample(samples, leg.band, t, prefer)
        u, v, ts = s.at(t)
        if abs(ts - t) > 1e-3 * max(1.0, abs(t)):
            print(f"plot_mission: warning: no field sample at t = {t:.4g}{unit}; showing t = {ts:.4g}{unit} "
                  f"from {s.path}", file=sys.stderr)
            t, leg = ts, leg_at(result, ts)
        panels.append((t, leg, s, u, v))
    return panels


STRAIGHT_FILE = "straight_background.json"


SNAP_SURFACE_FILE = "snapshots_surface.json"


def geo_list_samples(result: Result, snapshots: int, snapshot_band: str, straight: Result | None,
                     lattice: tuple[int, int]) -> list[tuple[str, list[float], str, int, int]]:
    nx, ny = lattice
    times = snapshot_times(result, snapshots)
    wanted = [(SNAP_SURFACE_FILE, times, "0:0", nx, ny)]
    if snapshot_band == "leg":
        for band, ts in leg_bands_at(result, times).items():
            wanted.append((band_file(band).replace("fig6_", "snapshots_"), ts, band_arg(band), nx, ny))
    if straight is not None:
        wanted.append((STRAIGHT_FILE, [straight_background_time(result)], band_arg(main_band(result)), nx, ny))
    return wanted


def lattice_for(mission: MissionInfo | None) -> tuple[int, int]:
    """An `auvplan sample` lattice with square cells over the mission's frame box."""
    if mission is None or not mission.geodetic:
        return (121, 97)
    lon_min, lon_max, lat_min, lat_max = mission.region
    w = (lon_max - lon_min) * math.cos(math.radians(0.5 * (lat_min + lat_max)))
    h = lat_max - lat_min
    if w >= h:
        return (140, max(40, min(400, int(round(140 * h / w)))))
    return (max(40, min(400, int(round(140 * w / h)))), 140)


def sample_through_module(mission, wanted) -> dict:
    """The samples `wanted` (list_samples / geo_list_samples entries: FILE, TIMES,
    "TOP:BOTTOM"[, NX, NY]) drawn with auvplan.sample on the mission (a path or an
    auvplan.Mission), as `auvplan sample` would write them; keyed by FILE. Cartesian
    missions get a 121 x 97 lattice (scripts/run-examples.sh's)."""
    from .model import auvplan_module, sample_from_dataset

    auvplan = auvplan_module()

    out = {}
    for name, times, band, *lattice in wanted:
        nx, ny = lattice if lattice else (121, 97)
        top, bottom = (float(v) for v in band.split(":"))
        ds = auvplan.sample(mission, list(times), nx=int(nx), ny=int(ny), band=(top, bottom))
        out[name] = sample_from_dataset(ds, name)
    return out
