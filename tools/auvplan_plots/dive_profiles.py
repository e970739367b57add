"""The depth section: the yo-yo band chosen per leg against the distance along the route
(the paper's Fig. 7, and dive_profiles.png of geodetic missions with the sea floor)."""
from __future__ import annotations

import math
import os

import matplotlib
import matplotlib.ticker
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .forecast import Forecast, MissionInfo
from .model import Result, Wind, depth_text, hours, leg_points
from .style import finish, BAND_EDGE, BAND_FILL, FLOOR_COLOUR, FLOOR_EDGE, HEADWIND_COLOUR, TAILWIND_COLOUR


def fig7(result: Result, wind: Wind, z_surface: float, z_max: float | None, path: str | None = None, dpi: int = 130):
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
    return finish(fig, path, dpi)


def geo_dive_profiles(result: Result, forecast: Forecast | None, mission: MissionInfo | None, path: str | None = None, dpi: int = 130):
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
    return finish(fig, path, dpi)
