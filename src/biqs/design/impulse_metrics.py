"""Impulse metrics of many designs, without keeping their time histories.

:func:`impulse_metrics` is the entry point of design studies for the response
to an ideal impulse (Eq. 17).  ``backend="numpy"`` is the reference path: the
batched RK4 of :func:`biqs.impulse_response` on the whole chunk, the metrics of
Section 4.6 from the histories, and the stroke (``max_abs_u``,
``stroke_margin``).  A design that leaves the linkage's valid range gets
:data:`~biqs.design.metrics.STATUS_LINKAGE_LIMIT` and NaN metrics, and does not
stop the others; an invalid design (a parameter out of range) gets
:data:`~biqs.design.metrics.STATUS_INVALID_DESIGN`.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
from numpy.typing import ArrayLike

from ..analysis.impulse import impulse_response
from ..errors import GeometryLimitError, ParameterError
from ..models import BIQS, SMD
from ..params import Params
from .metrics import (IMPULSE_METRICS, PARAMETERS, STATUS_INVALID_DESIGN, STATUS_LINKAGE_LIMIT,
                      STATUS_OK, MetricBatch)

__all__ = ["impulse_metrics", "design_params", "ISOLATORS", "BACKENDS"]

ISOLATORS = ("biqs", "smd")
BACKENDS = ("numpy",)


def design_params(designs: Mapping[str, ArrayLike]) -> tuple[list[Params | None], np.ndarray,
                                                              np.ndarray]:
    """The :class:`~biqs.Params` of each design of a table of parameter arrays.

    Parameters
    ----------
    designs : mapping of str to array_like (B,)
        One array per :class:`~biqs.Params` field (missing fields take the
        reference value).

    Returns
    -------
    params : list of Params or None (B,)
        None where the design is invalid.
    status : ndarray of int8 (B,)
    message : ndarray of str (B,)
    """
    unknown = set(designs) - set(PARAMETERS)
    if unknown:
        name = sorted(unknown)[0]
        raise ParameterError(f"unknown design parameter {name!r}; the parameters are "
                             f"{', '.join(PARAMETERS)}", field=name, limit=PARAMETERS)
    columns = {k: np.atleast_1d(np.asarray(v)) for k, v in designs.items()}
    sizes = {v.shape[0] for v in columns.values()}
    if len(sizes) > 1:
        raise ParameterError(f"design parameters of different lengths: "
                             f"{ {k: v.shape[0] for k, v in columns.items()} }", field="designs")
    size = sizes.pop() if sizes else 0
    params: list[Params | None] = []
    status = np.zeros(size, dtype=np.int8)
    message = np.full(size, "", dtype=object)
    for i in range(size):
        values = {k: v[i].item() for k, v in columns.items()}
        if "n" in values:
            values["n"] = int(round(values["n"]))
        try:
            params.append(Params(**values))
        except ParameterError as exc:
            params.append(None)
            status[i], message[i] = STATUS_INVALID_DESIGN, str(exc)
    return params, status, message


def _model(params: list[Params], isolator: str, form: str):
    return SMD.equivalent(params) if isolator == "smd" else BIQS(params, form=form)


def _stroke(model, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``max_abs_u`` and ``stroke_margin`` from a history of ``u`` (T, B)."""
    top, bottom = np.fmax.reduce(u, axis=0), np.fmin.reduce(u, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        used = np.maximum(top / model.u_max, bottom / model.u_min)
    bounded = np.isfinite(model.u_max) & np.isfinite(model.u_min)
    return np.maximum(top, -bottom) + 0.0, np.where(bounded, 1.0 - used, np.nan)


def impulse_metrics(designs: Mapping[str, ArrayLike], *, isolator: str = "biqs",
                    form: str = "exact", impulse: float = 0.6, on: str = "m1",
                    t_end: float = 10.0, dt: float = 0.005, backend: str = "numpy"
                    ) -> MetricBatch:
    """Impulse metrics (Section 4.6) and stroke of ``B`` designs.

    Parameters
    ----------
    designs : mapping of str to array_like (B,)
        Parameter arrays by :class:`~biqs.Params` field.
    isolator : {"biqs", "smd"}
        The BIQS of each design, or its equivalent SMD (``Cd = g0``, ``k = a1``).
    form : {"exact", "taylor", "taylor-linear-damping"}
        The BIQS model (ignored for the SMD).
    impulse : float
        Impulse ``I`` (N s) at ``t = 0`` (Eq. 17).
    on : {"m1", "m2"}
        The mass the impulse hits.
    t_end, dt : float
        Duration and fixed RK4 step (s).
    backend : {"numpy"}
        ``"numpy"``: the batched RK4 of :func:`biqs.impulse_response` (reference).

    Returns
    -------
    MetricBatch
        Every metric of :data:`~biqs.design.metrics.IMPULSE_METRICS`, a status
        and a message per design.
    """
    if isolator not in ISOLATORS:
        raise ParameterError(f"isolator must be one of {', '.join(ISOLATORS)}, got {isolator!r}",
                             field="isolator", value=isolator, limit=ISOLATORS)
    if on not in ("m1", "m2"):
        raise ParameterError(f"on must be 'm1' or 'm2', got {on!r}", field="on", value=on,
                             limit=("m1", "m2"))
    if backend not in BACKENDS:
        raise ParameterError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}",
                             field="backend", value=backend, limit=BACKENDS)
    params, status, message = design_params(designs)
    values = {m.name: np.full(status.size, np.nan) for m in IMPULSE_METRICS}
    todo = [i for i in range(status.size) if status[i] == STATUS_OK]
    kwargs = {"impulse": impulse, "impulse_m2": 0.0} if on == "m1" else \
        {"impulse": 0.0, "impulse_m2": impulse}
    while todo:
        model = _model([params[i] for i in todo], isolator, form)
        try:
            r = impulse_response(model, t_end=t_end, dt=dt, progress=False, **kwargs)
        except GeometryLimitError as exc:
            # that design stops alone; the others run again without it
            k = 0 if exc.design is None else exc.design
            bad = todo[k]
            status[bad] = STATUS_LINKAGE_LIMIT
            message[bad] = str(model.design(k).limit_error(exc.u, t=exc.t)) if len(todo) > 1 \
                else str(exc)
            todo.remove(bad)
            continue
        for name, value in r.metrics.as_dict().items():
            values[name][todo] = value
        u = r.y1 - r.y2
        values["max_abs_u"][todo], values["stroke_margin"][todo] = _stroke(model, u.reshape(
            u.shape[0], -1))
        break
    return MetricBatch(values=values, status=status, message=message.astype(str))
