"""The route against the straight line start-goal: map, time marks, and the distance
left to the goal over time (route_vs_straight.png)."""
from __future__ import annotations

import math

import matplotlib.patheffects as pe
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .forecast import Forecast, MissionInfo
from .geomap import GeoField, geo_view, scale_bar, set_geo_axes
from .model import Result, Sample, band_text, flown_end, flown_result, haversine_km, hours, position_at, straight_background_time
from .style import finish, OPTIMAL_COLOUR, STRAIGHT_COLOUR, draw_field, legend_handles, mark_ends, nice_max, nice_step, speed_max_in_view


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
                        mission: MissionInfo | None, path: str | None = None, dpi: int = 130):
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
    return finish(fig, path, dpi)
