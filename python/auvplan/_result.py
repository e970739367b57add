"""The result of a plan: the library's result, read through its JSON document."""
from __future__ import annotations

import json
import os


class Result:
    """A planned route, or status "no_route" with the reason.

    Times are in the mission's time unit (seconds for geodetic and netcdf
    missions), positions in its frame (m for geodetic missions; legs carry
    lon/lat there too), depths in m, headings in degrees clockwise from north.
    """

    def __init__(self, native):
        self._native = native
        self._doc = json.loads(native.json())

    @property
    def status(self) -> str:
        """"ok" or "no_route"."""
        return self._doc["status"]

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def travel_time(self) -> float:
        """Arrival minus departure (time units); inf without a route."""
        return float(self._doc["travel_time"]) if self._doc.get("travel_time") is not None else float("inf")

    @property
    def arrival_time(self) -> float:
        """Arrival (time units from the mission's time 0); inf without a route."""
        return float(self._doc["arrival_time"]) if self._doc.get("arrival_time") is not None else float("inf")

    @property
    def depart_time(self) -> float:
        """Departure (time units from the mission's time 0)."""
        return float(self._doc["depart_time"])

    @property
    def legs(self) -> list:
        """One dict per leg, with the keys of the CLI's JSON document."""
        return self._doc.get("legs", [])

    @property
    def stats(self) -> dict:
        """Search statistics (nodes expanded, edges, seconds of wall time...)."""
        return self._doc.get("stats", {})

    @property
    def reason(self) -> str:
        """Why there is no route (a code such as "forecast_ends"); "" with a route."""
        return self._doc.get("reason", "")

    @property
    def profiles(self) -> list:
        """The mission's dive-profile table as (climb_to, dive_to) pairs in m: a leg's
        "profile" indexes it (its own climb_to/dive_to may be clipped by the bottom)."""
        return [tuple(p) for p in self._native.profiles]

    @property
    def start_epoch(self) -> float | None:
        """UTC of the mission's time 0 (s since 1970-01-01), None for analytic missions."""
        return self._native.start_epoch

    def to_dict(self) -> dict:
        """Exactly the document `auvplan plan --json` prints (timings are this run's)."""
        return json.loads(self._native.json())

    def to_json(self, indent: int = 2) -> str:
        """The CLI's --json text, indented by `indent`, with its trailing newline."""
        return self._native.json(indent)

    def to_xml(self) -> str:
        """The result XML that `auvplan plan -o` writes."""
        return self._native.xml()

    def to_dataframe(self):
        """The legs as a pandas DataFrame (pandas is imported here, not before)."""
        import pandas as pd

        rows = []
        for leg in self.legs:
            geodetic = "from_xy" in leg  # from/to are lon, lat; from_xy/to_xy frame metres
            row = {}
            for key, value in leg.items():
                if isinstance(value, list) and len(value) == 2:
                    if key.endswith("_xy"):
                        names = (key[:-3] + "_x", key[:-3] + "_y")
                    elif geodetic:
                        names = (key + "_lon", key + "_lat")
                    else:
                        names = (key + "_x", key + "_y")
                    row[names[0]], row[names[1]] = value
                else:
                    row[key] = value
            rows.append(row)
        return pd.DataFrame(rows)

    def to_geojson(self) -> dict:
        """The GeoJSON FeatureCollection `--export geojson:PATH` writes."""
        return json.loads(self._native.render("geojson"))

    def to_kml(self) -> str:
        """The KML document `--export kml:PATH` writes (geodetic missions)."""
        return self._native.render("kml")

    def export(self, *specs: str, max_waypoints: int = 8, output: str | os.PathLike | None = None) -> list:
        """Writes the route as the CLI's `--export FORMAT:PATH` specs do (goto, yo,
        kml, geojson, gpx, csv, netcdf; or PATH.EXT), and the result XML to
        `output` when given: all files or none. Returns the exporters' warnings.
        Raises InputError (bad spec, no route) or OutputError (cannot write)."""
        if len(specs) == 1 and isinstance(specs[0], (list, tuple)):
            specs = tuple(specs[0])
        return self._native.export([os.fspath(s) for s in specs], os.fspath(output) if output else "",
                                   int(max_waypoints))

    def __repr__(self) -> str:
        if not self.ok:
            return f"<auvplan.Result no_route ({self.reason})>"
        return f"<auvplan.Result ok: {len(self.legs)} legs, travel_time {self.travel_time:g}>"
