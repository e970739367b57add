"""The route map over the current: snapshots at times spread over the mission
(the paper's Fig. 6, and route_snapshots.png of geodetic missions)."""
from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .forecast import Forecast, MissionInfo
from .geomap import GeoField, draw_ice, geo_view, scale_bar, set_geo_axes
from .model import Result, Sample, Wind, band_text, depth_text, hours, same_band
from .samples import snapshot_panels
from .style import finish, draw_field, draw_route, legend_handles, mark_ends, nice_max, speed_max_in_view


def fig6(result: Result, samples: list[Sample], wind: Wind, count: int, prefer: str, path: str | None = None, dpi: int = 130):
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
    return finish(fig, path, dpi)


def geo_snapshots(result: Result, samples: list[Sample], forecast: Forecast | None, mission: MissionInfo | None,
                  count: int, prefer: str, path: str | None = None, dpi: int = 130):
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
    return finish(fig, path, dpi)
