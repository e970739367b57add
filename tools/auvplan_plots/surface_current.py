"""The paper's Fig. 5: the surface current at the strongest headwind and tailwind."""
from __future__ import annotations

import sys

import matplotlib.pyplot as plt
import numpy as np

from .model import Result, Sample, Wind, band_text, leg_at, position_at
from .style import finish, draw_field, draw_route, legend_handles, mark_ends, mark_vehicle


def fig5(result: Result, surface: Sample, wind: Wind, path: str | None = None, dpi: int = 130):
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
    return finish(fig, path, dpi)
