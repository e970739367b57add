"""auvplan: time-optimal glider routes through time-varying, depth-dependent currents.

A thin layer over the C++ library (docs/python.md): plans equal those of the
`auvplan` command-line tool bit for bit. Units: positions in the mission's
frame (m for geodetic missions) or lon/lat degrees, depths in m, speeds in m/s,
times in the mission's time unit (s for geodetic and netcdf missions).
"""
from __future__ import annotations

import json
import math
import os
from datetime import datetime, timezone

from . import _auvplan
from ._result import Result

__version__: str = _auvplan.version

Error = _auvplan.Error
"""Base class of auvplan's errors (a RuntimeError)."""
InputError = _auvplan.InputError
"""Bad mission, route, option or forecast: a ValueError with the CLI's message."""
OutputError = _auvplan.OutputError
"""A result or export file could not be written (the CLI's exit code 4)."""
WorkerError = _auvplan.WorkerError
"""A parallel worker failed (the CLI's exit code 5)."""

__all__ = ["Mission", "Result", "plan", "evaluate", "read_result", "profiles", "sample", "describe", "Error", "InputError", "OutputError",
           "WorkerError", "__version__"]


def _is_xml_text(text: str) -> bool:
    return text.lstrip().startswith("<")


class Mission:
    """A mission read and validated from XML (docs/mission-format.md)."""

    def __init__(self, native, xml: str):
        self._native = native
        self._xml = xml

    @classmethod
    def from_xml(cls, path_or_text: str | os.PathLike) -> "Mission":
        """Reads a mission file, or parses XML text (relative forecast paths are then
        relative to the working directory). Raises InputError naming the element."""
        if isinstance(path_or_text, str) and _is_xml_text(path_or_text):
            return cls(_auvplan.Mission.parse(path_or_text, "<string>"), path_or_text)
        path = os.fspath(path_or_text)
        native = _auvplan.Mission.read(path)
        with open(path, encoding="utf-8") as f:
            return cls(native, f.read())

    def to_xml(self) -> str:
        """The mission's XML text, as read."""
        return self._xml

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def geodetic(self) -> bool:
        """True for missions in lon/lat (frame in m, times in s)."""
        return self._native.geodetic

    @property
    def start_epoch(self) -> float | None:
        """UTC time of the mission's time 0 (s since 1970-01-01), None for analytic missions."""
        return self._native.start_epoch

    def time(self, value) -> float:
        """A time in mission units from an ISO 8601 UTC text, a duration ("6h"), a
        number, a datetime or a numpy.datetime64."""
        return self._native.parse_time(_time_text(value), "time")

    def __repr__(self) -> str:
        return f"<auvplan.Mission {self.name!r} from {self._native.source}>"


def _mission(mission) -> Mission:
    if isinstance(mission, Mission):
        return mission
    if isinstance(mission, (str, os.PathLike)):
        return Mission.from_xml(mission)
    raise TypeError(f"mission: expected a Mission, a path or XML text, not {type(mission).__name__}")


def _time_text(value) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, datetime):
        if value.tzinfo is None:
            value = value.replace(tzinfo=timezone.utc)
        return value.astimezone(timezone.utc).strftime("%Y-%m-%dT%H:%M:%S.%fZ")
    try:
        import numpy as np

        if isinstance(value, np.datetime64):
            return str(np.datetime_as_string(value.astype("datetime64[ms]"))) + "Z"
    except ImportError:
        pass
    if hasattr(value, "isoformat") and hasattr(value, "to_pydatetime"):  # pandas.Timestamp
        return _time_text(value.to_pydatetime())
    number = float(value)
    if not math.isfinite(number):
        raise InputError(f"time '{value}': must be finite")
    return repr(number)


def _window_text(depart_window) -> str:
    if depart_window is None:
        return ""
    if isinstance(depart_window, str):
        return depart_window
    start, end, step = depart_window
    return ":".join(_time_text(v) if not isinstance(v, (int, float)) else repr(float(v)) for v in (start, end, step))


class _Current:
    """`current=`: paths, or an xarray.Dataset turned into an in-memory forecast."""

    def __init__(self, current):
        self.images = []
        self.files = []
        if current is None:
            return
        items = current if isinstance(current, (list, tuple)) else [current]
        for item in items:
            if isinstance(item, (str, os.PathLike)):
                path = os.fspath(item)
                self.files.append(path if "://" in path else os.path.abspath(path))
            elif hasattr(item, "data_vars") and hasattr(item, "sizes"):  # an xarray.Dataset
                from ._dataset import to_image

                image = to_image(item)
                self.images.append(image)  # keeps the image registered while it is used
                self.files.append(image.name)
            else:
                raise TypeError(f"current: expected a path or an xarray.Dataset, not {type(item).__name__}")


def plan(mission, *, current=None, executor: str = "serial", workers: int = 1, level: str = "expansion",
         refine: bool | None = None, depart_window=None, progress=None, from_=None, at=None,
         max_labels: int = 0) -> Result:
    """Plans the mission's time-optimal route, as `auvplan plan` does.

    mission: a Mission, a mission file path or XML text.
    current: replaces the mission's <current> (netcdf missions): a path, a list of
        paths, or an xarray.Dataset (CF, ROMS, HYCOM; decoded datetime64 times).
    executor: "serial" or "threads" ("mpi" runs under mpirun with the CLI).
    workers: threads of the threads executor.
    level: "profiles", "expansion" or "missions" (a departure sweep's searches at once).
    refine: refine the graph route toward the continuous optimum (None: the mission's).
    depart_window: "START:END:STEP" or (start, end, step): plan every departure and
        keep the least travel time; times as for `at`, step a duration ("6h") or seconds.
    progress: called with a dict {"stage": "search"|"refine"|"departure"|"departures", ...}
        from the planning thread; an exception it raises stops the plan and is re-raised.
        Missions with <scenarios> report their robust search too ("search": "expanded"
        counts labels, every 64), so they can be stopped partway as well.
    from_: replan from "LON,LAT" (geodetic) or "X,Y"; at: depart at this time.
    max_labels: missions with <scenarios>: labels kept per node (0: exact).

    Returns a Result: status "no_route" (not an exception) when no route exists. With a
    <guidance> element (docs/guidance.md) the result holds the waypoint list chosen for
    how the glider flies, as `auvplan plan` does: to_dict() has its "guidance" block and
    export() / to_kml() / to_geojson() write that list.
    Raises InputError, OutputError, WorkerError; Ctrl-C stops the plan (KeyboardInterrupt).
    The GIL is released while planning.
    """
    m = _mission(mission)
    cur = _Current(current)
    options = _auvplan.PlanOptions()
    options.executor = executor
    options.level = level
    options.workers = int(workers)
    options.depart_window = _window_text(depart_window)
    options.refine = None if refine is None else bool(refine)
    options.from_ = "" if from_ is None else (from_ if isinstance(from_, str) else f"{from_[0]!r},{from_[1]!r}")
    options.at = "" if at is None else _time_text(at)
    options.max_labels = int(max_labels)
    return Result(_auvplan.plan(m._native, cur.files, options, progress))


def evaluate(mission, route=None, *, current=None, straight: bool = False, profile=None, guidance=None,
             at=None) -> Result:
    """Re-simulates a given route, as `auvplan evaluate` does.

    mission: a Mission, a mission file path or XML text.
    route: a route file (result XML, goto .ma, CSV, GeoJSON, GPX, KML, NetCDF:
        any format `auvplan evaluate` reads), or a sequence of (x, y) waypoints in
        the mission's frame (m for geodetic missions, the first one the start).
    current: replaces the mission's <current>, as for plan().
    straight: fly the straight line from start to goal instead (no route).
    profile: (climb_to, dive_to) in m: every leg on this band; None: each leg's best.
    guidance: "slocum" or "ideal": fly the route as a Slocum's guidance would
        (docs/guidance.md); None: the mission's <guidance> element, if any.
    at: depart at this time (as for plan()); None: the mission's start time.

    Returns a Result (its to_dict() the CLI's --json document, with `guidance`,
    `surfacings` and `track` when a guidance model flies it); status "no_route"
    when a leg cannot be flown. Raises InputError.
    """
    if straight == (route is not None):
        raise InputError("evaluate: give either a route or straight=True")
    m = _mission(mission)
    cur = _Current(current)
    path = ""
    points = []
    if isinstance(route, (str, os.PathLike)):
        path = os.fspath(route)
    elif route is not None:
        points = [(float(p[0]), float(p[1])) for p in route]
        if len(points) < 2:
            raise InputError("evaluate: a route needs at least two waypoints")
    band = "" if profile is None else f"{float(profile[0])!r}:{float(profile[1])!r}"
    return Result(_auvplan.evaluate(m._native, cur.files, path, points, bool(straight), band,
                                    "" if at is None else _time_text(at), "" if guidance is None else str(guidance)))


def read_result(path: str | os.PathLike) -> Result:
    """Reads a result XML written by `auvplan plan -o` (or `auvplan evaluate -o`) back
    as a Result: its to_dict() is the JSON document of that route (the plan's timings,
    departure sweep and guidance are not in the file). Raises InputError naming the file."""
    return Result(_auvplan.read_result(os.fspath(path)))


def profiles(mission) -> list:
    """The mission's dive-profile table: [{"index", "climb_to", "dive_to"} (m)], as `auvplan profiles --json`."""
    return json.loads(_auvplan.profiles_json(_mission(mission)._native))


def sample(mission, times=None, *, current=None, nx: int = 60, ny: int = 40, band=(0.0, 0.0)):
    """The mission's current sampled on an nx x ny lattice over its region, as
    `auvplan sample`: an xarray.Dataset with u, v (m/s, or length/time units;
    NaN on land) of dims (time, y, x), coordinates x, y (frame units) and, for
    geodetic missions, lon, lat (degrees). `times`: mission times (numbers,
    durations, ISO texts, datetimes; default the start time); `band`: the
    depth band (top, bottom) in m averaged over. Forecast missions add `land`
    (y, x): where the planner sees land (masked, or without data)."""
    import numpy as np
    import xarray as xr

    m = _mission(mission)
    cur = _Current(current)
    if times is None:
        times = []
    elif isinstance(times, (str, int, float)) or not hasattr(times, "__iter__"):
        times = [times]
    values = [m.time(t) for t in times]
    doc = json.loads(_auvplan.sample_json(m._native, cur.files, values, int(nx), int(ny), float(band[0]),
                                          float(band[1])))

    def grid(key):
        return np.array([[np.nan if v is None else v for v in row] for row in doc[key]],
                        dtype=float).reshape(len(doc["times"]), len(doc["y"]), len(doc["x"]))

    coords = {"time": ("time", np.asarray(doc["times"], dtype=float)), "x": ("x", np.asarray(doc["x"], dtype=float)),
              "y": ("y", np.asarray(doc["y"], dtype=float))}
    if "lon" in doc:
        coords["lon"] = (("y", "x"), np.asarray(doc["lon"], dtype=float).reshape(len(doc["y"]), len(doc["x"])))
        coords["lat"] = (("y", "x"), np.asarray(doc["lat"], dtype=float).reshape(len(doc["y"]), len(doc["x"])))
    data = {"u": (("time", "y", "x"), grid("u")), "v": (("time", "y", "x"), grid("v"))}
    if "land" in doc:  # where the planner sees land (masked or without data)
        data["land"] = (("y", "x"), np.asarray(doc["land"], dtype=bool).reshape(len(doc["y"]), len(doc["x"])))
    ds = xr.Dataset(data, coords=coords)
    ds.attrs["band"] = list(doc["band"])
    if m.start_epoch is not None:
        ds.attrs["start_epoch"] = m.start_epoch
    return ds


def describe(path_or_dataset, variables: dict | None = None) -> dict:
    """What `auvplan field --json` prints about forecast files (a path, a list of
    paths) or an xarray.Dataset, as a dict. `variables` maps roles (u v lon lat x y
    depth time mask angle h zeta) to variable names."""
    cur = _Current(path_or_dataset)
    return json.loads(_auvplan.describe_json(cur.files, dict(variables or {})))
