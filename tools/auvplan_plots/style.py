"""Colours and the drawing pieces the figures share: field, route, start, goal, vehicle."""
from __future__ import annotations

import matplotlib
import matplotlib.ticker
import matplotlib.patheffects as pe
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .model import Result, Sample, position_at, route_split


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


LAND_COLOUR = "#bdbdbd"


COAST_COLOUR = "#3a3a3a"


FLOOR_COLOUR = "#b8956a"


FLOOR_EDGE = "#6b4f2a"


STRAIGHT_COLOUR = "#ff7f0e"


OPTIMAL_COLOUR = ROUTE_DONE


GEO_SPEED_CMAP = "viridis"


def speed_max_in_view(sample: Sample, u, v, view) -> float:
    """The largest current speed of a sample inside the plotted lon/lat box."""
    lon_min, lon_max, lat_min, lat_max = view
    inside = (sample.lon >= lon_min) & (sample.lon <= lon_max) & (sample.lat >= lat_min) & (sample.lat <= lat_max)
    speed = np.where(inside, np.hypot(u, v), np.nan)
    return float(np.nanmax(speed)) if np.isfinite(speed).any() else 0.0


def nice_max(v: float) -> float:
    """A round upper end for a colour scale."""
    return float(matplotlib.ticker.MaxNLocator(8, steps=[1, 2, 2.5, 5, 10]).tick_values(0, v)[-1]) if v > 0 else 1.0


def nice_step(span: float, target: int, steps: list[float]) -> float:
    for s in steps:
        if span / s <= target:
            return s
    return steps[-1]


def finish(fig, path: str | None, dpi: int):
    """Writes the figure to `path` (PNG) when given and closes it in pyplot; returns it
    (its axes and artists stay readable, for tests and notebooks)."""
    if path:
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
    return fig
