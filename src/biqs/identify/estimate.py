"""Identify an isolator from measured records: :func:`fit`.

Bounded nonlinear least squares (:func:`scipy.optimize.least_squares`, trust
region reflective) of the weighted residuals of :mod:`.problem`, whose
Jacobian is the batched central differences of
:meth:`~biqs.identify.problem.Problem.evaluate`.  So that a local minimum is
not reported as the answer, the search first screens a scrambled Sobol set of
``multistart`` points over the bounds (:class:`scipy.stats.qmc.Sobol`) in one
batched run, then runs the local search from the ``starts`` best of them (and
stops early once two runs reach the same minimum).

Each channel is weighted by its noise level: given on the record, or estimated
from the residual of a local smoother (:func:`~biqs.identify.noise.noise_level`),
or, where neither gives one (a frequency record, a noise-free record), from
the fit's own residual in a second, local pass.  The uncertainty follows
(:mod:`.uncertainty`); a frequency record's HB order is checked again at the
optimum, and the fit repeated at the new order if it changed.
"""

from __future__ import annotations

import math
import warnings
from typing import Mapping, Sequence

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import qmc

from ..errors import ParameterError, RecordError
from ..models.base import Isolator
from ..solvers.progress import Progress
from ..status import Status
from .design import DesignTable, default_bounds
from .evaluate import Evaluator
from .harmonic import converged_order
from .noise import noise_level
from .problem import Channel, Problem
from .records import FrequencyRecord, Record, TimeRecord
from .result import FitResult, LocalFit, ParameterEstimate
from .uncertainty import bootstrap_samples, covariance, identifiability_warnings

__all__ = ["fit", "MULTISTART", "STARTS"]

#: Sobol points screened by default (a power of 2).
MULTISTART = 128
#: Local searches by default.
STARTS = 3


def _free(table: DesignTable, free: Sequence[str]) -> tuple[str, ...]:
    names = (free,) if isinstance(free, str) else tuple(free)
    if not names:
        raise ParameterError("give at least one free parameter (free=[...], --free k,Cd)",
                             field="free")
    for name in names:
        if names.count(name) > 1:
            raise ParameterError(f"free parameter {name} is given twice", field="free",
                                 value=name)
        if table.parameter(name).integer:
            raise ParameterError(f"{name} takes whole numbers only; least squares fits real "
                                 f"parameters: fix {name} and fit the others", field="free",
                                 value=name)
    return names


def _bounds(table: DesignTable, free: tuple[str, ...],
            bounds: Mapping[str, tuple[float, float]] | None) -> tuple[np.ndarray, np.ndarray]:
    given = dict(bounds or {})
    for name in given:
        if name not in free:
            raise ParameterError(f"bounds are given for {name!r}, which is not a free "
                                 f"parameter ({', '.join(free)})", field="bounds", value=name)
    lo, hi = [], []
    for name in free:
        parameter, start = table.parameter(name), table.values[name]
        a, b = (float(x) for x in given[name]) if name in given else \
            default_bounds(parameter, start)
        if not (math.isfinite(a) and math.isfinite(b) and a < b):
            raise ParameterError(f"the bounds of {name} must be finite with low < high, got "
                                 f"[{a:g}, {b:g}]", field="bounds", value=(a, b))
        for x in (a, b):
            if not parameter.domain.contains(x):
                raise ParameterError(f"a bound of {name}: {parameter.domain.message(name, x)}",
                                     field="bounds", value=x)
        if not a <= start <= b:
            raise ParameterError(f"the start value {name} = {start:g} lies outside its bounds "
                                 f"[{a:g}, {b:g}]", field="bounds", value=start, limit=(a, b))
        lo.append(a)
        hi.append(b)
    return np.array(lo), np.array(hi)


def _channels(records: Sequence[Record]) -> tuple[Channel, ...]:
    """Every channel with its noise level (given, the smoother's, or provisional)."""
    out = []
    for i, record in enumerate(records):
        for name, data in record.channels.items():
            if name in record.noise:
                sigma, source = record.noise[name], "given"
            else:
                sigma = noise_level(data) if isinstance(record, TimeRecord) else None
                source = "smoother"
                if not sigma:
                    scale = float(np.sqrt(np.mean(data * data))) or 1.0
                    sigma, source = 1e-2 * scale, "residual"
            out.append(Channel(record=i, name=name, data=data, sigma=float(sigma),
                               source=source))
    return tuple(out)


def _stop_words(status: int, tol: float, max_evaluations: int) -> str:
    """Why a local search stopped, in biqs's words (from the status of
    :func:`scipy.optimize.least_squares`)."""
    if status == 0:
        return (f"the local search stopped at its limit of {max_evaluations} residual "
                "evaluations before converging")
    if status < 0:
        return "the local search could not start (improper input)"
    return {1: f"converged: the gradient of the cost fell below {tol:g}",
            2: f"converged: the cost changed by less than {tol:g} (relative) in a step",
            3: f"converged: the parameters moved by less than {tol:g} (relative) in a step",
            4: f"converged: the cost and the parameters changed by less than {tol:g} "
               "(relative) in a step",
            }.get(status, f"stopped: scipy least_squares status {status}")


def _verdict(estimates: Mapping[str, ParameterEstimate], stopped: int, tol: float,
             max_evaluations: int) -> tuple[Status, str]:
    """The fit's :class:`Status` and message: ok only for a converged search whose free
    parameters end inside their bounds with finite standard errors."""
    words = _stop_words(stopped, tol, max_evaluations)
    if stopped <= 0:
        return Status.NOT_CONVERGED, words
    bound = [p for p in estimates.values() if p.at_bound]
    unknown = [p.name for p in estimates.values()
               if not (math.isfinite(p.std) and all(map(math.isfinite, p.ci95)))]
    if not bound and not unknown:
        return Status.OK, words
    parts = []
    if bound:
        sides = ", ".join(f"{p.name} on its {_side(p)} bound" for p in bound)
        parts.append(f"the search ended with {sides}, not at a minimum inside the bounds "
                     f"(widen them or fix {'it' if len(bound) == 1 else 'them'})")
    if unknown:
        parts.append(f"the uncertainty of {', '.join(unknown)} is not finite")
    return Status.NOT_CONVERGED, "; ".join(parts)


def _side(p: ParameterEstimate) -> str:
    lo, hi = p.bounds
    return "lower" if p.value - lo < hi - p.value else "upper"


def _local(problem: Problem, z0: np.ndarray, tol: float, max_evaluations: int):
    z0 = np.clip(z0, 1e-9, 1.0 - 1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return least_squares(problem.fun, z0, jac=problem.jac, bounds=(0.0, 1.0), method="trf",
                             x_scale="jac", ftol=tol, xtol=tol, gtol=tol, max_nfev=max_evaluations)


def _search(problem: Problem, z_start: np.ndarray, multistart: int, starts: int, seed: int,
            tol: float, max_evaluations: int) -> tuple[list, int]:
    """The local runs from the best screened points, best first, and the points screened."""
    p = z_start.size
    points = z_start[None, :]
    if multistart:
        sobol = qmc.Sobol(d=p, scramble=True, seed=seed).random_base2(
            max(int(math.ceil(math.log2(multistart))), 0))
        points = np.vstack([points, sobol])
    if points.shape[0] > 1 and starts:
        R, ok = problem.residuals(points)
        cost = np.where(ok, 0.5 * np.sum(R * R, axis=1), np.inf)
        order = [int(i) for i in np.argsort(cost, kind="stable") if np.isfinite(cost[i])]
    else:
        order = [0]
    runs = []
    for index in order[:max(starts, 1)]:
        run = _local(problem, points[index], tol, max_evaluations)
        run.x0 = points[index]
        runs.append(run)
        best = min(runs, key=lambda r: r.cost)
        agree = [r for r in runs if abs(r.cost - best.cost) <= 1e-6 * best.cost + 1e-12
                 and np.max(np.abs(r.x - best.x)) < 1e-3]
        if len(agree) >= 2:
            break
    runs.sort(key=lambda r: r.cost)
    return runs, points.shape[0] - 1 if multistart else 0


def fit(model: Isolator, records: Record | Sequence[Record], free: Sequence[str],
        bounds: Mapping[str, tuple[float, float]] | None = None, *,
        multistart: int = MULTISTART, starts: int = STARTS, seed: int = 0,
        bootstrap: int = 0, dt: float | None = None, tol: float = 1e-8,
        max_evaluations: int = 100, progress: bool | None = None) -> FitResult:
    """Fit the free parameters of an isolator to measured records.

    Parameters
    ----------
    model : Isolator
        One design of any concept (BIQS of any form, SMD, QZS, geometric damping,
        polynomial, custom): the concept, the fixed parameters' values and the
        free parameters' start values.
    records : TimeRecord, FrequencyRecord or a sequence of them
        Time records (an impulse or a measured force) and frequency records
        (a sweep at a force amplitude), fitted together.
    free : sequence of str
        The parameters to identify (design parameters of the concept, e.g.
        ``["k", "Cd"]``; not an integer one).
    bounds : mapping of str to (float, float), optional
        Bounds of free parameters; by default the start value divided and
        multiplied by 10, within the parameter's domain.
    multistart : int
        Sobol points over the bounds screened before the local search (rounded up
        to a power of 2; 0: only the start).
    starts : int
        Local searches from the best screened points (the start included).
    seed : int
        Of the scrambled Sobol set and the bootstrap.
    bootstrap : int
        Bootstrap replicas (residual resampling); their percentiles then give the
        95 % intervals and their spread the standard errors.
    dt : float, optional
        The RK4 step of the time records (by default 200 steps per period of the
        fastest linear rate of the designs visited).
    tol : float
        ``ftol``, ``xtol`` and ``gtol`` of the local search.
    max_evaluations : int
        Residual evaluations per local search.
    progress : bool or None
        A bar of the designs evaluated on stderr: True always, False never, None
        on a terminal once the fit has run for a few seconds
        (:class:`~biqs.solvers.progress.Progress`).

    Returns
    -------
    FitResult

    Raises
    ------
    ParameterError
        An unknown, integer or repeated free parameter, bad bounds, a start
        value outside them.
    RecordError
        Fewer samples in all than free parameters.
    """
    records = (records,) if isinstance(records, (TimeRecord, FrequencyRecord)) else \
        tuple(records)
    if not records or not all(isinstance(r, (TimeRecord, FrequencyRecord)) for r in records):
        raise ParameterError("records must be TimeRecord or FrequencyRecord objects (read them "
                             "with biqs.identify.read_record)", field="records")
    table = DesignTable.of(model)
    names = _free(table, free)
    lo, hi = _bounds(table, names, bounds)
    total = sum(r.samples * len(r.channel_names) for r in records)
    if total <= len(names):
        raise RecordError(f"the records hold {total} samples, not more than the {len(names)} "
                          f"free parameters ({', '.join(names)}): nothing is left to estimate "
                          "the noise", field="samples", value=total, limit=len(names))
    with Progress(progress, None, 0.0, desc="fit", unit="design") as bar:
        return _fit(table, names, records, lo, hi, multistart, starts, seed, bootstrap, dt,
                    tol, max_evaluations, bar)


def _fit(table: DesignTable, names: tuple[str, ...], records: tuple, lo: np.ndarray,
         hi: np.ndarray, multistart: int, starts: int, seed: int, bootstrap: int,
         dt: float | None, tol: float, max_evaluations: int, bar: Progress) -> FitResult:
    """:func:`fit` of checked input, its evaluations counted on ``bar``."""
    theta0 = np.array([table.values[n] for n in names])
    corners = lo + (hi - lo) * np.array([[(i >> j) & 1 for j in range(len(names))]
                                         for i in range(2 ** min(len(names), 6))])
    evaluator = Evaluator.build(table, names, records, theta0, corners, dt)
    problem = Problem(evaluator, _channels(records), lo, hi, bar=bar)
    runs, screened = _search(problem, problem.unit(theta0), multistart, starts, seed, tol,
                             max_evaluations)
    best = runs[0]
    notes = []
    if any(c.source == "residual" for c in problem.channels):
        best = _reweight(problem, best, tol, max_evaluations)
    theta_best = problem.theta(best.x)
    if dt is None and not evaluator.steps_fine_for(theta_best):
        fine = Evaluator.build(table, names, records, theta_best, corners)
        notes.append(f"the RK4 step of the start design is coarse for the optimum: fitted "
                     f"again with dt = {min(s for s in fine.steps if s):.4g} s")
        problem.evaluator = evaluator = evaluator.with_steps(fine.steps)
        problem._cache.clear()
        best = _local(problem, best.x, tol, max_evaluations)
    orders = tuple(None if o is None else converged_order(evaluator.model(problem.theta(best.x)),
                                                          r)
                   for o, r in zip(evaluator.orders, records))
    if orders != evaluator.orders:
        notes.append(f"the HB order at the optimum differs from the start's "
                     f"({evaluator.orders} -> {orders}): fitted again at the new order")
        problem.evaluator = evaluator.with_orders(orders)
        problem._cache.clear()
        best = _local(problem, best.x, tol, max_evaluations)
    return _result(problem, table, names, records, best, runs, screened, notes, bootstrap,
                   seed, tol, max_evaluations)


def _reweight(problem: Problem, best, tol: float, max_evaluations: int):
    """The noise levels that only the residual gives, from it, and the fit again with them."""
    r = problem.fun(best.x)
    channels = []
    for c, where in zip(problem.channels, problem.slices):
        if c.source == "residual":
            rms = float(np.sqrt(np.mean((r[where] * c.sigma) ** 2)))
            c = Channel(c.record, c.name, c.data, rms if rms > 0 else c.sigma, "residual")
        channels.append(c)
    problem.channels = tuple(channels)
    problem._cache.clear()
    if len(channels) == 1:
        return _rescored(problem, best)
    return _local(problem, best.x, tol, max_evaluations)


def _rescored(problem: Problem, best):
    """``best`` with its cost at the new weights (one channel: the optimum does not move)."""
    r = problem.fun(best.x)
    best.cost = 0.5 * float(r @ r)
    best.fun = r
    return best


def _result(problem: Problem, table: DesignTable, names: tuple[str, ...], records: tuple,
            best, runs: list, screened: int, notes: list, bootstrap: int, seed: int,
            tol: float, max_evaluations: int) -> FitResult:
    theta = problem.theta(best.x)
    r, J = problem.evaluate(best.x)
    span = problem.hi - problem.lo
    cov = covariance(theta, r, J / span)
    std, ci = cov.std.copy(), cov.ci95.copy()
    replicas = None
    if bootstrap:
        def refit(offset: np.ndarray) -> np.ndarray | None:
            problem.offset = offset
            problem._cache.clear()
            run = _local(problem, best.x, tol, max_evaluations)
            return problem.theta(run.x) if run.status > 0 else None
        try:
            replicas = bootstrap_samples(refit, r, problem.slices, bootstrap, seed)
        finally:
            problem.offset = None
            problem._cache.clear()
        if replicas.shape[0] >= 2:
            std = np.std(replicas, axis=0, ddof=1)
            ci = np.percentile(replicas, [2.5, 97.5], axis=0).T
    estimates = {}
    for j, name in enumerate(names):
        p = table.parameter(name)
        estimates[name] = ParameterEstimate(
            name=name, units=p.units, value=float(theta[j]), std=float(std[j]),
            ci95=(float(ci[j, 0]), float(ci[j, 1])),
            bounds=(float(problem.lo[j]), float(problem.hi[j])))
    on_bound = [e.at_bound for e in estimates.values()]
    warn = identifiability_warnings(names, cov, {rec.kind for rec in records}, on_bound)
    for est in (e for e in estimates.values() if e.at_bound):
        unknown = "" if math.isfinite(est.std) else " and its uncertainty is unknown"
        warn.append(f"{est.name} = {est.value:.6g} lies on its {_side(est)} bound{unknown}: the "
                    "records push it past the bounds, whose interval is then not valid; "
                    "widen them")
    N, p = r.size, len(names)
    chi2 = float(r @ r)
    level = math.log(max(chi2, 1e-300) / N)
    status, message = _verdict(estimates, best.status, tol, max_evaluations)
    fits = tuple(LocalFit(start=problem.theta(np.asarray(getattr(run, "x0", run.x))),
                          end=problem.theta(run.x), cost=float(run.cost), iterations=int(run.nfev),
                          message=_stop_words(run.status, tol, max_evaluations))
                 for run in runs)
    model = problem.evaluator.model(theta)
    return FitResult(
        concept=table.concept, options=dict(table.options), free=names, parameters=estimates,
        values=table.with_values(names, theta), correlation=cov.correlation,
        covariance=cov.matrix, condition=cov.condition, residual_rms=math.sqrt(chi2 / N),
        chi2=chi2, samples=N, dof=cov.dof, aic=N * level + 2 * p, bic=N * level + p * math.log(N),
        status=status, message=message, warnings=tuple(notes + warn), model=model,
        records=records, channels=problem.channels, predictions=tuple(problem.predictions(best.x)),
        fits=fits, screened=screened, evaluations=problem.evaluations, bootstrap=replicas)
