"""A departure sweep: travel time against departure time (departure_sweep.png).

Its data is the "departure_sweep" list of auvplan.plan(..., depart_window=...)
(Result.to_dict(), the CLI's --json with --depart-window): one entry per departure.
"""
from __future__ import annotations

import datetime
import math

import matplotlib.pyplot as plt

from .style import OPTIMAL_COLOUR, finish


def departure_sweep(doc, path: str | None = None, dpi: int = 130):
    """The figure of a departure sweep: each departure's travel time (h for lon/lat
    missions, else mission units), the chosen one marked, departures without a route
    crossed at the bottom. `doc` is a dict (Result.to_dict()) or an auvplan.Result."""
    if hasattr(doc, "to_dict"):
        doc = doc.to_dict()
    sweep = doc.get("departure_sweep")
    if not sweep:
        raise ValueError("departure_sweep: the document has no departure_sweep (plan with depart_window=...)")
    geodetic = "frame_origin" in doc
    unit = 3600.0 if geodetic else 1.0

    epoch0 = None  # UTC of the mission's time 0: the chosen departure's UTC minus its time
    if geodetic and doc.get("start_utc"):
        start = datetime.datetime.fromisoformat(doc["start_utc"].replace("Z", "+00:00"))
        epoch0 = start.timestamp() - float(doc.get("depart_time", 0.0))

    def when(entry):
        if epoch0 is not None:
            return datetime.datetime.fromtimestamp(epoch0 + float(entry["depart"]), datetime.timezone.utc)
        return float(entry["depart"]) / unit

    ok = [e for e in sweep if e.get("status") == "ok" and e.get("travel_time") is not None
          and math.isfinite(float(e["travel_time"]))]
    none = [e for e in sweep if e not in ok]
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    ax.plot([when(e) for e in ok], [float(e["travel_time"]) / unit for e in ok], "o-", color="#1f77b4",
            label="travel time of the departure")
    if none:
        ax.plot([when(e) for e in none], [0.0] * len(none), "x", color="black", ms=9, ls="none",
                label="no route from this departure")
    if doc.get("status") == "ok":
        best = min(ok, key=lambda e: float(e["travel_time"]))
        ax.plot([when(best)], [float(best["travel_time"]) / unit], "*", ms=16, color=OPTIMAL_COLOUR,
                mec="black", ls="none", label="chosen (least travel time)")
    ax.set_xlabel("departure (UTC)" if geodetic else "departure time")
    ax.set_ylabel("travel time (h)" if geodetic else "travel time")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.4)
    ax.legend(loc="best", fontsize=9)
    ax.set_title(f"Departure sweep — {doc.get('mission', '')}: {len(sweep)} departures")
    if geodetic:
        ax.tick_params(axis="x", labelrotation=20)
    return finish(fig, path, dpi)
