"""The robust route of a mission with <scenarios> beside each scenario's own optimum
(robust_routes.png): the routes over the region and their travel times per scenario.

Its data are JSON documents (Result.to_dict() of auvplan.plan / evaluate, or the CLI's
--json): the robust plan's (its "scenarios" and "objective"), and for each route its
document (its "legs") with its travel time in every scenario (None: cannot be flown).
tools/robust_regret.py computes them and the regret table.
"""
from __future__ import annotations

import math

import matplotlib.pyplot as plt

from .style import finish

COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
           "#17becf"]


def route_points(doc) -> list[tuple[float, float]]:
    """A route document's vertices: lon/lat for geodetic missions, else x/y."""
    if hasattr(doc, "to_dict"):
        doc = doc.to_dict()
    legs = doc.get("legs", [])
    if not legs:
        return []
    return [tuple(legs[0]["from"])] + [tuple(leg["to"]) for leg in legs]


def robust_routes(robust: dict, rows: list, path: str | None = None, dpi: int = 120):
    """rows: (label, route document, [travel time per scenario, None where it cannot
    be flown]), the robust route first. Times in s (shown in h) for geodetic missions."""
    if hasattr(robust, "to_dict"):
        robust = robust.to_dict()
    scenarios = [s["name"] for s in robust["scenarios"]]
    geo = "start_utc" in robust
    scale, unit = (3600.0, "h") if geo else (1.0, "")
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [3, 2]})
    for i, (label, doc, _) in enumerate(rows):
        pts = route_points(doc)
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        if i == 0:
            left.plot(xs, ys, "-", color="black", lw=3, label=label, zorder=3)
        else:
            left.plot(xs, ys, "--", color=COLOURS[(i - 1) % len(COLOURS)], lw=1.6, label=label, zorder=2)
    if rows:
        pts = route_points(rows[0][1])
        left.plot(*pts[0], "o", color="green", ms=8)
        left.plot(*pts[-1], "*", color="red", ms=12)
    left.set_xlabel("longitude (deg)" if geo else "x")
    left.set_ylabel("latitude (deg)" if geo else "y")
    left.set_title(f"robust route ({robust['objective']['kind']}) and each scenario's own optimum")
    left.legend(fontsize=8)
    if geo and rows:
        lats = [p[1] for p in route_points(rows[0][1])]
        left.set_aspect(1.0 / max(0.1, math.cos(math.radians(sum(lats) / len(lats)))), adjustable="datalim")
    else:
        left.set_aspect("equal", adjustable="datalim")
    width = 0.8 / max(1, len(rows))
    for i, (label, _, times) in enumerate(rows):
        xs = [k + (i - (len(rows) - 1) / 2) * width for k in range(len(scenarios))]
        vals = [0 if t is None else t / scale for t in times]
        bars = right.bar(xs, vals, width, label=label, color="black" if i == 0 else COLOURS[(i - 1) % len(COLOURS)])
        for b, t in zip(bars, times):
            if t is None:  # at the foot of the axis, whatever its limits
                right.text(b.get_x() + b.get_width() / 2, 0.01, "x", ha="center", va="bottom", color="red",
                           transform=right.get_xaxis_transform())
    right.set_xticks(range(len(scenarios)))
    right.set_xticklabels(scenarios, rotation=20)
    right.set_ylabel(f"travel time ({unit or 'time units'})")
    right.set_title("each route flown in every scenario (x: cannot be flown)")
    finite = [t / scale for _, _, ts in rows for t in ts if t is not None]
    if finite:
        right.set_ylim(0.9 * min(finite), 1.05 * max(finite))
    right.legend(fontsize=8)
    fig.tight_layout()
    return finish(fig, path, dpi)
