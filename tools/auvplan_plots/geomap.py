"""Lon/lat maps of geodetic missions: axes, the current in east/north, land, sea ice, scale bar."""
from __future__ import annotations

import math

import matplotlib
import matplotlib.ticker
import matplotlib.tri
import matplotlib.patheffects as pe
import numpy as np
from matplotlib.patches import Patch

from .forecast import Forecast, MissionInfo
from .model import Result, Sample, haversine_km
from .style import COAST_COLOUR, GEO_SPEED_CMAP, LAND_COLOUR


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
