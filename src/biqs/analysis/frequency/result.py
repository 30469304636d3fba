"""The result of :func:`~biqs.analysis.frequency.response.frequency_response`: one curve.

:class:`FrequencyResponse` holds amplitudes (half peak-to-peak), first-harmonic
magnitudes, mean offsets, the displacement transmissibility
``T_d = A_y2 / A_y1`` (paper Section 4.4.4), the HB coefficients, the residual,
the Floquet stability of every point and the bifurcations, and owns its
summaries: peaks and maxima refined between the points (:mod:`.curves`), the
text and JSON the CLI prints, CSV columns, and the comparison with long RK4
runs (:mod:`.steady_state`, Fig. 8).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..._validation import check_positive_integer
from ...errors import ParameterError
from ...export import dataset, status_attrs
from ...models.base import Isolator
from ...models.loads.multitone import MultiTone
from ...solvers.bifurcations.locate import Bifurcation
from ...solvers.paths.continuation import Fold
from ...solvers.hb.balance import HarmonicBalance
from ...status import Status
from .curves import QUANTITIES, CurveRefiner, Peak, local_maxima
from .harmonic_order import OrderSelection
from .period_doubling import PeriodDoubledBranch, period_doubled_branches
from .steady_state import SteadyStateComparison, steady_state_amplitudes

__all__ = ["FrequencyResponse", "transmissibility_db"]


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
        the curve (:class:`~biqs.solvers.bifurcations.locate.Bifurcation`), in path order
    stability_method : ``"hill"``, ``"floquet"`` or None (how ``stable`` was computed)
    order_selection : what ``harmonics="auto"`` tried (None for an explicit order)
    branches : the period-2 branches born at the period doublings
        (:class:`~biqs.analysis.frequency.period_doubling.PeriodDoubledBranch`), when asked for
        (``branch_switching=True``; else see :meth:`period_doubled_branches`)
    load : the multi-tone force (:class:`~biqs.models.loads.multitone.MultiTone`; None for
        ``A cos(w t)``, whose ``A`` is ``force_amplitude``; else that is ``max |A_k|``)
    backend : the implementation that solved the sweep, ``"numpy"`` or ``"compiled"`` (the
        refinement of its maxima takes the same)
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
    load: MultiTone | None = None
    branches: tuple[PeriodDoubledBranch, ...] = ()
    backend: str = "numpy"
    _refined: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def transmissibility_db(self) -> np.ndarray:
        """``20 log10 T_d`` in dB (0 dB: as much motion as the capture mechanism's)."""
        return transmissibility_db(self.transmissibility)

    @property
    def force(self) -> float | MultiTone:
        """The force solved for: ``A`` of ``A cos(w t)``, or the :attr:`load`'s tones."""
        return self.force_amplitude if self.load is None else self.load

    def period_doubled_branches(self) -> tuple[PeriodDoubledBranch, ...]:
        """The period-2 branch of every period doubling of the curve (branch switching).

        :attr:`branches` when ``frequency_response(..., branch_switching=True)``
        computed them, else computed now (once) as it would have
        (:func:`~biqs.analysis.frequency.period_doubling.period_doubled_branches`).
        """
        if self.branches or self.stability_method is None:
            return self.branches
        if "branches" not in self._refined:
            self._refined["branches"] = period_doubled_branches(
                self._refiner().hb, self.bifurcations,
                (float(self.omega.min()), float(self.omega.max())),
                stability=self.stability_method)
        return self._refined["branches"]

    def _refiner(self) -> CurveRefiner:
        if "refiner" not in self._refined:
            hb = HarmonicBalance(self.model, self.harmonics, self.force, self.samples)
            self._refined["refiner"] = CurveRefiner(
                hb, self.omega, self.coefficients, along_path=self.strategy == "continuation",
                stability=self.stability_method, backend=self.backend)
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
            self._refined[key] = self._refiner().maxima_near(quantity, idx)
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
        (:meth:`Bifurcation.as_dict <biqs.solvers.bifurcations.locate.Bifurcation.as_dict>`),
        ``unstable_points``, ``stability`` (the method), ``max_residual``, ``points``,
        ``harmonics``, ``samples``, ``order_selection`` (None or
        :meth:`OrderSelection.as_dict <biqs.analysis.frequency.harmonic_order.OrderSelection.as_dict>`),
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
            "period_doubled_branches": [br.summary() for br in self.branches],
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
        for br in self.branches:
            stable = "" if br.stable is None else f", {int(np.sum(br.stable))} stable"
            lines.append(f"  period-2 branch from omega = {br.source.omega:.10g}: "
                         f"{br.omega.size} points{stable}, omega {br.omega.min():.6g} to "
                         f"{br.omega.max():.6g}, max A_y1 = {np.max(br.amplitude_y1):.6g} "
                         f"({br.message})")
        return lines

    @property
    def status(self) -> Status:
        """:attr:`~biqs.status.Status.OK`: a curve that cannot be computed raises instead
        (:class:`~biqs.errors.GeometryLimitError`, :class:`~biqs.errors.ConvergenceError`)."""
        return Status.OK

    def to_xarray(self):
        """The curve as an :class:`xarray.Dataset`, units and long names in the attrs.

        Dimension ``omega`` for a sweep, ``point`` (with the coordinate ``omega``)
        for a continuation path, which can turn back at folds; the HB
        coefficients on ``(…, coefficient)`` with labels ``a0..`` (``y1``) and
        ``b0..`` (``y2``); the folds on ``fold``; the settings, the status and
        ``message`` in the dataset's attrs.
        """
        dim = "omega" if self.strategy == "sweep" else "point"
        names = ("amplitude_y1", "amplitude_y2", "transmissibility", "first_harmonic_y1",
                 "first_harmonic_y2", "mean_y1", "mean_y2", "residual_norm", "iterations",
                 "stable", "max_multiplier")
        n = self.coefficients.shape[1] // 2
        data = {q: ((dim,), getattr(self, q)) for q in names}
        data["coefficients"] = ((dim, "coefficient"), self.coefficients)
        data["transmissibility_db"] = ((dim,), self.transmissibility_db)
        data["fold_omega"] = (("fold",), np.array([fd.omega for fd in self.folds], dtype=float),
                              ("rad/s", "frequency of a fold (turning point)"))
        data["fold_kind"] = (("fold",), np.array([fd.kind for fd in self.folds], dtype=str),
                             ("", "left (a minimum of omega) or right (a maximum)"))
        coords = {"omega": ((dim,), self.omega),
                  "coefficient": (("coefficient",), [f"a{j}" for j in range(n)]
                                  + [f"b{j}" for j in range(n)], ("", "HB coefficient"))}
        attrs = {"harmonics": self.harmonics, "samples": self.samples, "strategy": self.strategy,
                 "solver": self.solver, "force_amplitude": self.force_amplitude,
                 "stability_method": self.stability_method, "backend": self.backend,
                 "load": None if self.load is None else repr(self.load),
                 "bifurcations": [bf.as_dict() for bf in self.bifurcations],
                 "model": type(self.model).__name__} | status_attrs(self.status, self.message)
        return dataset(data, coords, attrs)

    def to_dataframe(self):
        """The per-point table (the CSV's columns but the coefficients) as a DataFrame."""
        ds = self.to_xarray()
        dim = "omega" if self.strategy == "sweep" else "point"
        return ds[[v for v in ds.data_vars if ds[v].dims == (dim,)]].to_dataframe()

    def compare_steady_state(self, points: int, **options) -> SteadyStateComparison:
        """The Fig. 8 check: RK4 steady states at ``points`` frequencies across the curve.

        The frequencies are evenly spaced over the curve's range; the HB
        amplitudes there are interpolated between the curve's points (sorted by
        ``omega``).  ``options`` go to :func:`steady_state_amplitudes`.
        """
        n = check_positive_integer("points", points)
        steady = steady_state_amplitudes(self.model, np.linspace(self.omega.min(), self.omega.max(),
                                                                 n), self.force, **options)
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
