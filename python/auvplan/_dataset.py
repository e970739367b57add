"""xarray Datasets as in-memory NetCDF forecasts.

The Dataset's variables (coordinates included), dimensions and attributes are
copied into a NetCDF image held in memory (NetCDF-C's in-memory API, no file),
which the library's NetCDF reader opens as it opens a file: the same CF, ROMS
and HYCOM detection. Decoded datetime64 times become a CF time axis in
seconds since 1970-01-01T00:00:00Z.
"""
from __future__ import annotations

import numpy as np

from . import _auvplan

_EPOCH_UNITS = "seconds since 1970-01-01T00:00:00Z"


def _attribute(value):
    if isinstance(value, (str, bytes)):
        return value
    array = np.asarray(value)
    if array.dtype.kind in "biuf":
        return array.astype(np.float64).ravel()
    if array.dtype.kind == "M":
        return None
    return str(value)


def _values(name, var):
    """The variable's values as float64 and the attributes its encoding adds."""
    data = np.asarray(var.values)
    extra = {}
    if data.dtype.kind == "M":  # decoded times: back to a CF axis
        ns = data.astype("datetime64[ns]").astype(np.int64)
        if np.any(np.isnat(data)):
            raise _auvplan.InputError(f"xarray Dataset: variable '{name}': time values missing (NaT)")
        seconds = ns // 1_000_000_000 if np.all(ns % 1_000_000_000 == 0) else ns / 1e9
        extra["units"] = _EPOCH_UNITS
        extra["calendar"] = "standard"
        return np.ascontiguousarray(seconds, dtype=np.float64), extra
    if data.dtype.kind == "m":  # decoded durations (ROMS ocean_time since initialisation)
        extra["units"] = "seconds"
        return np.ascontiguousarray(data.astype("timedelta64[ns]").astype(np.int64) / 1e9), extra
    if data.dtype.kind == "O" and data.size and hasattr(data.flat[0], "calendar"):
        raise _auvplan.InputError(
            f"xarray Dataset: variable '{name}': cftime dates (calendar "
            f"'{data.flat[0].calendar}'): open it with use_cftime=False or decode_times=False")
    if data.dtype.kind == "b":
        data = data.astype(np.int8)
    if data.dtype.kind not in "iuf":
        return None, extra
    return np.ascontiguousarray(data, dtype=np.float64), extra


def to_image(ds, label="xarray.Dataset"):
    """An in-memory NetCDF image of `ds` (kept alive by the returned object)."""
    dims = [(str(name), int(size)) for name, size in ds.sizes.items()]
    variables = []
    non_index = [str(c) for c in ds.coords if c not in ds.dims]
    for name, var in ds.variables.items():
        values, extra = _values(str(name), var)
        if values is None:
            continue  # text and object variables: nothing the reader uses
        attrs = {}
        for key, value in var.attrs.items():
            converted = _attribute(value)
            if converted is not None:
                attrs[str(key)] = converted
        for key in ("units", "calendar"):  # xarray moved them into the encoding when decoding
            if key not in attrs and key in var.encoding and key not in extra:
                attrs[key] = str(var.encoding[key])
        attrs.update(extra)
        if "coordinates" not in attrs:
            # As xarray writes a file: the non-index coordinates on the variable's dimensions.
            coords = var.encoding.get("coordinates")
            if coords is None and name not in ds.coords:
                coords = " ".join(c for c in non_index if set(ds[c].dims) <= set(var.dims)) or None
            if coords:
                attrs["coordinates"] = str(coords)
        variables.append((str(name), [str(d) for d in var.dims], values, attrs))
    global_attrs = {}
    for key, value in ds.attrs.items():
        converted = _attribute(value)
        if converted is not None:
            global_attrs[str(key)] = converted
    return _auvplan.make_image(dims, variables, global_attrs, label)
