"""Periodic response to ``F = A cos(w t)`` by harmonic balance (paper Sections 3.2, 4.1-4.5).

:func:`frequency_response` solves the HB equations of any order for any
isolator with one of two strategies: ``strategy="sweep"`` solves at each given
frequency, each point warm-started from the previous one as a slow
experimental sweep does (it jumps at a fold; :mod:`.sweep`), and
``strategy="continuation"`` follows the solution curve by pseudo-arclength
through folds (:mod:`biqs.solvers.continuation`).  The
:class:`FrequencyResponse` holds amplitudes (half peak-to-peak), first-harmonic
magnitudes, mean offsets, the displacement transmissibility
``T_d = A_y2 / A_y1`` (Section 4.4.4), the HB coefficients, the residual and
the Floquet stability of every point (Hill's method by default,
:mod:`biqs.solvers.stability`), its bifurcations located and typed
(:mod:`biqs.solvers.bifurcations`), and owns its summaries: peaks and maxima
refined between the points (:mod:`.curves`), the text and JSON the CLI prints,
CSV columns, and the comparison with long RK4 runs (:mod:`.steady_state`,
Fig. 8).  ``harmonics="auto"`` (the default) picks the converged order per curve
(:mod:`.harmonic_order`).  :func:`steady_state_amplitudes`, :class:`SteadyState` and
:func:`peaks` are re-exported here.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_positive_array, as_real, check_positive, check_positive_integer
from ..errors import ParameterError
from ..models.base import Isolator
from ..solvers.bifurcations import Bifurcation
from ..solvers.continuation import Fold
from ..solvers.harmonic_balance import HarmonicBalance
from ..solvers.nonlinear import SOLVERS
from ..solvers.progress import Progress
from ..solvers.stability import STABILITY_METHODS, is_stable, multipliers
from .bifurcation_search import curve_bifurcations
from .curves import (QUANTITIES, CurveRefiner, Peak, local_maxima, peaks,
                     response_quantities)
from .harmonic_order import AUTO_TOLERANCE, OrderSelection, select_order
from .steady_state import SteadyState, SteadyStateComparison, steady_state_amplitudes
from .path_strategy import follow_path
from .sweep import sweep

__all__ = ["FrequencyResponse", "frequency_response", "transmissibility_db", "STRATEGIES", "Peak",
           "SteadyStateComparison",
           "steady_state_amplitudes", "SteadyState", "peaks"]  # re-exported: .steady_state, .curves

STRATEGIES = ("sweep", "continuation")
#: Multiply-adds of AFT Jacobians (``points * unknowns**2 * samples``) per second on one
#: core, to estimate whether a run is long enough for a progress bar (1e8: about 2 s).
JACOBIAN_WORK_PER_SECOND = 5e7
#: The path points a continuation is assumed to take, for that estimate.
TYPICAL_PATH_POINTS = 500
#: The largest workspace (Jacobians and AFT samples of a batched solve) allowed.
MAX_WORKSPACE_BYTES = 4e9


def transmissibility_db(ratio: ArrayLike) -> np.ndarray:
    """A transmissibility (amplitude ratio) in decibels, ``20 log10 ratio``."""
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(np.asarray(ratio, dtype=float))


@dataclass(frozen=True)
class FrequencyResponse:
    """A frequency response (arrays of shape (P,), coefficients (P, 2 (2N+1))).

    Attributes
    ----------
    omega : forcing frequencies (for continuation: the path, turning back at folds)
    amplitude_y1, amplitude_y2 : half peak-to-peak amplitudes of ``y1``, ``y2``
    first_harmonic_y1, first_harmonic_y2 : magnitudes of the first harmonic
    mean_y1, mean_y2 : constant terms (mean offsets)
    transmissibility : ``T_d = A_y2 / A_y1``
    coefficients : HB coefficients ``[a_0..a_2N, b_0..b_2N]`` per point
    residual_norm : ``max |R| / A`` per point
    stable : Floquet stability per point (None when not computed)
    max_multiplier : largest Floquet multiplier modulus per point
    folds : turning points (continuation), refined by the extended system
    iterations : solver iterations per point
    harmonics : the HB order used (chosen by ``harmonics="auto"`` or given)
    strategy : ``"sweep"`` or ``"continuation"``
    bifurcations : folds, period doublings and Neimark-Sacker bifurcations located on
        the curve (:class:`~biqs.solvers.bifurcations.Bifurcation`), in path order
    stability_method : ``"hill"``, ``"floquet"`` or None (how ``stable`` was computed)
    order_selection : what ``harmonics="auto"`` tried (None for an explicit order)
    """

    omega: np.ndarray
    amplitude_y1: np.ndarray
    amplitude_y2: np.ndarray
    first_harmonic_y1: np.ndarray
    first_harmonic_y2: np.ndarray
    mean_y1: np.ndarray
    mean_y2: np.ndarray
    transmissibility: np.ndarray
    coefficients: np.ndarray
    residual_norm: np.ndarray
    stable: np.ndarray | None
    max_multiplier: np.ndarray | None
    folds: tuple[Fold, ...]
    iterations: np.ndarray
    harmonics: int
    samples: int
    force_amplitude: float
    strategy: str
    solver: str
    message: str
    model: Isolator = field(repr=False, compare=False)
    bifurcations: tuple[Bifurcation, ...] = ()
    stability_method: str | None = None
    order_selection: OrderSelection | None = None
    _refined: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def transmissibility_db(self) -> np.ndarray:
        """``20 log10 T_d`` in dB (0 dB: as much motion as the capture mechanism's)."""
        return transmissibility_db(self.transmissibility)

    @property
    def method(self) -> str:
        """Deprecated alias of :attr:`strategy`."""
        warnings.warn("FrequencyResponse.method is deprecated; use .strategy", DeprecationWarning,
                      stacklevel=2)
        return self.strategy

    def _refiner(self) -> CurveRefiner:
        if "refiner" not in self._refined:
            hb = HarmonicBalance(self.model, self.harmonics, self.force_amplitude, self.samples)
            self._refined["refiner"] = CurveRefiner(
                hb, self.omega, self.coefficients, along_path=self.strategy == "continuation",
                stability=self.stability_method)
        return self._refined["refiner"]

    def _values(self, quantity: str) -> np.ndarray:
        if quantity not in QUANTITIES:
            raise ParameterError(f"quantity must be one of {', '.join(QUANTITIES)}, "
                                 f"got {quantity!r}")
        return getattr(self, quantity)

    def _local_peaks(self, quantity: str) -> tuple[Peak, ...]:
        key = ("peaks", quantity)
        if key not in self._refined:
            idx = local_maxima(self._values(quantity))
            self._refined[key] = tuple(self._refiner().maximum_near(quantity, int(k)) for k in idx)
        return self._refined[key]

    def peaks(self, quantity: str = "amplitude_y1", omega_min: float | None = None,
              omega_max: float | None = None) -> tuple[Peak, ...]:
        """Local maxima of ``quantity`` (interior ones), refined between the points.

        On a continuation path the maxima are along the path (a branch that
        turns back can have its own).  ``omega_min``/``omega_max`` keep the
        peaks whose refined frequency lies in that range (e.g. to skip the
        rise towards ``omega -> 0`` of a free-floating system).

        Parameters
        ----------
        quantity : {"amplitude_y1", "amplitude_y2", "transmissibility"}
        omega_min, omega_max : float, optional

        Examples
        --------
        >>> import biqs, numpy as np
        >>> f = biqs.frequency_response(biqs.SMD.equivalent(biqs.Params()), np.linspace(4, 9, 11))
        >>> p = f.peaks()[0]
        >>> p.refined, round(p.omega, 4)
        (True, 6.8287)
        """
        lo = -np.inf if omega_min is None else omega_min
        hi = np.inf if omega_max is None else omega_max
        return tuple(p for p in self._local_peaks(quantity) if lo <= p.omega <= hi)

    def maximum(self, quantity: str = "transmissibility") -> Peak:
        """The global maximum of ``quantity`` over the curve, refined between the points.

        A maximum at an end point of the frequency range is reported with
        ``boundary=True`` (the quantity still rises beyond the range).
        """
        key = ("maximum", quantity)
        if key not in self._refined:
            values = self._values(quantity)
            candidates = list(self._local_peaks(quantity))
            ends = (0, values.size - 1)
            if values.size < 3 or not candidates or np.nanargmax(values) in ends:
                k = int(np.nanargmax(values))
                candidates.append(self._refiner().maximum_near(quantity, k))
            self._refined[key] = max(candidates, key=lambda p: p.value)
        return self._refined[key]

    def summary(self) -> dict:
        """The curve in plain numbers (JSON): refined peaks, maxima and folds, diagnostics.

        Keys: ``peaks_y1``, ``peaks_y2`` (lists of ``{"omega", "amplitude",
        "refined", "stable"}``), ``max_transmissibility`` and ``maxima`` (one
        per quantity: ``{"omega", "value", "refined", "boundary", "stable"}``),
        ``folds`` (``{"omega", "kind", "refined"}``), ``bifurcations``
        (:meth:`Bifurcation.as_dict <biqs.solvers.bifurcations.Bifurcation.as_dict>`),
        ``unstable_points``, ``stability`` (the method), ``max_residual``, ``points``,
        ``harmonics``, ``samples``, ``order_selection`` (None or
        :meth:`OrderSelection.as_dict <biqs.analysis.harmonic_order.OrderSelection.as_dict>`),
        ``strategy``, ``solver``, ``message``.
        """
        def peak_list(quantity: str) -> list[dict]:
            return [{"omega": p.omega, "amplitude": p.value, "refined": p.refined,
                     "stable": p.stable} for p in self.peaks(quantity)]

        maxima = {q: self.maximum(q).as_dict() for q in QUANTITIES}
        return {
            "peaks_y1": peak_list("amplitude_y1"), "peaks_y2": peak_list("amplitude_y2"),
            "max_transmissibility": maxima["transmissibility"], "maxima": maxima,
            "folds": [{"omega": fd.omega, "kind": fd.kind, "refined": fd.refined}
                      for fd in self.folds],
            "bifurcations": [bf.as_dict() for bf in self.bifurcations],
            "unstable_points": int(np.sum(~self.stable)) if self.stable is not None else None,
            "stability": self.stability_method, "max_residual": float(np.max(self.residual_norm)),
            "points": int(self.omega.size), "harmonics": self.harmonics, "samples": self.samples,
            "order_selection": (None if self.order_selection is None
                                else self.order_selection.as_dict()),
            "strategy": self.strategy, "solver": self.solver, "message": self.message,
        }

    def summary_lines(self, label: str = "") -> list[str]:
        """The summary as text lines (what ``biqs frf`` prints), headed by ``label``."""
        s = self.summary()

        def tag(refined: bool, boundary: bool = False) -> str:
            return ("refined" if refined else "grid value, next to a jump") + \
                (", at the end of the range" if boundary else "")

        lines = [f"{label.upper() + ': ' if label else ''}{s['points']} points, "
                 f"HB{s['harmonics']} ({s['strategy']}), max residual {s['max_residual']:.2e}, "
                 f"{s['message']}"]
        chosen = self.order_selection
        if chosen is not None:
            last = [t for t in chosen.trials if t.against == "harmonics"][-1]
            lines.append(f"  order chosen (harmonics='auto'): N = {chosen.harmonics}, amplitudes "
                         f"change by {last.change:.2g} with N + 2 "
                         f"({'<=' if chosen.converged else '>'} {chosen.tolerance:g}), "
                         f"{chosen.samples} AFT samples")
        for pk in s["peaks_y1"]:
            lines.append(f"  peak of A_y1: {pk['amplitude']:.6g} at omega = {pk['omega']:.6g} "
                         f"({tag(pk['refined'])})")
        mt = s["max_transmissibility"]
        lines.append(f"  max T_d: {mt['value']:.6g} at omega = {mt['omega']:.6g} "
                     f"({tag(mt['refined'], mt['boundary'])})")
        for fd in s["folds"]:
            lines.append(f"  fold ({fd['kind']}) at omega = {fd['omega']:.10g} "
                         f"({tag(fd['refined'])})")
        for bf in self.bifurcations:
            if bf.kind != "fold":
                mu = bf.critical_multiplier
                lines.append(f"  {bf.kind} at omega = {bf.omega:.10g}, A_y1 = "
                             f"{bf.amplitude_y1:.6g} (multiplier {mu.real:.6g}{mu.imag:+.6g}j)")
        return lines

    def compare_steady_state(self, points: int, **options) -> SteadyStateComparison:
        """The Fig. 8 check: RK4 steady states at ``points`` frequencies across the curve.

        The frequencies are evenly spaced over the curve's range; the HB
        amplitudes there are interpolated between the curve's points (sorted by
        ``omega``).  ``options`` go to :func:`steady_state_amplitudes`.
        """
        n = check_positive_integer("points", points)
        steady = steady_state_amplitudes(self.model, np.linspace(self.omega.min(), self.omega.max(),
                                                                 n), self.force_amplitude, **options)
        order = np.argsort(self.omega)
        at = [np.interp(steady.omega, self.omega[order], v[order])
              for v in (self.amplitude_y1, self.amplitude_y2)]
        return SteadyStateComparison(steady=steady, hb_amplitude_y1=at[0], hb_amplitude_y2=at[1])

    def as_columns(self, prefix: str = "", amplitudes_only: bool = False
                   ) -> dict[str, np.ndarray]:
        """Per-point columns (for CSV), each of shape ``(P,)``.

        Parameters
        ----------
        prefix : str
            Put before every column name (e.g. ``"smd_"`` for a second curve
            written beside the first).
        amplitudes_only : bool
            Only ``amplitude_y1``, ``amplitude_y2`` and ``transmissibility``.
        """
        if amplitudes_only:
            return {prefix + q: self._values(q) for q in QUANTITIES}
        cols = {"omega": self.omega, "amplitude_y1": self.amplitude_y1,
                "amplitude_y2": self.amplitude_y2, "transmissibility": self.transmissibility,
                "first_harmonic_y1": self.first_harmonic_y1,
                "first_harmonic_y2": self.first_harmonic_y2, "mean_y1": self.mean_y1,
                "mean_y2": self.mean_y2, "residual_norm": self.residual_norm,
                "iterations": self.iterations}
        if self.stable is not None:
            cols["stable"] = self.stable.astype(int)
            cols["max_multiplier"] = self.max_multiplier
        n = self.coefficients.shape[1] // 2
        for j in range(n):
            cols[f"a{j}"] = self.coefficients[:, j]
        for j in range(n):
            cols[f"b{j}"] = self.coefficients[:, n + j]
        return {prefix + k: v for k, v in cols.items()}


def frequency_response(model: Isolator, omega: ArrayLike, force_amplitude: float = 2.0,
                       harmonics: int | str = "auto", strategy: str = "sweep",
                       solver: str = "newton", *, samples: int | None = None, tol: float = 1e-10,
                       stability: str | bool | None = "hill", ds: float = 0.02,
                       ds_max: float = 0.2, max_points: int = 20000,
                       harmonics_tolerance: float = AUTO_TOLERANCE,
                       progress: bool | None = None, method: str | None = None
                       ) -> FrequencyResponse:
    """Periodic response of an isolator to ``F = A cos(w t)`` by harmonic balance.

    Parameters
    ----------
    model : Isolator
        One design (BIQS of any form, SMD, ...).
    omega : array_like
        Forcing frequencies (rad/s), finite and ``> 0``.  For
        ``"continuation"`` the curve is followed from ``omega[0]`` to
        ``omega[-1]`` (exactly: the last point lies on ``omega[-1]``).
    force_amplitude : float
        ``A``.
    harmonics : int or "auto"
        HB order ``N >= 1`` (the paper's method is ``N = 1``), or ``"auto"``
        (default): the smallest order whose amplitudes change by less than
        ``harmonics_tolerance`` (relative, max over the curve) when two harmonics are
        added, and for a non-polynomial model AFT samples refined likewise
        (:func:`~biqs.analysis.harmonic_order.select_order`).
    strategy : {"sweep", "continuation"}
        How the frequencies are visited (module docstring).
    solver : {"newton", "oia"}
        Nonlinear solver of the sweep (continuation always uses Newton on the
        bordered system).
    samples : int, optional
        AFT samples per period.
    tol : float
        Residual tolerance, relative to ``A``.
    stability : {"hill", "floquet"} or None
        How the Floquet multipliers are computed: Hill's method from the HB
        Jacobian (default) or the RK4 monodromy matrix (the reference,
        :mod:`biqs.solvers.stability`); None skips them (and the period
        doublings and Neimark-Sacker bifurcations).  True means ``"hill"``,
        False None.
    ds, ds_max, max_points
        Continuation: first and largest arclength step, most path points.
    harmonics_tolerance : float
        The convergence tolerance of ``harmonics="auto"``.
    progress : bool or None
        A tqdm bar on stderr counting the points solved: True always, False
        never, None (default) only when stderr is a terminal and the work is
        long (:data:`~biqs.solvers.progress.LONG_RUN_SECONDS`).
    method : str, optional
        Deprecated alias of ``strategy`` (DeprecationWarning).

    Raises
    ------
    ParameterError, ConvergenceError, GeometryLimitError
    """
    if method is not None:
        warnings.warn("frequency_response(method=...) is deprecated; use strategy=...",
                      DeprecationWarning, stacklevel=2)
        strategy = method
    omega = as_positive_array("omega", omega)
    A = as_real("force_amplitude", force_amplitude)
    if A == 0.0:
        raise ParameterError("force_amplitude must be non-zero", field="force_amplitude", value=A)
    auto = isinstance(harmonics, str)
    if auto and harmonics != "auto":
        raise ParameterError(f"harmonics must be a positive integer or 'auto', got {harmonics!r}",
                             field="harmonics", value=harmonics)
    N = 1 if auto else check_positive_integer("harmonics", harmonics)
    if strategy not in STRATEGIES:
        raise ParameterError(f"strategy must be one of {', '.join(STRATEGIES)}, got {strategy!r}")
    if solver not in SOLVERS:
        raise ParameterError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
    check_positive("tol", tol)
    check_positive("harmonics_tolerance", harmonics_tolerance)
    stability = ("hill" if stability else None) if isinstance(stability, bool) else stability
    if stability is not None and stability not in STABILITY_METHODS:
        raise ParameterError(f"stability must be one of {', '.join(STABILITY_METHODS)} or None, "
                             f"got {stability!r}", field="stability", value=stability)
    hb = HarmonicBalance(model, N, A, samples)
    batch = omega.size if strategy == "sweep" else 1
    need = batch * (8.0 * 4 * hb.size**2 + 8.0 * 8 * hb.basis.samples)
    if need > MAX_WORKSPACE_BYTES:
        raise ParameterError(
            f"harmonics = {N} with {omega.size} frequencies needs about {need / 1e9:.3g} GB of "
            f"Jacobians, more than the limit of {MAX_WORKSPACE_BYTES / 1e9:g} GB; use fewer "
            "frequencies per call or a lower order")
    points = omega.size if strategy == "sweep" else TYPICAL_PATH_POINTS
    bar = Progress(progress, omega.size if strategy == "sweep" and not auto else None,
                   points * hb.size**2 * hb.basis.samples / JACOBIAN_WORK_PER_SECOND
                   * (10 if auto else 1), desc="frequency response", unit="point")
    solved: Callable | None = (lambda n=1, *_: bar.advance(n)) if bar.enabled else None

    def solve(hb_: HarmonicBalance) -> tuple:
        if strategy == "sweep":
            X_, iters_ = sweep(hb_, omega, solver, tol, on_points=solved)
            hb_.check_orbit(X_, omega)
            return X_, omega, iters_, (), "ok"
        return follow_path(hb_, omega, tol, ds, ds_max, max_points,
                             (lambda _w: bar.advance(1)) if bar.enabled else None)

    selection = None
    with bar:
        if auto:
            hb, (X, w, iters, folds, message), selection = select_order(
                model, A, solve, strategy == "continuation", tol, harmonics_tolerance, samples)
        else:
            X, w, iters, folds, message = solve(hb)
    R = hb.evaluate(X, w, jacobian=False).residual
    residual = np.max(np.abs(R), axis=1) / abs(A)
    a, b = hb.split(X)
    mu = stable = mult = None
    if stability is not None:
        mu = multipliers(hb, X, w, stability)
        mult = np.max(np.abs(mu), axis=1)
        stable = is_stable(mu)
    folds, bifurcations = curve_bifurcations(hb, X, w, mu, folds, strategy == "continuation",
                                             stability)
    q = response_quantities(hb, X)
    return FrequencyResponse(
        omega=w, amplitude_y1=q["amplitude_y1"], amplitude_y2=q["amplitude_y2"],
        first_harmonic_y1=np.hypot(a[:, 1], a[:, 2]), first_harmonic_y2=np.hypot(b[:, 1], b[:, 2]),
        mean_y1=a[:, 0].copy(), mean_y2=b[:, 0].copy(), transmissibility=q["transmissibility"],
        coefficients=X,
        residual_norm=residual, stable=stable, max_multiplier=mult, folds=folds,
        iterations=np.asarray(iters), harmonics=hb.harmonics, samples=hb.basis.samples,
        force_amplitude=A, strategy=strategy, solver=solver if strategy == "sweep" else "newton",
        message=message, model=model, bifurcations=bifurcations, stability_method=stability,
        order_selection=selection)

