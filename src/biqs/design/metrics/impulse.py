"""Impulse (or any load's) metrics of many designs, without keeping their time histories.

:func:`impulse_metrics` is the entry point of design studies for the response
to a capture load: the ideal impulse of Eq. (17), a finite pulse, or a
measured force history (:mod:`biqs.design.metrics.load`).  It checks the
designs and the load once and fills the metrics of Section 4.6 and the stroke
by one of two backends that give the same numbers to 1e-12 relative
(:mod:`biqs.design.metrics.responses`):

* ``"numpy"``, the reference: the batched RK4 of :func:`biqs.impulse_response`
  or :func:`biqs.transient_response`, which keeps the histories;
* ``"compiled"``: the compiled RK4 of :mod:`biqs.solvers.time.rk4_kernel`,
  the same steps streaming the same metrics without histories, on every
  numba thread, for every isolator (its force is the model's law);
* ``"auto"`` (the default): :func:`biqs._jit.resolve_backend` decides, from
  whether the kernel is compiled on this machine and the numpy path's
  estimated time.

A design that leaves the linkage's valid range gets
:attr:`~biqs.status.Status.LINKAGE_LIMIT`, NaN metrics and the message of
:meth:`~biqs.models.base.Isolator.limit_error`, and does not stop the others;
one that has not decayed by ``t_end`` gets :attr:`~biqs.status.Status.NOT_DECAYED`
(``decay_time`` NaN, the other metrics kept); an invalid design (a parameter
out of range) gets :attr:`~biqs.status.Status.INVALID_DESIGN`.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np
from numpy.typing import ArrayLike

from ... import _jit
from ..._validation import as_real_array, check_positive, plain
from ...analysis.time.impulse import MASSES
from ...errors import ParameterError
from ...models.loads import ForceHistory
from ...params import Params
from ...solvers.progress import estimated_seconds
from ...solvers.time.integrator import DEFAULT_DT, check_step_size
from ...status import Status
from ...models.concept_spec import Concept, as_concept
from .catalogue import IMPULSE_METRICS, PARAMETERS, MetricBatch
from .load import DesignLoad
from .responses import compiled_metrics, numpy_metrics
from .srs import SrsSettings

__all__ = ["impulse_metrics", "design_params", "KERNEL_MODULE"]

#: The kernel module of the compiled backend.
KERNEL_MODULE = "biqs.solvers.time.rk4_kernel"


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
            status[i], message[i] = Status.INVALID_DESIGN, str(exc)
    return params, status, message


def _steps(t_end: float, dt: float) -> int:
    """Number of fixed steps, as :func:`biqs.solvers.integrate` counts (and checks) them."""
    t_end = check_positive("t_end", float(as_real_array("t_end", t_end, max_ndim=0)))
    dt = check_positive("dt", float(as_real_array("dt", dt, max_ndim=0)))
    if dt > t_end:
        raise ParameterError(f"dt = {plain(dt)} must not exceed t_end = {plain(t_end)}",
                             field="dt", value=dt, limit=t_end)
    return int(math.ceil(t_end / dt - 1e-9))


def impulse_metrics(designs: Mapping[str, ArrayLike], *, isolator: str | Concept = "biqs",
                    form: str = "exact", impulse: ArrayLike = 0.6, impulse_on: str = "m1",
                    t_end: float = 10.0, dt: float = DEFAULT_DT, backend: str = "auto",
                    kind: str = "impulse", duration: ArrayLike | None = None,
                    history: ForceHistory | None = None, srs: SrsSettings | None = None
                    ) -> MetricBatch:
    """Impulse (or any load's) metrics (Section 4.6) and stroke of ``B`` designs.

    Parameters
    ----------
    designs : mapping of str to array_like (B,)
        Parameter arrays by name: the design parameters of the concept
        (:func:`~biqs.models.concepts.design_parameters`; for the BIQS the
        :class:`~biqs.Params` fields); a parameter left out takes its default.
    isolator : str or Concept
        A concept of :data:`~biqs.models.concepts.CONCEPTS` (``"smd"`` of
        designs naming a BIQS-only parameter: the equivalent SMD of each,
        ``Cd = g0``, ``k = a1``), or a :class:`~biqs.models.concept_spec.Concept`
        with its options (a custom force, a stroke).
    form : {"exact", "taylor", "taylor-linear-damping"}
        The BIQS model (ignored by the other concepts).
    impulse : float or array_like (B,)
        Impulse ``I`` (N s), one for all designs or one each: of the ideal
        impulse at ``t = 0`` (Eq. 17), or of the pulse.
    impulse_on : {"m1", "m2"}
        The mass the load acts on.
    t_end, dt : float
        Duration and fixed RK4 step (s).
    backend : {"auto", "numpy", "compiled"}
        ``"numpy"``: the batched RK4 of :func:`biqs.impulse_response` /
        :func:`biqs.transient_response`, which stores the histories (the
        reference); ``"compiled"``: the compiled RK4 of
        :mod:`biqs.solvers.time.rk4_kernel`, which streams the metrics on every
        numba thread (the same numbers to 1e-12, see its tests); ``"auto"``:
        :func:`biqs._jit.resolve_backend`'s choice.
    kind : str
        The load (:data:`~biqs.design.config.load.LOAD_KINDS`): ``"impulse"``,
        the ideal impulse of Eq. (17) (the default); a pulse (``"half-sine"``,
        ``"rectangular"``, ``"triangular"``, ``"sawtooth"``, ``"haversine"``)
        of impulse ``impulse`` and duration ``duration``, an external force in
        Eq. (13) or (14) from rest (:func:`biqs.transient_response`); ``"csv"``:
        the force ``history``.
    duration : float or array_like (B,), optional
        The pulse's duration ``T`` (s), one for all designs or one each; it
        must last at least :data:`~biqs.analysis.time.transient.MIN_STEPS_PER_PULSE`
        steps, end before ``t_end`` and, for the pulses that end on a jump,
        on a multiple of ``dt``.
    history : ForceHistory, optional
        The force of ``kind="csv"`` (its ``on`` is replaced by ``impulse_on``).
    srs : SrsSettings, optional
        Also the SRS metrics (:mod:`biqs.design.metrics.srs`).

    Returns
    -------
    MetricBatch
        Every metric of :data:`~biqs.design.metrics.catalogue.IMPULSE_METRICS` (and of
        ``srs``), a status and a message per design (an invalid design, one the
        concept refuses, gets :attr:`~biqs.status.Status.INVALID_DESIGN`).  The metrics are taken
        from the load's onset, ``decay_time`` counted from it
        (:class:`~biqs.analysis.time.impulse.ImpulseMetrics`).

    Notes
    -----
    The backends agree to 1e-12 relative (tests/validation/test_kernel_agreement.py;
    bit for bit when ``kb > 0``).  The kernel takes each design in its own
    coordinates: relative and centre of mass when ``kb = 0``, ``[y1, y2, y1', y2']``
    when ``kb > 0``.  The numpy path takes the full coordinates for every design
    of a batch in which any ``kb > 0``; for its ``kb = 0`` designs it then loses
    digits in ``y_i - v_d t`` (``v_d t`` far larger than the vibration) and
    differs from itself run on those designs alone by about 2e-12, the kernel
    by the same.

    Raises
    ------
    ParameterError
        An unknown isolator, mass, backend, load or design parameter; ``t_end``
        or ``dt`` not positive, ``dt > t_end``, or ``dt`` beyond the RK4
        stability limit of a design (:func:`~biqs.solvers.time.integrator.check_step_size`).
    """
    concept = as_concept(isolator, form)
    if impulse_on not in MASSES:
        raise ParameterError(f"impulse_on must be 'm1' or 'm2', got {impulse_on!r}",
                             field="impulse_on", value=impulse_on, limit=MASSES)
    _jit.check_backend(backend)
    batch = concept.build(designs)
    status, message = np.array(batch.status), np.array(batch.message, dtype=object)
    todo = [int(i) for i in batch.index]
    n_steps = _steps(t_end, dt)
    t_end, dt = float(t_end), float(dt)
    load = DesignLoad.of(kind, impulse, duration, impulse_on, history, status.size, todo,
                         t_end, dt)
    metrics = IMPULSE_METRICS + (srs.metrics if srs is not None else ())
    values = {m.name: np.full(status.size, np.nan) for m in metrics}
    if todo:
        model = batch.model
        check_step_size(model, dt)
        # the kernel is compiled for each constants count; the warm-up, for the law's sizes
        chosen = _jit.resolve_backend(backend, KERNEL_MODULE, model.law,
                                      numpy_seconds=estimated_seconds(n_steps, len(todo), False),
                                      what="RK4 kernel",
                                      covered=model.packed_constants.shape[1] in model.law.sizes)
        if chosen == "compiled":
            compiled_metrics(model, todo, values, status, message, load=load, t_end=t_end,
                             dt=dt, n_steps=n_steps, srs=srs)
        else:
            numpy_metrics(lambda rows: concept.build({k: v[rows] for k, v in
                                                      batch.table.items()}).model, todo, values, status, message, load=load, t_end=t_end, dt=dt, srs=srs)
    return MetricBatch(values=values, status=status, message=message.astype(str))
