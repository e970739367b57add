"""The guided flight over the planned path: what a Slocum will fly (guided.png).

Its data is the JSON document of a guided flight: auvplan.evaluate(..., guidance="slocum")
or auvplan.plan of a mission with <guidance> (Result.to_dict(), the CLI's --json):
"legs" are drawn as the planned path, "guidance.waypoints" as the list the glider is
given, "track" as where it really goes (positions at each surfacing and dive, joined
by straight lines: between them it is underwater), each surfacing's dead-reckoned
position joined to its fix.
"""
from __future__ import annotations

import math
import sys

import matplotlib.pyplot as plt
import numpy as np

from .style import finish


def guided_track(guided: dict, path: str | None = None, sample=None, title: str | None = None, dpi: int = 120):
    """The figure of a guided flight document (a dict, or an auvplan.Result). `sample`
    adds the current as arrows (its first time): an xarray Dataset of auvplan.sample
    or the dict of an `auvplan sample` JSON file."""
    if hasattr(guided, "to_dict"):
        guided = guided.to_dict()
    g = guided.get("guidance")
    if g is None:
        sys.exit("plot_guided: the document has no 'guidance' (evaluate with guidance=\"slocum\")")
    geodetic = "frame_origin" in guided
    fig, ax = plt.subplots(figsize=(8, 6.5))
    if sample is not None:
        if hasattr(sample, "data_vars"):  # auvplan.sample's Dataset
            lonlat = geodetic and "lon" in sample.coords
            xs = np.asarray(sample["lon" if lonlat else "x"].values, dtype=float)
            ys = np.asarray(sample["lat" if lonlat else "y"].values, dtype=float)
            u = np.asarray(sample["u"].values[0], dtype=float).ravel()
            v = np.asarray(sample["v"].values[0], dtype=float).ravel()
        else:
            xs = np.array(sample["lon"] if geodetic and "lon" in sample else sample["x"], dtype=float)
            ys = np.array(sample["lat"] if geodetic and "lat" in sample else sample["y"], dtype=float)
            u = np.array([np.nan if a is None else a for a in sample["u"][0]], dtype=float)
            v = np.array([np.nan if a is None else a for a in sample["v"][0]], dtype=float)
        if xs.size != u.size:  # 1-D axes
            xs, ys = np.meshgrid(xs, ys)
        step = max(1, int(math.sqrt(u.size / 600)))
        ax.quiver(xs.ravel()[::step], ys.ravel()[::step], u[::step], v[::step], color="0.6", width=0.002,
                  label="current")
    path_points = [guided["legs"][0]["from"]] + [leg["to"] for leg in guided["legs"]]
    px, py = zip(*path_points)
    ax.plot(px, py, "-", color="tab:blue", lw=1.5, label="planned path (ideal %.2f h)" % (guided["travel_time"] / 3600))
    wx, wy = zip(*[w["position"] for w in g["waypoints"]])
    ax.plot(wx, wy, "s", ms=5, mfc="none", color="k", label="waypoints given (%d)" % (len(wx) - 1))
    tx, ty = zip(*guided["track"])
    label = "guided track (%s %.2f h)" % (g["model"], g["travel_time"] / 3600) if g["reached"] else \
        "guided track (%s: not reached, %s)" % (g["model"], g.get("reason", ""))
    ax.plot(tx, ty, "-", color="tab:orange", lw=1.2, label=label)
    for s in guided["surfacings"]:
        (fx, fy), (dx, dy) = s["position"], s["dead_reckoned"]
        ax.plot([dx, fx], [dy, fy], ":", color="tab:red", lw=0.8)
        ax.plot(dx, dy, "x", color="tab:red", ms=4)
    if guided["surfacings"]:
        sx, sy = zip(*[s["position"] for s in guided["surfacings"]])
        ax.plot(sx, sy, "^", color="tab:orange", ms=6, label="surfacings (%d, %.1f h at the surface)" %
                (len(sx), g["time_at_surface"] / 3600))
    ax.plot([], [], "x:", color="tab:red", label="dead reckoning at surfacing")
    if geodetic:
        ax.set_aspect(1.0 / math.cos(math.radians(float(np.mean(py)))))
        ax.set_xlabel("longitude (°E)")
        ax.set_ylabel("latitude (°N)")
    else:
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    ax.set_title(title or "%s: planned path and guided flight" % guided.get("mission", ""))
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return finish(fig, path, dpi)
