#!/usr/bin/python3
"""Plots a planned auvplan route: the paper's Figures 5-7, and real (lon/lat) missions.

Reads the result XML written by `auvplan plan MISSION -o RESULT.xml` and the
current-field samples written by `auvplan sample` (JSON). For a cartesian
mission (the paper's meandering jet) it writes

  fig5_surface_current.png  surface current (band 0:0) at the strongest headwind
                            and tailwind times of the mission (paper Fig. 5)
  fig6_route_snapshots.png  the route through the time-varying field: snapshots at
                            times spread over the mission (paper Fig. 6)
  fig7_dive_profiles.png    the dive profile (yo-yo band) chosen per leg against the
                            distance along the route, with head-/tailwind (paper Fig. 7)

and for a geodetic mission (the result has <geo>; a NetCDF forecast)

  route_snapshots.png       the route over the current at times spread over the
                            mission, in lon/lat: speed and streamlines of the current
                            averaged over the vehicle's yo-yo band, land (from the
                            sample's points without current) and the coast, start,
                            goal, the vehicle at that time, the sea-ice edge if any
  dive_profiles.png         the yo-yo band of each leg against the distance (km),
                            the part cut off by the bottom, the sea floor along the
                            route and the leg's ground speed

With --straight STRAIGHT.xml (`auvplan evaluate MISSION --straight -o STRAIGHT.xml`,
exit 0 or 3), both kinds also get

  route_vs_straight.png     the route against the straight line start-goal, their
                            travel times in the legend (or where the straight line
                            fails), positions at regular times, and the straight
                            distance left to the goal over time

(--straight-unflyable REASON instead, when `evaluate --straight` refused the line,
exit 2: the figure shows it as not flyable, with REASON).

--mission MISSION.xml gives the region, the vehicle and the forecast file; the
file's coordinates, land mask, bottom depth (h) and sea ice are read with `ncdump`
(netcdf-bin). Without it the plots have no sea floor and show every point without
current as land.

The wind-driven surface current of the paper's mission is W(t) = W0 cos(d omega t)
(paper eq. 5): headwind where W < 0, tailwind where W > 0. Pass the mission's W0,
d and omega when they differ from the paper's (0.5, 2, 0.4).

Which samples are needed depends on the route; `--list-samples` prints them, one
per line as `FILE TIMES TOP:BOTTOM` (geodetic missions add `NX NY`, a lattice of
square cells over the region), for a script to produce with

  auvplan sample MISSION --times TIMES --band TOP:BOTTOM [--nx NX --ny NY] -o FIELDS_DIR/FILE

(scripts/run-examples.sh does exactly that, with --nx 121 --ny 97 where no NX NY
is given; pass the same --mission and --straight to --list-samples as to the
plot). Then

  /usr/bin/python3 tools/plot_mission.py --result RESULT.xml [--mission MISSION.xml]
      [--straight STRAIGHT.xml] --fields-dir FIELDS_DIR --out-dir DIR

Explicit files may be given instead of --fields-dir: --surface-json (band 0:0 at
a headwind and a tailwind time), --snapshots-json (any number of files, any
bands; each panel takes the file whose band is the leg's, else the surface) and
--straight-json (the background of route_vs_straight.png).

Needs matplotlib and numpy: run with Debian's /usr/bin/python3.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field as dc_field

import matplotlib

matplotlib.use("Agg")
import matplotlib.patheffects as pe  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import matplotlib.tri  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

FIG5_FILE = "fig5_surface.json"
FIG6_SURFACE_FILE = "fig6_surface.json"

HEADWIND_COLOUR = "#f4a6a6"
TAILWIND_COLOUR = "#a9cbef"
ROUTE_DONE = "#d62728"
ROUTE_TODO = "white"
BAND_FILL = "#7fa7d6"
BAND_EDGE = "#0b3d7a"
# Outlines that keep the route readable on light and dark parts of the field.
TODO_OUTLINE = [pe.Stroke(linewidth=3.6, foreground="#202020"), pe.Normal()]
DONE_OUTLINE = [pe.Stroke(linewidth=5.0, foreground="white"), pe.Normal()]
SPEED_CMAP = "YlGnBu"


# --------------------------------------------------------------------------- data


@dataclass
class Leg:
    x0: float
    y0: float
    x1: float
    y1: float
    depart: float
    arrive: float
    profile: int
    climb_to: float
    dive_to: float
    length: float
    ground_speed: float = math.nan
    # Geodetic results: x0..y1 hold lon/lat (degrees) and these the frame metres.
    fx0: float = math.nan
    fy0: float = math.nan
    fx1: float = math.nan
    fy1: float = math.nan

    @property
    def band(self) -> tuple[float, float]:
        return (self.climb_to, self.dive_to)

    @property
    def feasible(self) -> bool:
        return math.isfinite(self.arrive)


@dataclass
class Result:
    mission: str
    status: str
    depart_time: float
    arrival_time: float
    travel_time: float
    distance: float
    legs: list[Leg]
    geo: GeoRef | None = None
    profiles: list[tuple[float, float]] = dc_field(default_factory=list)
    infeasible_leg: int | None = None  # first leg that cannot be flown (evaluate of a route)
    note: str = ""  # why a route cannot be flown, when auvplan could not evaluate it at all

    @property
    def feasible(self) -> bool:
        return self.status == "ok" and self.infeasible_leg is None

    @property
    def flown(self) -> list[Leg]:
        """The legs that can be flown (all of them for a planned route)."""
        return [l for l in self.legs if l.feasible]

    @property
    def start(self) -> tuple[float, float]:
        return (self.legs[0].x0, self.legs[0].y0)

    @property
    def goal(self) -> tuple[float, float]:
        return (self.legs[-1].x1, self.legs[-1].y1)


@dataclass
class GeoRef:
    """The <geo> element of a geodetic result: frame origin and departure time."""
    origin_lon: float
    origin_lat: float
    start_epoch: float  # s since 1970-01-01Z of time 0

    def utc(self, t: float) -> str:
        return datetime.datetime.fromtimestamp(self.start_epoch + t, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")


def read_result(path: str, allow_infeasible: bool = False) -> Result:
    """Reads a result XML. With allow_infeasible (a straight line from `auvplan
    evaluate`), a route with legs that cannot be flown (status no_route, arrive
    'inf') is returned with infeasible_leg set instead of being an error."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        sys.exit(f"plot_mission: {path}: cannot read the result XML: {e}")
    if root.tag != "auvplan_result":
        sys.exit(f"plot_mission: {path}: root element is <{root.tag}>, expected <auvplan_result>")
    status = root.get("status", "")
    summary = root.find("summary")
    g = root.find("geo")
    geo = GeoRef(float(g.get("origin_lon")), float(g.get("origin_lat")), float(g.get("start_epoch"))) \
        if g is not None else None
    legs = []
    route = root.find("route")
    for leg in route.findall("leg") if route is not None else []:
        x0, y0 = float(leg.get("from_x")), float(leg.get("from_y"))
        x1, y1 = float(leg.get("to_x")), float(leg.get("to_y"))
        item = Leg(x0, y0, x1, y1,
                   float(leg.get("depart", "inf")), float(leg.get("arrive", "inf")),  # absent where it cannot be flown
                   int(leg.get("profile", "-1")),
                   float(leg.get("climb_to")), float(leg.get("dive_to")),
                   float(leg.get("length", math.hypot(x1 - x0, y1 - y0))),
                   float(leg.get("ground_speed", "nan")))
        if geo is not None:
            item.fx0, item.fy0, item.fx1, item.fy1 = x0, y0, x1, y1
            item.x0, item.y0 = float(leg.get("from_lon")), float(leg.get("from_lat"))
            item.x1, item.y1 = float(leg.get("to_lon")), float(leg.get("to_lat"))
        legs.append(item)
    infeasible = next((i for i, l in enumerate(legs) if not l.feasible), None)
    if not legs or (status != "ok" and not (allow_infeasible and infeasible is not None)):
        sys.exit(f"plot_mission: {path}: status '{status}': the result has no route to plot")
    profiles = [(float(p.get("climb_to")), float(p.get("dive_to")))
                for p in root.find("profiles").findall("profile")] if root.find("profiles") is not None else []

    def number(name: str, default: float) -> float:
        return float(summary.get(name, default)) if summary is not None else default

    depart = number("depart_time", legs[0].depart)
    arrival = number("arrival_time", legs[-1].arrive)
    return Result(root.get("mission", ""), status, depart, arrival,
                  number("travel_time", arrival - depart),
                  number("distance", sum(l.length for l in legs)), legs, geo, profiles, infeasible)


@dataclass
class Sample:
    """One `auvplan sample` file: u, v of shape (times, ny, nx)."""
    path: str
    x: np.ndarray
    y: np.ndarray
    times: list[float]
    band: tuple[float, float]
    u: np.ndarray
    v: np.ndarray
    lon: np.ndarray | None = None  # geodetic missions: (ny, nx) lon/lat of each lattice point
    lat: np.ndarray | None = None
    land: np.ndarray | None = None  # (ny, nx) the planner's land: masked and NaN cells (CMEMS, HYCOM)

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, float]:
        """The lattice nearest in time to t: (u, v, its time)."""
        i = int(np.argmin([abs(s - t) for s in self.times]))
        return self.u[i], self.v[i], self.times[i]

    def has_time(self, t: float, tol: float = 1e-6) -> bool:
        return any(abs(s - t) <= tol * max(1.0, abs(t)) for s in self.times)


def read_sample(path: str) -> Sample:
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_mission: {path}: cannot read the field sample JSON: {e}")
    x = np.asarray(j["x"], dtype=float)
    y = np.asarray(j["y"], dtype=float)
    shape = (len(j["times"]), len(y), len(x))
    u = np.asarray(j["u"], dtype=float).reshape(shape)
    v = np.asarray(j["v"], dtype=float).reshape(shape)  # null (land, no data) -> NaN
    lon = np.asarray(j["lon"], dtype=float).reshape(shape[1:]) if "lon" in j else None
    lat = np.asarray(j["lat"], dtype=float).reshape(shape[1:]) if "lat" in j else None
    land = np.asarray(j["land"], dtype=bool).reshape(shape[1:]) if "land" in j else None
    return Sample(path, x, y, [float(t) for t in j["times"]], (float(j["band"][0]), float(j["band"][1])), u, v,
                  lon, lat, land)


# --------------------------------------------------------------------- the mission


@dataclass
class Wind:
    W0: float
    d: float
    omega: float

    def W(self, t):
        return self.W0 * np.cos(self.d * self.omega * np.asarray(t, dtype=float))

    def state(self, t: float) -> str:
        w = float(self.W(t))
        return "headwind" if w < 0 else "tailwind" if w > 0 else "calm"

    def extreme_times(self, t0: float, t1: float) -> tuple[float, float]:
        """The strongest headwind and tailwind times, preferring the mission window
        [t0, t1] and, within it, the time nearest its middle."""
        rate = self.d * self.omega
        if rate == 0.0 or self.W0 == 0.0:
            return t0, t1
        half = math.pi / abs(rate)  # W changes sign between extremes half a period apart
        mid = 0.5 * (t0 + t1)
        k_lo = math.floor(t0 / half) - 2
        k_hi = math.ceil(t1 / half) + 2
        best: dict[str, tuple[tuple[int, float], float]] = {}
        for k in range(k_lo, k_hi + 1):
            t = k * half
            kind = self.state(t)
            outside = max(t0 - t, t - t1, 0.0)
            key = (1 if outside > 0 else 0, outside if outside > 0 else abs(t - mid))
            if kind not in best or key < best[kind][0]:
                best[kind] = (key, t)
        return best["headwind"][1], best["tailwind"][1]


def snapshot_times(result: Result, count: int) -> list[float]:
    t0, t1 = result.depart_time, result.arrival_time
    if count <= 1:
        return [t0]
    return [t0 + (t1 - t0) * k / (count - 1) for k in range(count)]


def leg_at(result: Result, t: float) -> Leg:
    for leg in result.legs:
        if t <= leg.arrive:
            return leg
    return result.legs[-1]


def position_at(result: Result, t: float) -> tuple[float, float]:
    """Vehicle position at time t, linear in time along each leg."""
    if t <= result.legs[0].depart:
        return result.start
    for leg in result.legs:
        if t <= leg.arrive:
            span = leg.arrive - leg.depart
            f = (t - leg.depart) / span if span > 0 else 1.0
            return (leg.x0 + f * (leg.x1 - leg.x0), leg.y0 + f * (leg.y1 - leg.y0))
    return result.goal


def route_split(result: Result, t: float) -> tuple[list, list]:
    """The route as two polylines: travelled up to time t, and remaining."""
    here = position_at(result, t)
    done = [result.start]
    todo = [here]
    for leg in result.legs:
        (done if leg.arrive <= t else todo).append((leg.x1, leg.y1))
    done.append(here)
    return done, todo


def band_text(band: tuple[float, float]) -> str:
    top, bottom = band
    if top == bottom:
        return "surface, z = 0 m" if top == 0 else f"z = {top:.3g} m"
    return f"yo-yo band {top:.3g}–{bottom:.3g} m"


def band_arg(band: tuple[float, float]) -> str:
    return f"{band[0]!r}:{band[1]!r}"


def band_file(band: tuple[float, float]) -> str:
    return f"fig6_band_{band[0]:g}_{band[1]:g}.json"


def same_band(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return all(abs(p - q) <= 1e-6 * max(1.0, abs(p)) for p, q in zip(a, b))


def times_arg(times: list[float]) -> str:
    return ",".join(repr(float(t)) for t in times)


def list_samples(result: Result, wind: Wind, snapshots: int, snapshot_band: str) -> list[tuple[str, list[float], str]]:
    head, tail = wind.extreme_times(result.depart_time, result.arrival_time)
    times = snapshot_times(result, snapshots)
    wanted = [(FIG5_FILE, [head, tail], "0:0"), (FIG6_SURFACE_FILE, times, "0:0")]
    if snapshot_band == "leg":
        bands: dict[tuple[float, float], list[float]] = {}
        for t in times:
            bands.setdefault(leg_at(result, t).band, []).append(t)
        for band, ts in bands.items():
            if band != (0.0, 0.0):
                wanted.append((band_file(band), ts, band_arg(band)))
    return wanted


# ------------------------------------------------------------------------ drawing


def draw_field(ax, sample: Sample, u: np.ndarray, v: np.ndarray, vmax: float, density: float = 1.3):
    speed = np.hypot(u, v)
    mesh = ax.pcolormesh(sample.x, sample.y, speed, cmap=SPEED_CMAP, vmin=0.0, vmax=vmax, shading="gouraud",
                         rasterized=True)
    ax.streamplot(sample.x, sample.y, u, v, color="#4d4d4d", linewidth=0.6, density=density, arrowsize=0.8)
    ax.set_xlim(sample.x[0], sample.x[-1])
    ax.set_ylim(sample.y[0], sample.y[-1])
    ax.set_aspect("equal")
    return mesh


def mark_ends(ax, result: Result):
    ax.plot(*result.start, marker="o", ms=10, mfc="#2ca02c", mec="black", mew=1.2, ls="none", zorder=8,
            clip_on=False)
    ax.plot(*result.goal, marker="*", ms=17, mfc="#ffbf00", mec="black", mew=1.0, ls="none", zorder=8,
            clip_on=False)


def mark_vehicle(ax, xy):
    ax.plot(*xy, marker="o", ms=11, mfc="white", mec=ROUTE_DONE, mew=3.0, ls="none", zorder=9, clip_on=False)


def draw_route(ax, result: Result, t: float | None):
    if t is None:
        xs = [result.start[0]] + [l.x1 for l in result.legs]
        ys = [result.start[1]] + [l.y1 for l in result.legs]
        ax.plot(xs, ys, color=ROUTE_TODO, lw=1.8, ls=(0, (4, 2.5)), zorder=4, path_effects=TODO_OUTLINE)
        return
    done, todo = route_split(result, t)
    ax.plot(*zip(*todo), color=ROUTE_TODO, lw=1.8, ls=(0, (4, 2.5)), zorder=4, path_effects=TODO_OUTLINE)
    ax.plot(*zip(*done), color=ROUTE_DONE, lw=3.0, solid_capstyle="round", zorder=5, path_effects=DONE_OUTLINE)
    mark_vehicle(ax, position_at(result, t))


def legend_handles(with_vehicle: bool) -> list:
    handles = [Line2D([], [], marker="o", ms=9, mfc="#2ca02c", mec="black", ls="none", label="start"),
               Line2D([], [], marker="*", ms=13, mfc="#ffbf00", mec="black", ls="none", label="goal")]
    if with_vehicle:
        handles += [Line2D([], [], color=ROUTE_DONE, lw=3.0, path_effects=DONE_OUTLINE, label="route travelled"),
                    Line2D([], [], color=ROUTE_TODO, lw=1.8, ls=(0, (4, 2.5)), path_effects=TODO_OUTLINE,
                           label="route ahead"),
                    Line2D([], [], marker="o", ms=9, mfc="white", mec=ROUTE_DONE, mew=2.5, ls="none",
                           label="vehicle")]
    else:
        handles += [Line2D([], [], color=ROUTE_TODO, lw=1.8, ls=(0, (4, 2.5)), path_effects=TODO_OUTLINE,
                           label="planned route"),
                    Line2D([], [], marker="o", ms=9, mfc="white", mec=ROUTE_DONE, mew=2.5, ls="none",
                           label="vehicle at that time")]
    return handles


def fig5(result: Result, surface: Sample, wind: Wind, path: str, dpi: int):
    head, tail = wind.extreme_times(result.depart_time, result.arrival_time)
    panels = []
    for label, t in (("Headwind", head), ("Tailwind", tail)):
        if not surface.has_time(t, tol=1e-3):
            print(f"plot_mission: warning: {surface.path} has no sample at t = {t:.4g}; "
                  f"using the nearest", file=sys.stderr)
        u, v, ts = surface.at(t)
        panels.append((label, ts, u, v))
    vmax = max(float(np.hypot(u, v).max()) for _, _, u, v in panels)

    fig, axes = plt.subplots(2, 1, figsize=(9.5, 13.2), constrained_layout=True)
    mesh = None
    for ax, (label, t, u, v) in zip(axes, panels):
        mesh = draw_field(ax, surface, u, v, vmax, density=1.5)
        draw_route(ax, result, None)
        mark_vehicle(ax, position_at(result, t))
        mark_ends(ax, result)
        w = float(wind.W(t))
        leg = leg_at(result, t)
        ax.set_title(f"{label}: t = {t:.2f},  W(t) = {w:+.2f}  ({band_text(surface.band)})\n"
                     f"vehicle then on profile {leg.profile}: yo-yo {leg.climb_to:.4g}–{leg.dive_to:.4g} m",
                     fontsize=12)
        ax.set_xlabel("x (dimensionless)")
        ax.set_ylabel("y (dimensionless)")
    axes[0].legend(handles=legend_handles(False), loc="lower left", fontsize=9, framealpha=0.9)
    cbar = fig.colorbar(mesh, ax=axes, shrink=0.6, pad=0.02)
    cbar.set_label("current speed |c| (dimensionless)")
    fig.suptitle(f"Surface current of the meandering jet in head- and tailwind\n"
                 f"W(t) = {wind.W0:g} cos({wind.d:g}·{wind.omega:g}·t): negative = headwind "
                 f"(against +x, forms surface eddies), positive = tailwind", fontsize=12)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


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


def fig6(result: Result, samples: list[Sample], wind: Wind, count: int, prefer: str, path: str, dpi: int):
    panels = snapshot_panels(result, samples, count, prefer)
    vmax = max(float(np.hypot(u, v).max()) for _, _, _, u, v in panels)

    cols = 2 if len(panels) > 1 else 1
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(7.0 * cols, 5.1 * rows + 1.4), sharex=True, sharey=True,
                             constrained_layout=True, squeeze=False)
    mesh = None
    for ax, (t, leg, s, u, v) in zip(axes.flat, panels):
        mesh = draw_field(ax, s, u, v, vmax, density=1.1)
        draw_route(ax, result, t)
        mark_ends(ax, result)
        w = float(wind.W(t))
        state = wind.state(t)
        profile = f"profile {leg.profile}: {leg.climb_to:.4g}–{leg.dive_to:.4g} m"
        field = ("field averaged over it" if same_band(s.band, leg.band) else f"field: {band_text(s.band)}")
        ax.set_title(f"t = {t:.2f}   W(t) = {w:+.2f} ({state})\n{profile}; {field}", fontsize=11,
                     color="#a01010" if state == "headwind" else "#10408a")
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("x (dimensionless)")
    for ax in axes[:, 0]:
        ax.set_ylabel("y (dimensionless)")
    axes.flat[0].legend(handles=legend_handles(True), loc="lower left", ncol=2, fontsize=8.5, framealpha=0.9)
    cbar = fig.colorbar(mesh, ax=axes, shrink=0.5, pad=0.015)
    cbar.set_label("current speed |c| in the field's band (dimensionless)")
    where = ("the current averaged over the yo-yo band of the leg the vehicle is on"
             if prefer == "leg" else "the surface current")
    fig.suptitle(f"Route through the time-varying current — {result.mission}\n"
                 f"travel time {result.travel_time:.3f}, distance {result.distance:.3f}; "
                 f"each panel shows {where}", fontsize=13)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def fig7(result: Result, wind: Wind, z_surface: float, z_max: float | None, path: str, dpi: int):
    legs = result.legs
    s_edges = np.concatenate([[0.0], np.cumsum([l.length for l in legs])])
    t_edges = np.array([legs[0].depart] + [l.arrive for l in legs])
    z_bottom = z_max if z_max is not None else max(l.dive_to for l in legs)

    fig, (ax_w, ax) = plt.subplots(2, 1, figsize=(12.5, 8.4), sharex=True, constrained_layout=True,
                                   gridspec_kw={"height_ratios": [1, 3.2]})

    # Background: head- or tailwind at each leg's mid time; white lines between legs.
    for i, leg in enumerate(legs):
        colour = HEADWIND_COLOUR if float(wind.W(0.5 * (leg.depart + leg.arrive))) < 0 else TAILWIND_COLOUR
        for a in (ax_w, ax):
            a.axvspan(s_edges[i], s_edges[i + 1], color=colour, alpha=0.55, lw=0, zorder=0)
            if i > 0:
                a.axvline(s_edges[i], color="white", lw=0.9, zorder=1)

    # Top: W(t) met along the route (time interpolated linearly along each leg),
    # with the time along the route on the upper axis.
    ss, ws = [], []
    for i, leg in enumerate(legs):
        f = np.linspace(0.0, 1.0, 25)
        ss.append(s_edges[i] + f * (s_edges[i + 1] - s_edges[i]))
        ws.append(wind.W(leg.depart + f * (leg.arrive - leg.depart)))
    ax_w.plot(np.concatenate(ss), np.concatenate(ws), color="black", lw=1.8, zorder=3)
    ax_w.axhline(0.0, color="black", lw=0.7, ls=":", zorder=2)
    ax_w.set_ylabel("W(t) at vehicle\n(dimensionless)")
    lim = 1.15 * max(abs(wind.W0), 1e-9)
    ax_w.set_ylim(-lim, lim)
    ax_w.text(0.005, 0.93, "surface (wind) current met along the route: W < 0 headwind, W > 0 tailwind",
              transform=ax_w.transAxes, va="top", fontsize=10,
              bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="none", alpha=0.8), zorder=4)
    time_axis = ax_w.secondary_xaxis("top", functions=(lambda d: np.interp(d, s_edges, t_edges),
                                                       lambda t: np.interp(t, t_edges, s_edges)))
    time_axis.set_xlabel("time along the route (dimensionless)")
    tick_step = matplotlib.ticker.MaxNLocator(nbins=12, steps=[1, 2, 2.5, 5, 10]).tick_values(t_edges[0], t_edges[-1])
    time_axis.set_xticks([t for t in tick_step if t_edges[0] - 1e-9 <= t <= t_edges[-1] + 1e-9])

    # Bottom: the yo-yo band of each leg, with a schematic yo-yo inside (a triangle
    # wave of one fixed wavelength along the whole route, scaled to each band).
    half_wave = s_edges[-1] / (2 * max(1, round(s_edges[-1] / 0.45)))
    for i, leg in enumerate(legs):
        s0, s1 = s_edges[i], s_edges[i + 1]
        ax.fill_between([s0, s1], leg.climb_to, leg.dive_to, color=BAND_FILL, lw=0, zorder=2)
        ax.plot([s0, s1], [leg.climb_to] * 2, color=BAND_EDGE, lw=2.2, zorder=3)
        ax.plot([s0, s1], [leg.dive_to] * 2, color=BAND_EDGE, lw=2.2, zorder=3)
        corners = np.arange(math.ceil(s0 / half_wave), math.floor(s1 / half_wave) + 1) * half_wave
        ds = np.unique(np.concatenate([[s0], corners[(corners > s0) & (corners < s1)], [s1]]))
        phase = np.mod(ds / half_wave, 2.0)
        frac = np.where(phase <= 1.0, phase, 2.0 - phase)  # 0 at climb-to, 1 at dive-to
        ax.plot(ds, leg.climb_to + frac * (leg.dive_to - leg.climb_to), color=BAND_EDGE, lw=0.7, alpha=0.55,
                zorder=3)
    for i in range(1, len(legs)):  # vertical joins where the profile changes
        if legs[i].band != legs[i - 1].band:
            ax.plot([s_edges[i]] * 2, [legs[i - 1].climb_to, legs[i].climb_to], color=BAND_EDGE, lw=2.2, zorder=3)
            ax.plot([s_edges[i]] * 2, [legs[i - 1].dive_to, legs[i].dive_to], color=BAND_EDGE, lw=2.2, zorder=3)

    # Label each run of legs with the same profile.
    runs = []
    i = 0
    while i < len(legs):
        j = i
        while j + 1 < len(legs) and legs[j + 1].profile == legs[i].profile:
            j += 1
        leg = legs[i]
        count = j - i + 1
        wide = s_edges[j + 1] - s_edges[i] >= 0.12 * s_edges[-1]  # room for the full label?
        text = (f"profile {leg.profile}\nclimb-to {leg.climb_to:.4g} m\ndive-to {leg.dive_to:.4g} m\n"
                f"{count} leg{'s' if count > 1 else ''}, t = {leg.depart:.2f}–{legs[j].arrive:.2f}"
                if wide else f"{leg.profile}")
        ax.text(0.5 * (s_edges[i] + s_edges[j + 1]), 0.5 * (leg.climb_to + leg.dive_to), text,
                ha="center", va="center", fontsize=10 if wide else 8.5,
                bbox=dict(boxstyle="round,pad=0.3", fc="white", ec=BAND_EDGE, alpha=0.92), zorder=5)
        runs.append((s_edges[i], s_edges[j + 1], leg.climb_to))
        i = j + 1

    # The wind layer's lower edge, labelled where no band covers it (else at the right).
    ax.axhline(z_surface, color="#a01010", lw=1.3, ls="--", zorder=4)
    below = [r for r in runs if r[2] > z_surface]
    label = f"wind-driven surface layer: 0–{z_surface:g} m"
    box = dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.75)
    if below:
        s0, s1, _ = max(below, key=lambda r: r[1] - r[0])
        ax.text(0.5 * (s0 + s1), 0.5 * z_surface, label, color="#a01010", va="center", ha="center",
                fontsize=10, zorder=6, bbox=box)
    else:
        ax.text(0.995, z_surface, label + " ", color="#a01010", va="bottom", ha="right", fontsize=9.5,
                transform=ax.get_yaxis_transform(), zorder=6, bbox=box)
    ax.set_ylim(z_bottom * 1.04, 0.0)
    ax.set_xlim(0.0, s_edges[-1])
    ax.set_ylabel("depth (m)")
    ax.set_xlabel("distance along the route (dimensionless)")
    ax.legend(handles=[Patch(color=HEADWIND_COLOUR, alpha=0.8, label="headwind leg (W < 0 at its mid time)"),
                       Patch(color=TAILWIND_COLOUR, alpha=0.8, label="tailwind leg (W > 0 at its mid time)"),
                       Patch(color=BAND_FILL, label="yo-yo band: climb-to … dive-to depth"),
                       Line2D([], [], color=BAND_EDGE, lw=0.7, alpha=0.55, label="yo-yo (schematic)")],
              loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=4, fontsize=9.5, frameon=False)
    fig.suptitle(f"Dive profile chosen per path element — {result.mission} "
                 f"({len(legs)} legs, travel time {result.travel_time:.3f})", fontsize=13)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


# ------------------------------------------------------- real (geodetic) missions
#
# A geodetic result (it has <geo>) holds lon/lat per leg; its legs' x0..y1 are
# read as lon/lat (degrees) so that the route helpers above work in lon/lat axes.
# Times are seconds since the departure; the plots show hours and UTC.

STRAIGHT_FILE = "straight_background.json"
SNAP_SURFACE_FILE = "snapshots_surface.json"
LAND_COLOUR = "#bdbdbd"
COAST_COLOUR = "#3a3a3a"
FLOOR_COLOUR = "#b8956a"
FLOOR_EDGE = "#6b4f2a"
STRAIGHT_COLOUR = "#ff7f0e"
OPTIMAL_COLOUR = ROUTE_DONE
GEO_SPEED_CMAP = "viridis"


@dataclass
class MissionInfo:
    """What the plots need from the mission file (the planner checked it)."""
    path: str
    name: str
    geodetic: bool
    region: tuple[float, float, float, float]  # lon_min, lon_max, lat_min, lat_max (or x/y)
    speed: float
    bottom_margin: float
    z_max: float | None
    files: list[str]


def read_mission_info(path: str) -> MissionInfo:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        sys.exit(f"plot_mission: {path}: cannot read the mission XML: {e}")
    region = root.find("region")
    geodetic = region is not None and region.get("lon_min") is not None
    keys = ("lon_min", "lon_max", "lat_min", "lat_max") if geodetic else ("xmin", "xmax", "ymin", "ymax")
    box = tuple(float(region.get(k)) for k in keys) if region is not None else (0.0, 1.0, 0.0, 1.0)
    vehicle = root.find("vehicle")
    speed = float(vehicle.get("speed", "nan")) if vehicle is not None else math.nan
    margin = float(vehicle.get("bottom_margin", "0")) if vehicle is not None else 0.0
    profiles = root.find("dive_profiles")
    z_max = float(profiles.get("z_max", "200")) if profiles is not None else None
    base = os.path.dirname(os.path.abspath(path))
    files = []
    current = root.find("current")
    for f in current.findall("file") if current is not None else []:
        p = f.get("path", "")
        files.append(p if os.path.isabs(p) else os.path.normpath(os.path.join(base, p)))
    return MissionInfo(path, root.get("name", ""), geodetic, box, speed, margin, z_max, files)


# --- the forecast file's static fields (coordinates, land mask, bottom depth, sea ice)
#     read with `ncdump` (Debian's netcdf-bin, which scripts/setup.sh installs):
#     Debian's python3 has no NetCDF module.


def _ncdump(args: list[str]) -> str | None:
    try:
        return subprocess.run(["ncdump", *args], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None


def _attr_value(text: str):
    text = text.strip()
    if text.startswith('"'):
        return text.strip('"')
    values = []
    for part in text.split(","):
        part = re.sub(r"(?<=[0-9.])[a-zA-Z]+$", "", part.strip())
        try:
            values.append(float(part))
        except ValueError:
            return text
    return values[0] if len(values) == 1 else values


def _nc_header(path: str):
    text = _ncdump(["-h", path])
    if text is None:
        return None
    dims, variables, section, current = {}, {}, None, None
    for line in text.splitlines():
        s = line.strip()
        if s in ("dimensions:", "variables:"):
            section = s[0]
            continue
        if s.startswith("// global") or s == "}":
            section = None
            continue
        if section == "d":
            m = re.match(r"(\w+) = (?:UNLIMITED ; // \((\d+) currently\)|(\d+) ;)", s)
            if m:
                dims[m.group(1)] = int(m.group(2) or m.group(3))
        elif section == "v":
            m = re.match(r"(\w+) (\w+)(?:\(([^)]*)\))? ;$", s)
            if m:
                current = m.group(2)
                variables[current] = {"dims": [d.strip() for d in (m.group(3) or "").split(",") if d.strip()],
                                      "attrs": {}}
                continue
            m = re.match(r"(\w+):(\w+) = (.*) ;$", s)
            if m and m.group(1) in variables:
                variables[m.group(1)]["attrs"][m.group(2)] = _attr_value(m.group(3))
    return dims, variables


def _nc_values(path: str, variables: dict, dims: dict, names: list[str]) -> dict[str, np.ndarray] | None:
    text = _ncdump(["-v", ",".join(names), path])
    if text is None or "\ndata:\n" not in text:
        return None
    data = text.split("\ndata:\n", 1)[1]
    out = {}
    for m in re.finditer(r"\n (\w+) =\s*(.*?);", "\n" + data, re.S):
        name = m.group(1)
        if name not in names:
            continue
        raw = np.array([math.nan if t.strip() == "_" else float(t) for t in m.group(2).split(",") if t.strip()])
        a = variables[name]["attrs"]
        for key in ("_FillValue", "missing_value"):
            fill = a.get(key)
            for f in (fill if isinstance(fill, list) else [fill]):
                if isinstance(f, float):
                    raw[raw == f] = math.nan
        value = raw * float(a.get("scale_factor", 1.0)) + float(a.get("add_offset", 0.0))
        value[np.abs(value) > 1e30] = math.nan
        out[name] = value.reshape([dims[d] for d in variables[name]["dims"]])
    return out


def _parse_time_units(units: str) -> tuple[float, float] | None:
    """'seconds since 1970-01-01 00:00:00' -> (seconds per unit, epoch of the reference)."""
    m = re.match(r"\s*(\w+) since (\d+)-(\d+)-(\d+)(?:[ T](\d+):(\d+)(?::(\d+(?:\.\d*)?))?)?", units)
    if not m:
        return None
    scale = {"second": 1.0, "seconds": 1.0, "s": 1.0, "minutes": 60.0, "minute": 60.0, "hours": 3600.0,
             "hour": 3600.0, "h": 3600.0, "days": 86400.0, "day": 86400.0}.get(m.group(1).lower())
    if scale is None:
        return None
    ref = datetime.datetime(int(m.group(2)), int(m.group(3)), int(m.group(4)), int(m.group(5) or 0),
                            int(m.group(6) or 0), tzinfo=datetime.timezone.utc)
    return scale, ref.timestamp() + float(m.group(7) or 0.0)


@dataclass
class Forecast:
    """Static fields of the mission's (first) forecast file, on its nodes (nj, ni)."""
    path: str
    lon: np.ndarray
    lat: np.ndarray
    wet: np.ndarray             # 1 water, 0 land (the file's mask)
    h: np.ndarray | None        # bottom depth (m), NaN where unknown
    ice: np.ndarray | None      # sea-ice area fraction (records, nj, ni)
    ice_epochs: np.ndarray | None
    lon0: float
    lat0: float

    def __post_init__(self):
        nj, ni = self.lon.shape
        ok = np.isfinite(self.lon) & np.isfinite(self.lat)
        idx = np.arange(nj * ni).reshape(nj, ni)
        a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
        good = (ok[:-1, :-1] & ok[:-1, 1:] & ok[1:, 1:] & ok[1:, :-1]).ravel()
        tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3)[good], np.stack([a, c, d], -1).reshape(-1, 3)[good]])
        x, y = self.plane(np.where(ok, self.lon, 0.0), np.where(ok, self.lat, 0.0))
        self.tri = matplotlib.tri.Triangulation(x.ravel(), y.ravel(), tris)
        self.finder = self.tri.get_trifinder()
        self.cell_corners = np.stack([a, b, c, d], -1).reshape(-1, 4)[good]  # triangle k is in cell k % cells

    def plane(self, lon, lat):
        """A local plane (degrees of latitude) in which the grid's cells are near their true shape."""
        return (np.asarray(lon) - self.lon0) * math.cos(math.radians(self.lat0)), np.asarray(lat)

    def interp(self, values: np.ndarray, lon, lat) -> np.ndarray:
        """Values on the nodes, linear on the grid's cells (two triangles each); NaN outside the grid."""
        x, y = self.plane(lon, lat)
        f = matplotlib.tri.LinearTriInterpolator(self.tri, np.nan_to_num(values.ravel()), trifinder=self.finder)
        return np.ma.filled(f(x, y).astype(float), math.nan)

    def wet_fraction(self, lon, lat) -> np.ndarray:
        return self.interp(self.wet, lon, lat)

    def depth(self, lon, lat) -> np.ndarray:
        """Bottom depth (m): the wet nodes' h, weights renormalised over them (the planner's rule)."""
        if self.h is None:
            return np.full(np.shape(lon), math.nan)
        wet = self.wet * np.isfinite(self.h)
        m = self.interp(wet, lon, lat)
        hw = self.interp(np.where(wet > 0, self.h, 0.0) * wet, lon, lat)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(m >= 0.5, hw / m, math.nan)

    def cell_min_depth(self, lon, lat) -> np.ndarray:
        """The shallowest bottom among the wet corners of the model cell at each point: the
        depth the planner keeps its bottom margin above (docs/netcdf.md); NaN off the grid."""
        if self.h is None:
            return np.full(np.shape(lon), math.nan)
        x, y = self.plane(lon, lat)
        k = np.asarray(self.finder(x, y))
        corners = self.cell_corners[np.where(k >= 0, k, 0) % len(self.cell_corners)]
        h = np.where((self.wet.ravel() > 0) & np.isfinite(self.h.ravel()), self.h.ravel(), np.inf)[corners]
        out = h.min(axis=-1)
        return np.where((k >= 0) & np.isfinite(out), out, math.nan)

    def ice_at(self, epoch: float) -> np.ndarray | None:
        if self.ice is None or self.ice_epochs is None or len(self.ice_epochs) == 0:
            return None
        e = self.ice_epochs
        if len(e) == 1 or epoch <= e[0]:
            return self.ice[0]
        if epoch >= e[-1]:
            return self.ice[-1]
        k = int(np.searchsorted(e, epoch)) - 1
        f = (epoch - e[k]) / (e[k + 1] - e[k])
        return (1 - f) * self.ice[k] + f * self.ice[k + 1]


def _pick(variables: dict, names: list[str], standard_names: list[str], ndims: tuple[int, ...]) -> str | None:
    for n in names:
        if n in variables and len(variables[n]["dims"]) in ndims:
            return n
    for n, v in variables.items():
        sn = v["attrs"].get("standard_name", "")
        if isinstance(sn, str) and any(sn.startswith(s) for s in standard_names) and len(v["dims"]) in ndims:
            return n
    return None


def read_forecast(path: str, origin: tuple[float, float]) -> Forecast | None:
    """The forecast's coordinates, mask, bottom and sea ice, or None (with a warning) when
    they cannot be read: the plots then show no bottom, and every point without
    current as land."""
    header = _nc_header(path)
    if header is None:
        print(f"plot_mission: warning: cannot read {path} with ncdump (netcdf-bin): "
              f"no sea floor or land mask from the file", file=sys.stderr)
        return None
    dims, variables = header
    lon_name = _pick(variables, ["lon_rho", "longitude", "lon", "nav_lon"], ["longitude"], (1, 2))
    lat_name = _pick(variables, ["lat_rho", "latitude", "lat", "nav_lat"], ["latitude"], (1, 2))
    mask_name = _pick(variables, ["mask_rho", "mask", "land_mask", "landmask", "sea_mask", "tmask"],
                      ["sea_binary_mask", "land_binary_mask"], (2,))
    h_name = _pick(variables, ["h", "bathymetry", "deptho", "bathy"], ["sea_floor_depth"], (2,))
    ice_name = _pick(variables, [], ["sea_ice_area_fraction"], (3,))
    if lon_name is None or lat_name is None:
        return None
    names = [n for n in (lon_name, lat_name, mask_name, h_name, ice_name) if n]
    time_name = None
    if ice_name:
        time_dim = variables[ice_name]["dims"][0]
        time_name = time_dim if time_dim in variables else None
        if time_name:
            names.append(time_name)
    values = _nc_values(path, variables, dims, names)
    if values is None:
        return None
    lon, lat = values[lon_name], values[lat_name]
    if lon.ndim == 1:
        lon, lat = np.meshgrid(lon, lat)
    lon = np.where(lon - origin[0] > 180, lon - 360, np.where(lon - origin[0] < -180, lon + 360, lon))
    if mask_name:
        mask = values[mask_name]
        a = variables[mask_name]["attrs"]
        land_is_one = (a.get("standard_name") == "land_binary_mask" or mask_name in ("land_mask", "landmask")
                       or str(a.get("option_1", "")).lower() == "land"
                       or str(a.get("flag_meanings", "")).lower().startswith("water"))
        wet = np.where(np.isfinite(mask), (mask >= 0.5) != land_is_one, False).astype(float)
    else:
        wet = np.ones(lon.shape)
    h = values.get(h_name) if h_name else None
    ice, epochs = None, None
    if ice_name and time_name:
        ice = values[ice_name]
        units = _parse_time_units(str(variables[time_name]["attrs"].get("units", "")))
        epochs = values[time_name] * units[0] + units[1] if units else None
    try:
        return Forecast(path, lon, lat, wet, h, ice, epochs, origin[0], origin[1])
    except (ValueError, RuntimeError) as e:
        print(f"plot_mission: warning: {path}: cannot triangulate the grid ({e})", file=sys.stderr)
        return None


# --- helpers


def speed_max_in_view(sample: Sample, u, v, view) -> float:
    """The largest current speed of a sample inside the plotted lon/lat box."""
    lon_min, lon_max, lat_min, lat_max = view
    inside = (sample.lon >= lon_min) & (sample.lon <= lon_max) & (sample.lat >= lat_min) & (sample.lat <= lat_max)
    speed = np.where(inside, np.hypot(u, v), np.nan)
    return float(np.nanmax(speed)) if np.isfinite(speed).any() else 0.0


def nice_max(v: float) -> float:
    """A round upper end for a colour scale."""
    return float(matplotlib.ticker.MaxNLocator(8, steps=[1, 2, 2.5, 5, 10]).tick_values(0, v)[-1]) if v > 0 else 1.0


def depth_text(z: float) -> str:
    """A depth for labels: 0, 13.3, 57.5, 104.6, 1000."""
    return f"{z:.0f}" if abs(z - round(z)) < 0.05 else f"{z:.1f}"


def hours(t: float) -> float:
    return t / 3600.0


def haversine_km(lon0, lat0, lon1, lat1):
    p0, p1 = np.radians(lat0), np.radians(lat1)
    a = np.sin((p1 - p0) / 2) ** 2 + np.cos(p0) * np.cos(p1) * np.sin(np.radians(np.asarray(lon1) - lon0) / 2) ** 2
    return 2 * 6371.0088 * np.arcsin(np.sqrt(np.minimum(a, 1.0)))


def leg_points(leg: Leg, step_m: float = 200.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points along a leg (linear in lon/lat): (fraction, lon, lat)."""
    n = max(8, int(math.ceil(leg.length / step_m)) + 1)
    f = np.linspace(0.0, 1.0, n)
    return f, leg.x0 + f * (leg.x1 - leg.x0), leg.y0 + f * (leg.y1 - leg.y0)


def flown_result(result: Result) -> Result:
    """The part of a route that can be flown, as a route of its own."""
    legs = result.flown
    if not legs:
        return result
    return Result(result.mission, result.status, result.depart_time, legs[-1].arrive, legs[-1].arrive - result.depart_time,
                  sum(l.length for l in legs), legs, result.geo, result.profiles, None)


def nice_step(span: float, target: int, steps: list[float]) -> float:
    for s in steps:
        if span / s <= target:
            return s
    return steps[-1]


def geo_view(mission: MissionInfo | None, samples: list[Sample], result: Result) -> tuple[float, float, float, float]:
    if mission is not None and mission.geodetic:
        return mission.region
    s = samples[0]
    lon0 = float(np.nanmax(s.lon[:, 0])), float(np.nanmin(s.lon[:, -1]))
    lat0 = float(np.nanmax(s.lat[0, :])), float(np.nanmin(s.lat[-1, :]))
    return (lon0[0], lon0[1], lat0[0], lat0[1])


def set_geo_axes(ax, view):
    lon_min, lon_max, lat_min, lat_max = view
    ax.set_xlim(lon_min, lon_max)
    ax.set_ylim(lat_min, lat_max)
    ax.set_aspect(1.0 / math.cos(math.radians(0.5 * (lat_min + lat_max))))
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:.4g}°E" if v >= 0 else f"{-v:.4g}°W"))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:.4g}°N"))
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(nbins=7, steps=[1, 2, 2.5, 5, 10]))
    ax.grid(True, color="white", lw=0.5, alpha=0.35, zorder=3)


def east_north(sample: Sample, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frame x/y components -> east/north, by the direction of the frame's x axis at each
    lattice point (from the lattice's lon/lat: the meridian convergence)."""
    dlon = np.gradient(sample.lon, axis=1)
    dlat = np.gradient(sample.lat, axis=1)
    alpha = np.arctan2(dlat, dlon * np.cos(np.radians(sample.lat)))
    return u * np.cos(alpha) - v * np.sin(alpha), u * np.sin(alpha) + v * np.cos(alpha)


class GeoField:
    """One sample of a geodetic mission, prepared for lon/lat axes: land and no-data
    classes, and interpolation onto a regular lon/lat grid for streamlines."""

    def __init__(self, sample: Sample, forecast: Forecast | None, view):
        self.sample = sample
        ny, nx = sample.lon.shape
        idx = np.arange(ny * nx).reshape(ny, nx)
        a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
        tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
        self.tri = matplotlib.tri.Triangulation(sample.lon.ravel(), sample.lat.ravel(), tris)
        self.finder = self.tri.get_trifinder()
        null = ~np.isfinite(sample.u[0])  # land does not change with time (docs/netcdf.md)
        if sample.land is not None:
            # The sample says where the planner sees land: the mask and the cells
            # without data (NaN, as CMEMS and HYCOM mark land); off the forecast's
            # grid a point is outside the data, not land.
            inside = (np.isfinite(forecast.interp(np.ones_like(forecast.wet), sample.lon, sample.lat))
                      if forecast is not None else np.ones(null.shape, dtype=bool))
            self.land = null & sample.land & inside
            self.nodata = null & ~self.land
        elif forecast is not None:
            # Land: no current, inside the grid, in a cell with a land node. Elsewhere
            # a point without current is outside the grid or on nodes without data.
            dry = forecast.interp(1.0 - forecast.wet, sample.lon, sample.lat)
            self.land = null & np.isfinite(dry) & (dry > 1e-6)
            self.nodata = null & ~self.land
        else:
            self.land = null
            self.nodata = np.zeros_like(null)
        self.known_land = forecast is not None or sample.land is not None
        lon_min, lon_max, lat_min, lat_max = view
        cos0 = math.cos(math.radians(0.5 * (lat_min + lat_max)))
        n_lon = 90
        n_lat = max(20, min(200, int(round(n_lon * (lat_max - lat_min) / ((lon_max - lon_min) * cos0)))))
        self.glon = np.linspace(lon_min, lon_max, n_lon)
        self.glat = np.linspace(lat_min, lat_max, n_lat)
        self.GLON, self.GLAT = np.meshgrid(self.glon, self.glat)
        valid = self._interp(np.isfinite(sample.u[0]).astype(float))
        self.gvalid = np.isfinite(valid) & (valid > 0.999)

    def _interp(self, values: np.ndarray) -> np.ndarray:
        f = matplotlib.tri.LinearTriInterpolator(self.tri, np.nan_to_num(values.ravel()), trifinder=self.finder)
        return np.ma.filled(f(self.GLON, self.GLAT).astype(float), math.nan)

    def draw(self, ax, u, v, vmax: float, density: float = 1.0, arrows: bool = True):
        s = self.sample
        e, n = east_north(s, u, v)
        speed = np.ma.masked_invalid(np.hypot(e, n))
        mesh = ax.pcolormesh(s.lon, s.lat, speed, cmap=GEO_SPEED_CMAP, vmin=0.0, vmax=vmax, shading="gouraud",
                             rasterized=True, zorder=1)
        if arrows:
            ge = np.ma.masked_where(~self.gvalid, self._interp(e))
            gn = np.ma.masked_where(~self.gvalid, self._interp(n))
            ax.streamplot(self.glon, self.glat, ge / np.cos(np.radians(self.GLAT)), gn, color="white",
                          linewidth=0.55, density=density, arrowsize=0.75, zorder=2)
        self.draw_land(ax)
        return mesh

    def draw_land(self, ax):
        s = self.sample
        if self.land.any():
            ax.contourf(s.lon, s.lat, self.land.astype(float), levels=[0.5, 1.5], colors=[LAND_COLOUR], zorder=3)
            ax.contour(s.lon, s.lat, self.land.astype(float), levels=[0.5], colors=[COAST_COLOUR], linewidths=0.9,
                       zorder=3)
        if self.nodata.any():
            ax.contourf(s.lon, s.lat, self.nodata.astype(float), levels=[0.5, 1.5], colors="none",
                        hatches=["////"], zorder=3)
            ax.contourf(s.lon, s.lat, self.nodata.astype(float), levels=[0.5, 1.5], colors=["#f2f2f2"], zorder=2.9)

    def legend_patches(self) -> list:
        out = []
        if self.land.any():
            out.append(Patch(fc=LAND_COLOUR, ec=COAST_COLOUR, label="land" if self.known_land else "land / no data"))
        if self.nodata.any():
            out.append(Patch(fc="#f2f2f2", ec="#909090", hatch="////", label="outside the forecast / no data"))
        return out


def draw_ice(ax, forecast: Forecast | None, epoch: float, view) -> bool:
    """The 15 % sea-ice edge at that time, when the forecast has ice in view."""
    if forecast is None:
        return False
    ice = forecast.ice_at(epoch)
    if ice is None:
        return False
    lon_min, lon_max, lat_min, lat_max = view
    inside = (forecast.lon >= lon_min) & (forecast.lon <= lon_max) & (forecast.lat >= lat_min) & (forecast.lat <= lat_max)
    ice = np.where(forecast.wet > 0, ice, 0.0)
    if not np.nanmax(np.where(inside, ice, 0.0)) >= 0.15:
        return False
    tri = matplotlib.tri.Triangulation(forecast.lon.ravel(), forecast.lat.ravel(), forecast.tri.triangles)
    ax.tricontourf(tri, np.nan_to_num(ice.ravel()), levels=[0.15, 1.01], colors=["white"], alpha=0.55, zorder=2.5)
    ax.tricontour(tri, np.nan_to_num(ice.ravel()), levels=[0.15], colors=["#e0f3ff"], linewidths=1.6, zorder=2.6)
    return True


def scale_bar(ax, view):
    """A distance bar in the lower right corner."""
    lon_min, lon_max, lat_min, lat_max = view
    lat = lat_min + 0.06 * (lat_max - lat_min)
    width_km = float(haversine_km(lon_min, lat, lon_max, lat))
    km = max([s for s in (0.5, 1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000) if s <= width_km / 4] or [0.5])
    dlon = km / (111.195 * math.cos(math.radians(lat)))
    x1 = lon_max - 0.05 * (lon_max - lon_min)
    ax.plot([x1 - dlon, x1], [lat, lat], color="black", lw=3.0, solid_capstyle="butt", zorder=10,
            path_effects=[pe.Stroke(linewidth=5.0, foreground="white"), pe.Normal()])
    ax.text(x1 - dlon / 2, lat + 0.012 * (lat_max - lat_min), f"{km:g} km", ha="center", va="bottom", fontsize=9,
            zorder=10, path_effects=[pe.Stroke(linewidth=2.5, foreground="white"), pe.Normal()])


def geo_list_samples(result: Result, snapshots: int, snapshot_band: str, straight: Result | None,
                     lattice: tuple[int, int]) -> list[tuple[str, list[float], str, int, int]]:
    nx, ny = lattice
    times = snapshot_times(result, snapshots)
    wanted = [(SNAP_SURFACE_FILE, times, "0:0", nx, ny)]
    if snapshot_band == "leg":
        bands: dict[tuple[float, float], list[float]] = {}
        for t in times:
            bands.setdefault(leg_at(result, t).band, []).append(t)
        for band, ts in bands.items():
            if band != (0.0, 0.0):
                wanted.append((band_file(band).replace("fig6_", "snapshots_"), ts, band_arg(band), nx, ny))
    if straight is not None:
        wanted.append((STRAIGHT_FILE, [straight_background_time(result)], band_arg(main_band(result)), nx, ny))
    return wanted


def main_band(result: Result) -> tuple[float, float]:
    """The band the route spends most time on."""
    spent: dict[tuple[float, float], float] = {}
    for l in result.legs:
        spent[l.band] = spent.get(l.band, 0.0) + (l.arrive - l.depart)
    return max(spent.items(), key=lambda kv: kv[1])[0]


def straight_background_time(result: Result) -> float:
    return 0.5 * (result.depart_time + result.arrival_time)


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


def geo_snapshots(result: Result, samples: list[Sample], forecast: Forecast | None, mission: MissionInfo | None,
                  count: int, prefer: str, path: str, dpi: int):
    view = geo_view(mission, samples, result)
    fields: dict[str, GeoField] = {}
    panels = []
    for t, leg, s, u, v in snapshot_panels(result, samples, count, prefer, unit=" s"):
        if s.path not in fields:
            fields[s.path] = GeoField(s, forecast, view)
        panels.append((t, leg, fields[s.path], u, v))
    vmax = nice_max(max(speed_max_in_view(gf.sample, u, v, view) for _, _, gf, u, v in panels))

    lon_min, lon_max, lat_min, lat_max = view
    ratio = (lat_max - lat_min) / ((lon_max - lon_min) * math.cos(math.radians(0.5 * (lat_min + lat_max))))
    cols = 1 if len(panels) == 1 else 2 if ratio < 0.85 or len(panels) in (2, 4) else 3
    rows = math.ceil(len(panels) / cols)
    width = 6.4 if cols < 3 else 5.0
    panel_h = (width - 1.0) * ratio + 0.8
    fig = plt.figure(figsize=(width * cols + 1.4, panel_h * rows + 2.4), constrained_layout=True)
    grid = fig.add_gridspec(rows + 1, cols, height_ratios=[panel_h] * rows + [0.9])
    axes = np.empty((rows, cols), dtype=object)
    for r in range(rows):
        for c in range(cols):
            axes[r, c] = fig.add_subplot(grid[r, c], sharex=axes[0, 0] if r or c else None,
                                         sharey=axes[0, 0] if r or c else None)
    legend_ax = fig.add_subplot(grid[rows, :])
    legend_ax.axis("off")
    mesh = None
    ice_shown = False
    for ax, (t, leg, gf, u, v) in zip(axes.flat, panels):
        mesh = gf.draw(ax, u, v, vmax, density=1.0)
        if result.geo is not None:
            ice_shown |= draw_ice(ax, forecast, result.geo.start_epoch + t, view)
        draw_route(ax, result, t)
        mark_ends(ax, result)
        set_geo_axes(ax, view)
        nominal = result.profiles[leg.profile] if 0 <= leg.profile < len(result.profiles) else leg.band
        clipped = f" (bottom-clipped from {depth_text(nominal[1])})" if leg.dive_to < nominal[1] - 1e-6 else ""
        field = "" if same_band(gf.sample.band, leg.band) else f"; field: {band_text(gf.sample.band)}"
        utc = result.geo.utc(t) + " UTC" if result.geo else f"t = {t:g} s"
        ax.set_title(f"{utc}   (+{hours(t - result.depart_time):.1f} h)\n"
                     f"profile {leg.profile}: {depth_text(leg.climb_to)}–{depth_text(leg.dive_to)} m{clipped}{field}", fontsize=10.5)
    scale_bar(axes.flat[0], view)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    handles = legend_handles(True) + next(iter(fields.values())).legend_patches()
    if ice_shown:
        handles.append(Patch(fc="#ffffff", ec="#9ecae1", label="sea ice > 15 %"))
    handles.append(Line2D([], [], color="white", lw=0.8, label="streamlines of the current"))
    legend_ax.legend(handles=handles, loc="center", ncol=min(len(handles), 5), fontsize=9.5,
                     facecolor="#d9d9d9", framealpha=1.0)
    cbar = fig.colorbar(mesh, ax=list(axes.flat), shrink=0.6, pad=0.015)
    cbar.set_label("current speed (m/s), averaged over the field's depth band")
    where = ("the current averaged over the yo-yo band of the leg the vehicle is on"
             if prefer == "leg" else "the surface current")
    start = result.geo.utc(result.depart_time) + " UTC" if result.geo else ""
    fig.suptitle(f"Route through the forecast current — {result.mission}: departs {start}\n"
                 f"travel time {hours(result.travel_time):.1f} h, distance {result.distance / 1000:.1f} km, "
                 f"{len(result.legs)} legs; each panel shows {where}", fontsize=12.5)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def unflyable_straight(result: Result, reason: str) -> Result:
    """The straight line start-goal when `auvplan evaluate --straight` refused it (exit 2,
    e.g. a waypoint on land): one leg that cannot be flown, with the reason."""
    (x0, y0), (x1, y1) = result.start, result.goal
    length = float(haversine_km(x0, y0, x1, y1)) * 1000.0 if result.geo is not None else math.hypot(x1 - x0, y1 - y0)
    leg = Leg(x0, y0, x1, y1, result.depart_time, math.inf, -1, 0.0, 0.0, length)
    return Result(result.mission, "no_route", result.depart_time, math.inf, math.inf, length, [leg], result.geo,
                  result.profiles, 0, reason)


def flown_end(r: Result) -> float:
    """The time the flown part of a route ends."""
    return r.flown[-1].arrive if r.flown else r.depart_time


def route_label(name: str, r: Result, geodetic: bool) -> str:
    if r.note:
        return f"{name}: cannot be flown\n({r.note})"
    if r.feasible:
        if geodetic:
            return (f"{name}: {hours(r.travel_time):.1f} h  ({r.distance / 1000:.1f} km, {len(r.legs)} legs, "
                    f"arrives {r.geo.utc(r.arrival_time)} UTC)" if r.geo else f"{name}: {hours(r.travel_time):.1f} h")
        return f"{name}: travel time {r.travel_time:.3f}  (distance {r.distance:.3f}, {len(r.legs)} legs)"
    i = r.infeasible_leg
    if geodetic:
        why = (f"reached after {hours(r.legs[i].depart - r.depart_time):.1f} h; "
               f"current too strong, land, or past the forecast")
    else:
        why = f"reached at t = {r.legs[i].depart:.2f}; the current there is faster than the vehicle"
    return f"{name}: infeasible — leg {i + 1} of {len(r.legs)} cannot be flown\n({why})"


def progress(r: Result, goal: tuple[float, float], geodetic: bool) -> tuple[np.ndarray, np.ndarray]:
    """Time and remaining straight distance to the goal along a route's flown part."""
    if not r.flown:
        (x, y) = r.start
        d = haversine_km(x, y, goal[0], goal[1]) if geodetic else math.hypot(x - goal[0], y - goal[1])
        return np.array([r.depart_time]), np.array([float(d)])
    ts, ds = [], []
    for leg in r.flown:
        f = np.linspace(0.0, 1.0, 12)
        x = leg.x0 + f * (leg.x1 - leg.x0)
        y = leg.y0 + f * (leg.y1 - leg.y0)
        ts.append(leg.depart + f * (leg.arrive - leg.depart))
        ds.append(haversine_km(x, y, goal[0], goal[1]) if geodetic else np.hypot(x - goal[0], y - goal[1]))
    return np.concatenate(ts), np.concatenate(ds)


def label_side(result: Result, geodetic: bool) -> tuple[float, float]:
    """Unit normal (x, y) of the start-goal line (in the plot's proportions) on the side
    where the route mostly lies; the straight line's labels go on the other side."""
    (x0, y0), (x1, y1) = result.start, result.goal
    k = math.cos(math.radians(0.5 * (y0 + y1))) if geodetic else 1.0
    dx, dy = (x1 - x0) * k, y1 - y0
    norm = math.hypot(dx, dy) or 1.0
    nx, ny = -dy / norm, dx / norm
    cross = sum(((l.x1 - x0) * k) * dy - (l.y1 - y0) * dx for l in result.legs)
    return (nx, ny) if cross <= 0 else (-nx, -ny)


def time_marks(ax, r: Result, step: float, colour: str, geodetic: bool, side: tuple[float, float]):
    if not r.flown:
        return
    flown = flown_result(r)
    end = flown.legs[-1].arrive
    k = 1
    ha = "left" if side[0] > 0.3 else "right" if side[0] < -0.3 else "center"
    va = "bottom" if side[1] > 0.3 else "top" if side[1] < -0.3 else "center"
    while r.depart_time + k * step < end - 0.3 * step:  # none right at the goal
        t = r.depart_time + k * step
        x, y = position_at(flown, t)
        ax.plot(x, y, marker="o", ms=6, mfc=colour, mec="black", mew=1.0, ls="none", zorder=7)
        text = f"{hours(k * step):g} h" if geodetic else f"{k * step:g}"
        ax.annotate(text, (x, y), xytext=(7 * side[0], 7 * side[1]), textcoords="offset points",
                    fontsize=8.5, color="black", zorder=8, ha=ha, va=va,
                    path_effects=[pe.Stroke(linewidth=2.6, foreground="white"), pe.Normal()])
        k += 1


def draw_path(ax, r: Result, colour: str, lw: float, ls="-", zorder=5):
    flown = r.flown
    xs = [r.legs[0].x0] + [l.x1 for l in flown]
    ys = [r.legs[0].y0] + [l.y1 for l in flown]
    ax.plot(xs, ys, color=colour, lw=lw, ls=ls, zorder=zorder, solid_capstyle="round",
            path_effects=[pe.Stroke(linewidth=lw + 2.2, foreground="black"), pe.Normal()])
    if not r.feasible:
        rest = r.legs[len(flown):]
        ax.plot([rest[0].x0] + [l.x1 for l in rest], [rest[0].y0] + [l.y1 for l in rest], color=colour, lw=1.2,
                ls=(0, (2, 2)), zorder=zorder - 0.5, alpha=0.9)
        if not r.note:  # refused as a whole: no point of failure
            ax.plot(rest[0].x0, rest[0].y0, marker="X", ms=13, mfc=colour, mec="black", mew=1.2, ls="none", zorder=9)


def fig_versus_straight(result: Result, straight: Result, background: Sample | None, forecast: Forecast | None,
                        mission: MissionInfo | None, path: str, dpi: int):
    geodetic = result.geo is not None
    # The map cell's width follows the map's aspect (height / width), so that it fills its cell.
    if geodetic:
        view = geo_view(mission, [background] if background is not None else [], result)
        ratio = (view[3] - view[2]) / ((view[1] - view[0]) * math.cos(math.radians(0.5 * (view[2] + view[3]))))
    elif background is not None:
        ratio = (background.y[-1] - background.y[0]) / (background.x[-1] - background.x[0])
    else:
        ratio = 1.0
    main_h = 6.8
    map_w = min(11.0, max(5.0, (main_h - 2.3) / ratio + 1.3))
    fig = plt.figure(figsize=(map_w + 7.2, main_h + 1.5), constrained_layout=True)
    grid = fig.add_gridspec(2, 2, width_ratios=[map_w, 7.2], height_ratios=[main_h, 1.5])
    ax = fig.add_subplot(grid[0, 0])
    ax_p = fig.add_subplot(grid[0, 1])
    legend_ax = fig.add_subplot(grid[1, :])
    legend_ax.axis("off")
    mesh = None
    patches = []
    if background is not None:
        u, v, tb = background.at(straight_background_time(result))
        vmax = nice_max(speed_max_in_view(background, u, v, view) if geodetic else float(np.nanmax(np.hypot(u, v))))
        if geodetic:
            gf = GeoField(background, forecast, view)
            mesh = gf.draw(ax, u, v, vmax, density=1.2)
            set_geo_axes(ax, view)
            scale_bar(ax, view)
            patches = gf.legend_patches()
            when = f"{result.geo.utc(tb)} UTC (+{hours(tb):.1f} h, mid-route)"
        else:
            mesh = draw_field(ax, background, u, v, vmax, density=1.2)
            ax.set_xlabel("x (dimensionless)")
            ax.set_ylabel("y (dimensionless)")
            when = f"t = {tb:.2f} (mid-route)"
        cbar = fig.colorbar(mesh, ax=ax, location="bottom", shrink=0.85, pad=0.01, aspect=35)
        cbar.set_label(f"current speed ({'m/s' if geodetic else 'dimensionless'}), {band_text(background.band)}")
        ax.set_title(f"current at {when}", fontsize=11)
    draw_path(ax, result, OPTIMAL_COLOUR, 4.2, zorder=5)
    draw_path(ax, straight, STRAIGHT_COLOUR, 1.9, zorder=6)  # on top: where they overlap both show
    span = max(flown_end(result), flown_end(straight)) - result.depart_time
    step = nice_step(span / 3600, 8, [1, 2, 3, 6, 12, 24, 48]) * 3600 if geodetic else \
        nice_step(span, 8, [0.5, 1, 2, 2.5, 5, 10, 20, 50])
    side = label_side(result, geodetic)
    time_marks(ax, result, step, "white", geodetic, side)  # white on the red route
    time_marks(ax, straight, step, STRAIGHT_COLOUR, geodetic, (-side[0], -side[1]))
    mark_ends(ax, result)
    opt_label = route_label("time-optimal route", result, geodetic)
    str_label = route_label("straight line", straight, geodetic)
    handles = [Line2D([], [], color=OPTIMAL_COLOUR, lw=4.2, label=opt_label),
               Line2D([], [], color=STRAIGHT_COLOUR, lw=1.9, label=str_label)]
    if not straight.feasible and not straight.note:
        handles.append(Line2D([], [], marker="X", ms=10, mfc=STRAIGHT_COLOUR, mec="black", ls="none",
                              label="where the straight line fails"))
    handles.append(Line2D([], [], marker="o", ms=6, mfc="white", mec="black", ls="none",
                          label=f"position every {hours(step):g} h" if geodetic else
                          f"position every {step:g} time units"))
    handles += legend_handles(False)[:2] + patches
    legend_ax.legend(handles=handles, loc="center", fontsize=10, ncol=2, framealpha=0.95)

    # Progress: straight distance left to the goal against time.
    unit_t = 3600.0 if geodetic else 1.0
    for r, colour, name in ((result, OPTIMAL_COLOUR, "time-optimal route"), (straight, STRAIGHT_COLOUR, "straight line")):
        t, d = progress(r, result.goal, geodetic)
        ax_p.plot((t - result.depart_time) / unit_t, d, color=colour, lw=3.4 if r is result else 1.9, label=name,
                  zorder=3 if r is result else 4)
        if r.feasible:
            ax_p.plot((r.arrival_time - result.depart_time) / unit_t, 0.0, marker="o", ms=7, mfc=colour,
                      mec="black", ls="none")
            ax_p.annotate(f"{(r.arrival_time - result.depart_time) / unit_t:.1f}" + (" h" if geodetic else ""),
                          ((r.arrival_time - result.depart_time) / unit_t, 0.0), xytext=(0, 9),
                          textcoords="offset points", ha="center", fontsize=10, color=colour, fontweight="bold")
        elif not r.note:
            ax_p.plot((t[-1] - result.depart_time) / unit_t, d[-1], marker="X", ms=11, mfc=colour, mec="black",
                      ls="none")
            ax_p.annotate("infeasible from here", ((t[-1] - result.depart_time) / unit_t, d[-1]), xytext=(8, 4),
                          textcoords="offset points", fontsize=9.5, color=colour)
    ax_p.set_xlabel("time since departure (h)" if geodetic else "time since departure (dimensionless)")
    ax_p.set_ylabel("straight distance left to the goal (km)" if geodetic else "distance left to the goal")
    ax_p.set_ylim(bottom=0.0)
    ax_p.grid(True, alpha=0.4)
    ax_p.legend(loc="upper right", fontsize=10)
    text = "progress towards the goal"
    if result.feasible and straight.feasible:
        gain = straight.travel_time - result.travel_time
        text += (f": the optimal route is {hours(gain):.1f} h ({100 * gain / straight.travel_time:.0f} %) faster"
                 if geodetic else f": the optimal route is {gain:.3f} ({100 * gain / straight.travel_time:.0f} %) faster")
        if gain < 0:
            text = "the straight line is faster here: the grid route may only\nturn to its 8-48 headings at its vertices"
    elif result.feasible:
        text += ":\nthe straight line cannot be flown, the optimal route can"
    ax_p.set_title(text, fontsize=11)
    ends = [flown_end(r) - result.depart_time for r in (result, straight)]
    ax_p.set_xlim(0.0, 1.1 * max(ends) / unit_t)
    fig.suptitle(f"Time-optimal route against the straight line — {result.mission}", fontsize=13)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def geo_dive_profiles(result: Result, forecast: Forecast | None, mission: MissionInfo | None, path: str, dpi: int):
    legs = result.legs
    km = np.concatenate([[0.0], np.cumsum([l.length for l in legs])]) / 1000.0
    t_h = np.array([hours(legs[0].depart - result.depart_time)] + [hours(l.arrive - result.depart_time) for l in legs])
    z_max = mission.z_max if mission is not None and mission.z_max is not None else max(
        [p[1] for p in result.profiles] + [l.dive_to for l in legs])
    margin = mission.bottom_margin if mission is not None else 0.0
    speed = mission.speed if mission is not None else math.nan

    # Water depth along the route, from the forecast file's bottom (h).
    s_floor, floor, cell_floor = [], [], []
    if forecast is not None and forecast.h is not None:
        for i, leg in enumerate(legs):
            f, lon, lat = leg_points(leg, step_m=50.0)
            s_floor.append(km[i] + f * (km[i + 1] - km[i]))
            floor.append(forecast.depth(lon, lat))
            cell_floor.append(forecast.cell_min_depth(lon, lat))
        s_floor, floor, cell_floor = np.concatenate(s_floor), np.concatenate(floor), np.concatenate(cell_floor)
    has_floor = len(floor) > 0 and np.isfinite(floor).any()
    deepest_band = max(max(l.dive_to for l in legs), max((result.profiles[l.profile][1] for l in legs
                                                          if 0 <= l.profile < len(result.profiles)), default=0))
    y_bottom = max(1.12 * min(z_max, max(deepest_band, 1.0)), 1.12 * deepest_band)
    if has_floor:
        shallowest = float(np.nanmin(floor))
        if np.nanmax(floor) <= 3.0 * z_max:  # show the whole water column
            y_bottom = max(y_bottom, 1.06 * float(np.nanmax(floor)))
        else:
            y_bottom = max(y_bottom, min(1.06 * float(np.nanmax(floor)), 1.35 * z_max))

    fig, (ax_g, ax) = plt.subplots(2, 1, figsize=(13.0, 8.6), sharex=True, constrained_layout=True,
                                   gridspec_kw={"height_ratios": [1, 3.3]})

    # Top: ground speed of each leg against the speed through the water.
    for i, leg in enumerate(legs):
        g = leg.ground_speed
        colour = "#2e8b57" if not math.isfinite(speed) or g >= speed else "#c0392b"
        ax_g.fill_between([km[i], km[i + 1]], 0, g, color=colour, alpha=0.35, lw=0, step=None)
        ax_g.plot([km[i], km[i + 1]], [g, g], color=colour, lw=2.0)
    if math.isfinite(speed):
        ax_g.axhline(speed, color="black", lw=1.0, ls="--")
        ax_g.text(0.005, speed, f" speed through the water {speed:g} m/s", transform=ax_g.get_yaxis_transform(),
                  va="bottom", fontsize=9)
    gmax = max([l.ground_speed for l in legs if math.isfinite(l.ground_speed)] + [speed if math.isfinite(speed) else 0])
    ax_g.set_ylim(0, 1.25 * gmax if gmax > 0 else 1)
    ax_g.set_ylabel("ground speed\n(m/s)")
    ax_g.text(0.995, 0.95, "green: the current helps, red: it hinders", transform=ax_g.transAxes, ha="right",
              va="top", fontsize=9, bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8))
    time_axis = ax_g.secondary_xaxis("top", functions=(lambda d: np.interp(d, km, t_h),
                                                       lambda t: np.interp(t, t_h, km)))
    time_axis.set_xlabel("hours since departure" + (f" ({result.geo.utc(result.depart_time)} UTC)" if result.geo else ""))
    ticks = matplotlib.ticker.MaxNLocator(nbins=12, steps=[1, 2, 3, 6, 10]).tick_values(t_h[0], t_h[-1])
    time_axis.set_xticks([t for t in ticks if t_h[0] - 1e-9 <= t <= t_h[-1] + 1e-9])

    # Bottom: the bands, the part cut off by the bottom, and the sea floor.
    for i in range(1, len(legs)):
        ax.axvline(km[i], color="#c8c8c8", lw=0.8, zorder=1)
    any_clip = False
    for i, leg in enumerate(legs):
        s0, s1 = km[i], km[i + 1]
        nominal = result.profiles[leg.profile] if 0 <= leg.profile < len(result.profiles) else leg.band
        if leg.dive_to < nominal[1] - 1e-6:
            any_clip = True
            ax.fill_between([s0, s1], leg.dive_to, nominal[1], facecolor="none", edgecolor=BAND_EDGE, hatch="///",
                            lw=0, alpha=0.45, zorder=2)
            ax.plot([s0, s1], [nominal[1]] * 2, color=BAND_EDGE, lw=1.0, ls=":", zorder=3)
        ax.fill_between([s0, s1], leg.climb_to, leg.dive_to, color=BAND_FILL, lw=0, zorder=2)
        ax.plot([s0, s1], [leg.climb_to] * 2, color=BAND_EDGE, lw=2.2, zorder=3)
        ax.plot([s0, s1], [leg.dive_to] * 2, color=BAND_EDGE, lw=2.2, zorder=3)
    for i in range(1, len(legs)):
        for a, b in ((legs[i - 1].climb_to, legs[i].climb_to), (legs[i - 1].dive_to, legs[i].dive_to)):
            if a != b:
                ax.plot([km[i]] * 2, [a, b], color=BAND_EDGE, lw=2.2, zorder=3)
    if has_floor:
        ax.fill_between(s_floor, floor, y_bottom * 1.5, color=FLOOR_COLOUR, lw=0, zorder=4)
        ax.plot(s_floor, floor, color=FLOOR_EDGE, lw=1.6, zorder=5)
        ax.plot(s_floor, cell_floor - margin, color=FLOOR_EDGE, lw=1.1, ls="--", zorder=5)
        if np.nanmin(floor) > y_bottom:
            ax.text(0.5, 0.02, f"sea floor below the axis: {np.nanmin(floor):.0f}–{np.nanmax(floor):.0f} m",
                    transform=ax.transAxes, ha="center", va="bottom", fontsize=10, color=FLOOR_EDGE)
    # One label per run of legs on the same profile.
    i = 0
    while i < len(legs):
        j = i
        while j + 1 < len(legs) and legs[j + 1].band == legs[i].band and legs[j + 1].profile == legs[i].profile:
            j += 1
        leg = legs[i]
        wide = km[j + 1] - km[i] >= 0.11 * km[-1]
        count = j - i + 1
        text = (f"profile {leg.profile}\n{depth_text(leg.climb_to)}–{depth_text(leg.dive_to)} m\n"
                f"{count} leg{'s' if count > 1 else ''}"
                if wide else f"{leg.profile}")
        ax.text(0.5 * (km[i] + km[j + 1]), 0.5 * (leg.climb_to + leg.dive_to), text, ha="center", va="center",
                fontsize=9.5 if wide else 8.5, zorder=6,
                bbox=dict(boxstyle="round,pad=0.25", fc="white", ec=BAND_EDGE, alpha=0.92))
        i = j + 1
    ax.set_ylim(y_bottom, 0.0)
    ax.set_xlim(0.0, km[-1])
    ax.set_xlabel("distance along the route (km)")
    ax.set_ylabel("depth (m)")
    handles = [Patch(color=BAND_FILL, label="yo-yo band flown: climb-to … dive-to")]
    if any_clip:
        handles.append(Patch(fc="none", ec=BAND_EDGE, hatch="///", alpha=0.6,
                             label="part of the profile cut off by the bottom (dotted: its nominal dive-to)"))
    if has_floor:
        handles.append(Patch(fc=FLOOR_COLOUR, ec=FLOOR_EDGE, label=f"sea floor ({os.path.basename(forecast.path)}: h)"))
        handles.append(Line2D([], [], color=FLOOR_EDGE, lw=1.1, ls="--",
                              label=f"deepest allowed dive: {margin:g} m (bottom margin) above the shallowest\n"
                                    f"model node of the grid cell (the planner's rule)"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=9.5,
              frameon=False)
    floor_text = f", water {shallowest:.0f}–{np.nanmax(floor):.0f} m deep along it" if has_floor else ""
    fig.suptitle(f"Dive profile per leg — {result.mission} ({len(legs)} legs, {km[-1]:.1f} km, "
                 f"{hours(result.travel_time):.1f} h{floor_text})", fontsize=13)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


# --------------------------------------------------------------------------- main


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog="See the module docstring (head of this file) for the workflow.")
    p.add_argument("--result", required=True, help="result XML of `auvplan plan -o`")
    p.add_argument("--mission", help="the mission XML: region, vehicle, forecast file (sea floor, land, ice)")
    p.add_argument("--straight", help="result XML of `auvplan evaluate MISSION --straight -o` (may be infeasible)")
    p.add_argument("--fields-dir", help="folder with the samples --list-samples names")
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

    if geodetic:
        wanted = geo_list_samples(result, a.snapshots, a.snapshot_band, straight, lattice_for(mission))
    else:
        wanted = list_samples(result, wind, a.snapshots, a.snapshot_band)
        if straight is not None:
            wanted.append((STRAIGHT_FILE, [straight_background_time(result)], band_arg(main_band(result))))
    if a.list_samples:
        for name, times, band, *lattice in wanted:
            print(name, times_arg(times), band, *lattice)
        return 0

    if not a.out_dir:
        p.error("--out-dir is needed (or --list-samples)")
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

    os.makedirs(a.out_dir, exist_ok=True)
    plt.rcParams.update({"font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11})
    written = []
    if geodetic:
        forecast = None
        if mission is not None and mission.files:
            forecast = read_forecast(mission.files[0], (result.geo.origin_lon, result.geo.origin_lat))
        samples = [read_sample(s) for s in snapshot_paths]
        if any(s.lon is None for s in samples):
            sys.exit("plot_mission: the field samples have no lon/lat: they are not of this (geodetic) mission")
        out = os.path.join(a.out_dir, "route_snapshots.png")
        geo_snapshots(result, samples, forecast, mission, a.snapshots, a.snapshot_band, out, a.dpi)
        written.append(out)
        if straight is not None:
            out = os.path.join(a.out_dir, "route_vs_straight.png")
            background = read_sample(straight_path) if straight_path else samples[0]
            fig_versus_straight(result, straight, background, forecast, mission, out, a.dpi)
            written.append(out)
        out = os.path.join(a.out_dir, "dive_profiles.png")
        geo_dive_profiles(result, forecast, mission, out, a.dpi)
        written.append(out)
    else:
        out = os.path.join(a.out_dir, "fig5_surface_current.png")
        fig5(result, read_sample(surface_path), wind, out, a.dpi)
        written.append(out)
        out = os.path.join(a.out_dir, "fig6_route_snapshots.png")
        fig6(result, [read_sample(s) for s in snapshot_paths], wind, a.snapshots, a.snapshot_band, out, a.dpi)
        written.append(out)
        out = os.path.join(a.out_dir, "fig7_dive_profiles.png")
        fig7(result, wind, a.z_surface, a.z_max, out, a.dpi)
        written.append(out)
        if straight is not None:
            out = os.path.join(a.out_dir, "route_vs_straight.png")
            background = read_sample(straight_path) if straight_path else None
            fig_versus_straight(result, straight, background, None, mission, out, a.dpi)
            written.append(out)
    for w in written:
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
