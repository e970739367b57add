"""What the plots need from the mission file and its forecast: region, vehicle, and the
forecast's static fields (coordinates, land mask, bottom depth, sea ice)."""
from __future__ import annotations

import datetime
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import matplotlib
import matplotlib.tri
import numpy as np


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
