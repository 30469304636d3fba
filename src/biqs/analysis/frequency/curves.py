"""Curve tools: peaks and maxima of a frequency response, refined between its points.

A grid maximum is only as good as the grid (a 1000-point sweep of 0.3-30 rad/s
puts the transmissibility peak of the reference design 7 % low).  The
:class:`CurveRefiner` re-solves the harmonic balance (Section 3.2) between the
points around a grid maximum and locates the maximum there, by the batched
refinement of :func:`~biqs.solvers.paths.refine.refine_maxima` (all the maxima
of one quantity at once):

* on a sweep, each probe is the HB solution at a fixed intermediate frequency,
  warm-started from the interpolation of its neighbours — a plain Newton solve;
* on a continuation path, each probe is the point of the path on the
  hyperplane normal to the chord through the interpolation, so that peaks and
  folds are found along the path even where it turns back.

Folds of a path are refined the same way, as extrema of ``w`` along it
(:meth:`CurveRefiner.fold`).  The result is a :class:`Peak`; ``refined`` says whether it is located to
:data:`REFINE_TOLERANCE` between the points (False only where the curve jumps
next to it, as a sweep does at a fold).  :func:`peaks` is the older grid-level
tool (parabola through three points), kept for callers of that function.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...errors import ParameterError
from ...solvers.hb.balance import HarmonicBalance
from ...solvers.paths.continuation import Fold
from ...solvers.paths.refine import (JUMP_FRACTION, OMEGA_DOWN, OMEGA_UP, PROBE_RESIDUAL,
    QUANTITY_INDEX, Candidates, curve_x_scale, quantities, refine_maxima)
from ...solvers.stability.floquet import is_stable, multipliers

__all__ = ["Peak", "CurveRefiner", "QUANTITIES", "REFINE_TOLERANCE", "JUMP_FRACTION",
           "PROBE_RESIDUAL", "curve_scaling", "local_maxima", "peaks", "response_quantities"]

#: The quantities whose peaks and maxima are reported.
QUANTITIES = tuple(QUANTITY_INDEX)
#: Relative accuracy of a refined peak's frequency: the search stops when the bracket
#: is 1e-8 of its segment, and the probes are solved to a residual of 1e-12 of the
#: force, so the value is good to ~1e-12 and the frequency to ~1e-6 of the peak's width
#: (the value's flatness at a maximum is the limit).
REFINE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Peak:
    """A maximum of one quantity of a frequency response.

    Attributes
    ----------
    quantity : str
        One of :data:`QUANTITIES`.
    omega : float
        Its frequency (rad/s).
    value : float
        The quantity there.
    refined : bool
        Located between the curve's points by re-solving the HB (to
        :data:`REFINE_TOLERANCE` relative); False when the curve jumps next to
        it and the value is the grid's.
    grid_index : int
        The curve point that was the grid maximum.
    stable : bool or None
        Floquet stability of the periodic response there (None when the
        response was solved without stability).
    boundary : bool
        The maximum is an end point of the curve (the quantity still rises
        beyond the frequency range): a maximum of the range, not of the response.
    """

    quantity: str
    omega: float
    value: float
    refined: bool
    grid_index: int
    stable: bool | None
    boundary: bool = False

    def as_dict(self) -> dict:
        """Plain numbers for JSON."""
        return {"omega": float(self.omega), "value": float(self.value),
                "refined": bool(self.refined), "boundary": bool(self.boundary),
                "stable": None if self.stable is None else bool(self.stable)}


def response_quantities(hb: HarmonicBalance, X: np.ndarray) -> dict[str, np.ndarray]:
    """The :data:`QUANTITIES` of the periodic responses with HB coefficients ``X`` (P, n).

    Half peak-to-peak amplitudes ``A_y1``, ``A_y2`` and ``T_d = A_y2 / A_y1``
    (Section 4.4.4), each of shape (P,).
    """
    q = quantities(X, hb.harmonics)
    return {name: q[:, i] for name, i in QUANTITY_INDEX.items()}


def curve_scaling(hb: HarmonicBalance, omega_start: float, omega_end: float
                  ) -> tuple[np.ndarray, float, float]:
    """``(x_scale, w_scale, f_scale)`` of the scaled curve between two frequencies.

    ``x_scale`` (n,): the linear response's size at the resonance ``hb.omega_ref``;
    ``w_scale``: the window's width; ``f_scale``: the force amplitude.
    """
    width = abs(omega_end - omega_start) or abs(omega_start)
    return curve_x_scale(hb), width, abs(hb.force_amplitude)


class CurveRefiner:
    """Refines the maxima of a solved curve (a sweep or a continuation path).

    Parameters
    ----------
    hb : HarmonicBalance
        The equations the curve solves (one design).
    omega : ndarray (P,)
        The curve's frequencies.
    coefficients : ndarray (P, n)
        Its HB coefficients.
    along_path : bool
        True for a continuation path (probes normal to the chords), False for a
        sweep (probes at fixed frequency).
    stability : {"hill", "floquet"} or None
        How the Floquet stability of each refined maximum is computed
        (:func:`~biqs.solvers.stability.floquet.multipliers`); None: not at all
        (True means ``"hill"``, False None).
    backend : {"numpy", "compiled"}
        The solver of a sweep's probes.
    """

    def __init__(self, hb: HarmonicBalance, omega: np.ndarray, coefficients: np.ndarray, *,
                 along_path: bool, stability: str | bool | None, backend: str = "numpy"
                 ) -> None:
        self.hb = hb
        self.omega = np.asarray(omega, dtype=float)
        self.X = np.asarray(coefficients, dtype=float)
        self.x_scale, self.w_scale, _ = curve_scaling(hb, self.omega[0], self.omega[-1])
        self.along_path = along_path
        self.backend = backend
        self.stability = (("hill" if stability else None) if isinstance(stability, bool)
                          else stability)

    def value(self, quantity: str, x: np.ndarray) -> float:
        """``quantity`` of the periodic response with coefficients ``x`` (n,)."""
        if quantity not in QUANTITIES:
            raise ParameterError(f"quantity must be one of {', '.join(QUANTITIES)}, "
                                 f"got {quantity!r}")
        return float(quantities(x[None], self.hb.harmonics)[0, QUANTITY_INDEX[quantity]])

    def _candidates(self, objective: int, lows: np.ndarray, counts: np.ndarray) -> Candidates:
        """The candidates of ``objective`` on the points ``lows[c] .. lows[c] + counts[c] - 1``."""
        C = lows.size
        cols = np.minimum(lows[:, None] + np.arange(3)[None, :], self.omega.size - 1)
        return Candidates(design=np.zeros(C, dtype=int), objective=np.full(C, objective),
                          omega=self.omega[cols], x=self.X[cols], count=counts,
                          x_scale=np.broadcast_to(self.x_scale, (C, self.X.shape[1])),
                          w_scale=np.full(C, self.w_scale), along_path=self.along_path)

    def maxima_near(self, quantity: str, indices) -> tuple[Peak, ...]:
        """The maximum of ``quantity`` between the points ``k - 1`` and ``k + 1`` of each
        ``k`` of ``indices``, refined (all at once)."""
        if quantity not in QUANTITIES:
            raise ParameterError(f"quantity must be one of {', '.join(QUANTITIES)}, "
                                 f"got {quantity!r}")
        P = self.omega.size
        ks = np.asarray(indices, dtype=int)
        lo, hi = np.maximum(ks - 1, 0), np.minimum(ks + 1, P - 1)
        found = refine_maxima(self.hb, self._candidates(QUANTITY_INDEX[quantity], lo,
                                                         hi - lo + 1), self.backend) \
            if P > 1 else None
        out = []
        for c, k in enumerate(ks):
            if found is None:             # a single point: nothing to refine
                x = self.X[k]
                out.append(Peak(quantity, float(self.omega[k]), self.value(quantity, x), True,
                                int(k), self._stable(x, float(self.omega[k])), boundary=True))
                continue
            node = None if found.at_node[c] < 0 else int(lo[c] + found.at_node[c])
            w = float(found.omega[c]) if node is None else float(self.omega[node])
            out.append(Peak(quantity, w, float(found.value[c]), bool(found.refined[c]), int(k),
                            self._stable(found.x[c], w), boundary=node in (0, P - 1)))
        return tuple(out)

    def maximum_near(self, quantity: str, k: int) -> Peak:
        """The maximum of ``quantity`` between the points ``k - 1`` and ``k + 1``, refined."""
        return self.maxima_near(quantity, [k])[0]

    def fold(self, fold: Fold) -> Fold:
        """``fold`` (between the points ``fold.index`` and ``+ 1``) refined: the extremum of ``w``."""
        found = refine_maxima(self.hb, self._candidates(
            OMEGA_UP if fold.kind == "right" else OMEGA_DOWN, np.array([fold.index]),
            np.array([2])), self.backend)
        if not found.refined[0] or found.at_node[0] >= 0:
            return fold
        return replace(fold, omega=float(found.omega[0]), x=found.x[0], refined=True)

    def _stable(self, x: np.ndarray, omega: float) -> bool | None:
        if self.stability is None:
            return None
        return bool(is_stable(multipliers(self.hb, x[None], np.array([omega]), self.stability))[0])


def local_maxima(values: np.ndarray) -> np.ndarray:
    """Indices ``i`` of the interior grid maxima: ``v[i-1] <= v[i] > v[i+1]``."""
    v = np.asarray(values, dtype=float)
    i = np.arange(1, v.size - 1)
    with np.errstate(invalid="ignore"):
        return i[(v[i] >= v[i - 1]) & (v[i] > v[i + 1])]


def peaks(omega: np.ndarray, values: np.ndarray, omega_min: float | None = None
          ) -> list[tuple[float, float]]:
    """Interior local maxima ``(omega, value)`` of sampled values, by a parabola through 3 points.

    A grid-level estimate for any sampled curve; the peaks of a frequency
    response refined by re-solving are :meth:`FrequencyResponse.peaks
    <biqs.analysis.frequency.response.FrequencyResponse.peaks>`.
    ``omega_min`` skips the rise towards ``omega -> 0`` of a free-floating system.
    """
    out = []
    for i in local_maxima(values):
        if omega_min is not None and omega[i] < omega_min:
            continue
        x0, x1, x2 = omega[i - 1:i + 2]
        y0, y1, y2 = values[i - 1:i + 2]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        A_ = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        B_ = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / den
        if A_ < 0:
            xv = -B_ / (2 * A_)
            C_ = y1 - A_ * x1**2 - B_ * x1
            out.append((float(xv), float(A_ * xv**2 + B_ * xv + C_)))
        else:
            out.append((float(omega[i]), float(values[i])))
    return out
