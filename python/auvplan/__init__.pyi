# Type hints of the auvplan package (docs/python.md). Units: positions in the
# mission's frame (m for geodetic missions) or degrees, depths m, speeds m/s,
# times in the mission's time unit (s for geodetic and netcdf missions).
import os
from typing import Any, Callable, Iterable, Literal, Sequence

__version__: str

class Error(RuntimeError): ...
class InputError(ValueError): ...
class OutputError(Error): ...
class WorkerError(Error): ...

TimeLike = str | float | int | Any  # ISO 8601 UTC, "6h", mission units, datetime, numpy.datetime64

class Mission:
    @classmethod
    def from_xml(cls, path_or_text: str | os.PathLike[str]) -> Mission: ...
    def to_xml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def geodetic(self) -> bool: ...
    @property
    def start_epoch(self) -> float | None: ...  # s since 1970-01-01T00:00:00Z
    def time(self, value: TimeLike) -> float: ...  # mission time units

class Result:
    @property
    def status(self) -> Literal["ok", "no_route"]: ...
    @property
    def ok(self) -> bool: ...
    @property
    def travel_time(self) -> float: ...  # time units
    @property
    def arrival_time(self) -> float: ...  # time units
    @property
    def depart_time(self) -> float: ...  # time units
    @property
    def legs(self) -> list[dict[str, Any]]: ...
    @property
    def stats(self) -> dict[str, Any]: ...
    @property
    def reason(self) -> str: ...
    @property
    def profiles(self) -> list[tuple[float, float]]: ...  # the profile table: (climb_to, dive_to) in m
    @property
    def start_epoch(self) -> float | None: ...  # s since 1970-01-01T00:00:00Z of time 0; None: analytic
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self, indent: int = 2) -> str: ...
    def to_xml(self) -> str: ...
    def to_dataframe(self) -> Any: ...  # pandas.DataFrame
    def to_geojson(self) -> dict[str, Any]: ...
    def to_kml(self) -> str: ...
    def export(self, *specs: str | os.PathLike[str], max_waypoints: int = 8,
               output: str | os.PathLike[str] | None = None) -> list[str]: ...

MissionLike = Mission | str | os.PathLike[str]
CurrentLike = str | os.PathLike[str] | Sequence[str | os.PathLike[str]] | Any  # or xarray.Dataset

def plan(mission: MissionLike, *, current: CurrentLike | None = None,
         executor: Literal["serial", "threads"] = "serial", workers: int = 1,
         level: Literal["profiles", "expansion", "missions"] = "expansion", refine: bool | None = None,
         depart_window: str | tuple[TimeLike, TimeLike, TimeLike] | None = None,
         progress: Callable[[dict[str, Any]], None] | None = None,
         from_: str | tuple[float, float] | None = None, at: TimeLike | None = None,
         max_labels: int = 0) -> Result: ...
def evaluate(mission: MissionLike, route: str | os.PathLike[str] | Sequence[tuple[float, float]] | None = None, *,
             current: CurrentLike | None = None, straight: bool = False,
             profile: tuple[float, float] | None = None,  # (climb_to, dive_to) in m
             guidance: Literal["slocum", "ideal"] | None = None, at: TimeLike | None = None) -> Result: ...
def read_result(path: str | os.PathLike[str]) -> Result: ...  # a result XML of `plan -o` / `evaluate -o`
def profiles(mission: MissionLike) -> list[dict[str, float]]: ...  # climb_to, dive_to in m
def sample(mission: MissionLike, times: TimeLike | Iterable[TimeLike] | None = None, *,
           current: CurrentLike | None = None, nx: int = 60, ny: int = 40,
           band: tuple[float, float] = (0.0, 0.0)) -> Any: ...  # xarray.Dataset (u, v m/s; land); band in m
def describe(path_or_dataset: CurrentLike, variables: dict[str, str] | None = None) -> dict[str, Any]: ...
