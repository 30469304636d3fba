"""Results as labelled data: the one builder of every result's ``to_xarray()``.

Each result object lists its arrays with their dimension names and its scalar
settings; :func:`dataset` makes the :class:`xarray.Dataset`, giving every
variable and coordinate the ``units`` and ``long_name`` of
:mod:`biqs.quantities` (or the ones the result passes), and turning the
settings into attributes a netCDF file can hold (booleans as integers, None as
``""``, mappings and lists as JSON text).  Dimension names: ``t`` (time, s),
``omega`` (the frequencies of a sweep, rad/s), ``point`` (the points of a path
that can turn back: continuation, backbone, fold curve), ``frequency`` (an
SRS's natural frequencies, Hz), ``design`` (the designs of a batch),
``realisation``, ``sample``, ``generation``.  xarray is imported when a dataset
is made, not with biqs.
"""

from __future__ import annotations

import json
import math
from typing import Any, Mapping

import numpy as np

from .quantities import describe
from .status import Status

__all__ = ["dataset", "netcdf_attrs", "status_attrs", "json_text", "Variables"]

#: ``name -> (dims, values)`` or ``name -> (dims, values, (units, long_name))``.
Variables = Mapping[str, tuple]


def _plain(value: Any) -> Any:
    """One attribute value a netCDF file can hold."""
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if value is None:
        return ""
    if isinstance(value, Status):
        return int(value)
    if isinstance(value, (int, float, str, np.integer, np.floating)):
        return value
    if isinstance(value, np.ndarray) and value.dtype.kind in "iuf" and value.ndim == 1:
        return value
    return json_text(value, indent=None, default=str)


def _standard(value: Any) -> Any:
    """``value`` with every float that is not finite (NaN, +-inf) made None and numpy's
    scalars and arrays made Python's, recursively."""
    if isinstance(value, dict):
        return {key: _standard(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_standard(item) for item in value]
    if isinstance(value, np.ndarray):
        return _standard(value.tolist())
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, (np.integer, np.bool_)):
        return value.item()
    return value


def json_text(data: Any, indent: int | None = 2, default: Any = None) -> str:
    """``data`` as standard JSON: a value that is not a finite number (NaN, +-inf: a metric
    not computed, an unbounded end) is ``null``, which every JSON parser reads; ``default``
    as in :func:`json.dumps` (for objects JSON has no type for)."""
    return json.dumps(_standard(data), indent=indent, allow_nan=False, default=default)


def netcdf_attrs(attrs: Mapping[str, Any]) -> dict[str, Any]:
    """``attrs`` with every value one a netCDF file can hold (see the module)."""
    return {str(k): _plain(v) for k, v in attrs.items()}


def status_attrs(status: Status, message: str) -> dict[str, Any]:
    """The attributes of a result's status: ``status`` (code), ``status_label``, ``message``."""
    return {"status": int(status), "status_label": Status(status).label, "message": message}


def _variable(name: str, spec: tuple) -> tuple:
    dims, values = spec[0], np.asarray(spec[1])
    if len(spec) > 2:
        units, long_name = spec[2]
    else:
        known = describe(name)
        units, long_name = (known.units, known.long_name) if known else ("", name)
    attrs = {"long_name": long_name} | ({"units": units} if units else {})
    if values.dtype == object:
        values = values.astype(str)
    return dims, values, attrs


def dataset(variables: Variables, coords: Variables | None = None,
            attrs: Mapping[str, Any] | None = None):
    """An :class:`xarray.Dataset` of ``variables`` on ``coords``, units in every variable's attrs.

    Parameters
    ----------
    variables, coords : mapping of str to tuple
        ``name -> (dims, values)``, or ``(dims, values, (units, long_name))`` for a
        name :mod:`biqs.quantities` does not know (or means otherwise).
        Entries whose values are None are left out.
    attrs : mapping, optional
        The result's settings (made netCDF-safe by :func:`netcdf_attrs`).

    Returns
    -------
    xarray.Dataset
    """
    import xarray as xr

    data = {k: _variable(k, v) for k, v in variables.items() if v[1] is not None}
    axes = {k: _variable(k, v) for k, v in (coords or {}).items() if v[1] is not None}
    ds = xr.Dataset(data, coords=axes, attrs=netcdf_attrs(attrs or {}))
    if "design" in ds.dims and "design" not in ds.coords:
        ds = ds.assign_coords(design=("design", np.arange(ds.sizes["design"]),
                                      {"long_name": "design index in the batch"}))
    return ds
