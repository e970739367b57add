"""The plots' data: a route (legs, times, bands), current-field samples, the paper's wind.

Routes come from the auvplan module (a Result of plan/evaluate/read_result, through
its to_dict(): the CLI's JSON document); samples from auvplan.sample (an xarray
Dataset) or, for files written earlier, `auvplan sample` JSON."""
from __future__ import annotations

import datetime
import json
import math
import sys
from dataclasses import dataclass, field as dc_field

import numpy as np


@dataclass
class Leg:
    x0: float
    y0: float
    x1: float
    y1: float
    depart: float
    arrive: float
    profile: int
    climb_to: float
    dive_to: float
    length: float
    ground_speed: float = math.nan
    # Geodetic results: x0..y1 hold lon/lat (degrees) and these the frame metres.
    fx0: float = math.nan
    fy0: float = math.nan
    fx1: float = math.nan
    fy1: float = math.nan

    @property
    def band(self) -> tuple[float, float]:
        return (self.climb_to, self.dive_to)

    @property
    def feasible(self) -> bool:
        return math.isfinite(self.arrive)


@dataclass
class Result:
    mission: str
    status: str
    depart_time: float
    arrival_time: float
    travel_time: float
    distance: float
    legs: list[Leg]
    geo: GeoRef | None = None
    profiles: list[tuple[float, float]] = dc_field(default_factory=list)
    infeasible_leg: int | None = None  # first leg that cannot be flown (evaluate of a route)
    note: str = ""  # why a route cannot be flown, when auvplan could not evaluate it at all

    @property
    def feasible(self) -> bool:
        return self.status == "ok" and self.infeasible_leg is None

    @property
    def flown(self) -> list[Leg]:
        """The legs that can be flown (all of them for a planned route)."""
        return [l for l in self.legs if l.feasible]

    @property
    def start(self) -> tuple[float, float]:
        return (self.legs[0].x0, self.legs[0].y0)

    @property
    def goal(self) -> tuple[float, float]:
        return (self.legs[-1].x1, self.legs[-1].y1)


@dataclass
class GeoRef:
    """The <geo> element of a geodetic result: frame origin and departure time."""
    origin_lon: float
    origin_lat: float
    start_epoch: float  # s since 1970-01-01Z of time 0

    def utc(self, t: float) -> str:
        return datetime.datetime.fromtimestamp(self.start_epoch + t, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")


def _number(value, default: float = math.inf) -> float:
    return default if value is None else float(value)


def result_from_dict(doc: dict, profiles=(), start_epoch: float | None = None,
                     allow_infeasible: bool = False, source: str = "result") -> Result:
    """A route from the JSON document of auvplan.plan / evaluate / read_result
    (Result.to_dict(), the CLI's --json): `profiles` the mission's profile table
    ((climb_to, dive_to) in m; Result.profiles), `start_epoch` its time 0 (s since
    1970; Result.start_epoch). With allow_infeasible (a straight line from
    evaluate), a route with legs that cannot be flown is returned with
    infeasible_leg set instead of being an error."""
    status = doc.get("status", "")
    geo = None
    if "frame_origin" in doc:
        epoch = start_epoch
        if epoch is None and doc.get("start_utc"):
            text = doc["start_utc"].replace("Z", "+00:00")
            epoch = datetime.datetime.fromisoformat(text).timestamp() - float(doc.get("depart_time", 0.0))
        geo = GeoRef(float(doc["frame_origin"][0]), float(doc["frame_origin"][1]), float(epoch or 0.0))
    legs = []
    for leg in doc.get("legs", []):
        (x0, y0), (x1, y1) = leg["from"], leg["to"]
        item = Leg(float(x0), float(y0), float(x1), float(y1), _number(leg.get("depart")),
                   _number(leg.get("arrive")),  # null or absent where it cannot be flown
                   int(leg.get("profile", -1)), float(leg["climb_to"]), float(leg["dive_to"]),
                   float(leg.get("length", math.hypot(x1 - x0, y1 - y0))), _number(leg.get("ground_speed"), math.nan))
        if geo is not None and "from_xy" in leg:
            item.fx0, item.fy0 = map(float, leg["from_xy"])
            item.fx1, item.fy1 = map(float, leg["to_xy"])
        legs.append(item)
    infeasible = next((i for i, l in enumerate(legs) if not l.feasible), None)
    if not legs or (status != "ok" and not (allow_infeasible and infeasible is not None)):
        sys.exit(f"plot_mission: {source}: status '{status}': the result has no route to plot")
    depart = _number(doc.get("depart_time"), legs[0].depart)
    arrival = _number(doc.get("arrival_time"), legs[-1].arrive)
    return Result(doc.get("mission", ""), status, depart, arrival, _number(doc.get("travel_time"), arrival - depart),
                  _number(doc.get("distance"), sum(l.length for l in legs)), legs, geo,
                  [(float(a), float(b)) for a, b in profiles], infeasible)


def from_auvplan(result, allow_infeasible: bool = False) -> Result:
    """A route from an auvplan.Result (plan, evaluate or read_result)."""
    return result_from_dict(result.to_dict(), result.profiles, result.start_epoch, allow_infeasible, repr(result))


def auvplan_module():
    """The auvplan Python module, or exit with how to make it importable."""
    try:
        import auvplan
    except ImportError as e:
        sys.exit(f"plot_mission: the auvplan Python module cannot be imported ({e}): build it (cmake --build "
                 f"--preset release) and set PYTHONPATH=build/release/python (docs/python.md)")
    return auvplan


def read_result(path: str, allow_infeasible: bool = False) -> Result:
    """Reads a result XML (`auvplan plan -o`, `auvplan evaluate -o`) through the auvplan
    module's reader (auvplan.read_result)."""
    auvplan = auvplan_module()

    try:
        native = auvplan.read_result(path)
    except auvplan.InputError as e:
        sys.exit(f"plot_mission: {e}")
    return result_from_dict(native.to_dict(), native.profiles, native.start_epoch, allow_infeasible, path)


@dataclass
class Sample:
    """One `auvplan sample` file: u, v of shape (times, ny, nx)."""
    path: str
    x: np.ndarray
    y: np.ndarray
    times: list[float]
    band: tuple[float, float]
    u: np.ndarray
    v: np.ndarray
    lon: np.ndarray | None = None  # geodetic missions: (ny, nx) lon/lat of each lattice point
    lat: np.ndarray | None = None
    land: np.ndarray | None = None  # (ny, nx) the planner's land: masked and NaN cells (CMEMS, HYCOM)

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, float]:
        """The lattice nearest in time to t: (u, v, its time)."""
        i = int(np.argmin([abs(s - t) for s in self.times]))
        return self.u[i], self.v[i], self.times[i]

    def has_time(self, t: float, tol: float = 1e-6) -> bool:
        return any(abs(s - t) <= tol * max(1.0, abs(t)) for s in self.times)


def read_sample(path: str) -> Sample:
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_mission: {path}: cannot read the field sample JSON: {e}")
    x = np.asarray(j["x"], dtype=float)
    y = np.asarray(j["y"], dtype=float)
    shape = (len(j["times"]), len(y), len(x))
    u = np.asarray(j["u"], dtype=float).reshape(shape)
    v = np.asarray(j["v"], dtype=float).reshape(shape)  # null (land, no data) -> NaN
    lon = np.asarray(j["lon"], dtype=float).reshape(shape[1:]) if "lon" in j else None
    lat = np.asarray(j["lat"], dtype=float).reshape(shape[1:]) if "lat" in j else None
    land = np.asarray(j["land"], dtype=bool).reshape(shape[1:]) if "land" in j else None
    return Sample(path, x, y, [float(t) for t in j["times"]], (float(j["band"][0]), float(j["band"][1])), u, v,
                  lon, lat, land)


def sample_from_dataset(ds, name: str = "auvplan.sample") -> Sample:
    """A sample from the xarray Dataset of auvplan.sample (u, v over time, y, x; lon,
    lat and land for geodetic missions). `name` tells samples apart in messages."""
    lon = np.asarray(ds["lon"].values, dtype=float) if "lon" in ds.coords else None
    lat = np.asarray(ds["lat"].values, dtype=float) if "lat" in ds.coords else None
    land = np.asarray(ds["land"].values, dtype=bool) if "land" in ds else None
    band = ds.attrs.get("band", (0.0, 0.0))
    return Sample(name, np.asarray(ds["x"].values, dtype=float), np.asarray(ds["y"].values, dtype=float),
                  [float(t) for t in ds["time"].values], (float(band[0]), float(band[1])),
                  np.asarray(ds["u"].values, dtype=float), np.asarray(ds["v"].values, dtype=float), lon, lat, land)


@dataclass
class Wind:
    W0: float
    d: float
    omega: float

    def W(self, t):
        return self.W0 * np.cos(self.d * self.omega * np.asarray(t, dtype=float))

    def state(self, t: float) -> str:
        w = float(self.W(t))
        return "headwind" if w < 0 else "tailwind" if w > 0 else "calm"

    def extreme_times(self, t0: float, t1: float) -> tuple[float, float]:
        """The strongest headwind and tailwind times, preferring the mission window
        [t0, t1] and, within it, the time nearest its middle."""
        rate = self.d * self.omega
        if rate == 0.0 or self.W0 == 0.0:
            return t0, t1
        half = math.pi / abs(rate)  # W changes sign between extremes half a period apart
        mid = 0.5 * (t0 + t1)
        k_lo = math.floor(t0 / half) - 2
        k_hi = math.ceil(t1 / half) + 2
        best: dict[str, tuple[tuple[int, float], float]] = {}
        for k in range(k_lo, k_hi + 1):
            t = k * half
            kind = self.state(t)
            outside = max(t0 - t, t - t1, 0.0)
            key = (1 if outside > 0 else 0, outside if outside > 0 else abs(t - mid))
            if kind not in best or key < best[kind][0]:
                best[kind] = (key, t)
        return best["headwind"][1], best["tailwind"][1]


def snapshot_times(result: Result, count: int) -> list[float]:
    t0, t1 = result.depart_time, result.arrival_time
    if count <= 1:
        return [t0]
    return [t0 + (t1 - t0) * k / (count - 1) for k in range(count)]


def leg_at(result: Result, t: float) -> Leg:
    for leg in result.legs:
        if t <= leg.arrive:
            return leg
    return result.legs[-1]


def position_at(result: Result, t: float) -> tuple[float, float]:
    """Vehicle position at time t, linear in time along each leg."""
    if t <= result.legs[0].depart:
        return result.start
    for leg in result.legs:
        if t <= leg.arrive:
            span = leg.arrive - leg.depart
            f = (t - leg.depart) / span if span > 0 else 1.0
            return (leg.x0 + f * (leg.x1 - leg.x0), leg.y0 + f * (leg.y1 - leg.y0))
    return result.goal


def route_split(result: Result, t: float) -> tuple[list, list]:
    """The route as two polylines: travelled up to time t, and remaining."""
    here = position_at(result, t)
    done = [result.start]
    todo = [here]
    for leg in result.legs:
        (done if leg.arrive <= t else todo).append((leg.x1, leg.y1))
    done.append(here)
    return done, todo


def band_text(band: tuple[float, float]) -> str:
    top, bottom = band
    if top == bottom:
        return "surface, z = 0 m" if top == 0 else f"z = {top:.3g} m"
    return f"yo-yo band {top:.3g}–{bottom:.3g} m"


def band_arg(band: tuple[float, float]) -> str:
    return f"{band[0]!r}:{band[1]!r}"


def band_file(band: tuple[float, float]) -> str:
    return f"fig6_band_{band[0]:g}_{band[1]:g}.json"


def same_band(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return all(abs(p - q) <= 1e-6 * max(1.0, abs(p)) for p, q in zip(a, b))


def times_arg(times: list[float]) -> str:
    return ",".join(repr(float(t)) for t in times)


def depth_text(z: float) -> str:
    """A depth for labels: 0, 13.3, 57.5, 104.6, 1000."""
    return f"{z:.0f}" if abs(z - round(z)) < 0.05 else f"{z:.1f}"


def hours(t: float) -> float:
    return t / 3600.0


def haversine_km(lon0, lat0, lon1, lat1):
    p0, p1 = np.radians(lat0), np.radians(lat1)
    a = np.sin((p1 - p0) / 2) ** 2 + np.cos(p0) * np.cos(p1) * np.sin(np.radians(np.asarray(lon1) - lon0) / 2) ** 2
    return 2 * 6371.0088 * np.arcsin(np.sqrt(np.minimum(a, 1.0)))


def leg_points(leg: Leg, step_m: float = 200.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points along a leg (linear in lon/lat): (fraction, lon, lat)."""
    n = max(8, int(math.ceil(leg.length / step_m)) + 1)
    f = np.linspace(0.0, 1.0, n)
    return f, leg.x0 + f * (leg.x1 - leg.x0), leg.y0 + f * (leg.y1 - leg.y0)


def flown_result(result: Result) -> Result:
    """The part of a route that can be flown, as a route of its own."""
    legs = result.flown
    if not legs:
        return result
    return Result(result.mission, result.status, result.depart_time, legs[-1].arrive, legs[-1].arrive - result.depart_time,
                  sum(l.length for l in legs), legs, result.geo, result.profiles, None)


def main_band(result: Result) -> tuple[float, float]:
    """The band the route spends most time on."""
    spent: dict[tuple[float, float], float] = {}
    for l in result.legs:
        spent[l.band] = spent.get(l.band, 0.0) + (l.arrive - l.depart)
    return max(spent.items(), key=lambda kv: kv[1])[0]


def straight_background_time(result: Result) -> float:
    return 0.5 * (result.depart_time + result.arrival_time)


def unflyable_straight(result: Result, reason: str) -> Result:
    """The straight line start-goal when `auvplan evaluate --straight` refused it (exit 2,
    e.g. a waypoint on land): one leg that cannot be flown, with the reason."""
    (x0, y0), (x1, y1) = result.start, result.goal
    length = float(haversine_km(x0, y0, x1, y1)) * 1000.0 if result.geo is not None else math.hypot(x1 - x0, y1 - y0)
    leg = Leg(x0, y0, x1, y1, result.depart_time, math.inf, -1, 0.0, 0.0, length)
    return Result(result.mission, "no_route", result.depart_time, math.inf, math.inf, length, [leg], result.geo,
                  result.profiles, 0, reason)


def flown_end(r: Result) -> float:
    """The time the flown part of a route ends."""
    return r.flown[-1].arrive if r.flown else r.depart_time
