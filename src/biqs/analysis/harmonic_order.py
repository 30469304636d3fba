"""The converged HB order of a curve: ``harmonics="auto"`` (paper Section 3.2, issue 11).

The HB of order ``N`` truncates the periodic response after its ``N``-th
harmonic (Section 3.2); the paper uses ``N = 1``.  :func:`select_order` picks,
per curve, the smallest order ``N = 1, 2, 3, ...`` whose amplitudes change by
less than :data:`AUTO_TOLERANCE` when two harmonics are added::

    change(N) = max over y1, y2 of  max_k |A_{N+2}(k) - A_N(k)| / max_k A_{N+2}(k)

where ``A_N(k)`` is the half peak-to-peak amplitude at the curve's point ``k``
and ``A_{N+2}(k)`` that of the order-``N+2`` solution at the same point: for a
sweep at the same frequency, for a continuation path on the hyperplane through
the point normal to the path (each solved by Newton from the order-``N``
solution padded with zeros, so on the same branch).  For a model that is not a
polynomial (the exact BIQS, whose AFT is not exact) the AFT samples are then
doubled in the same way until the amplitudes change by less than the tolerance.
The choice is reported as an :class:`OrderSelection` (every order tried and its change).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..models.multitone import lowest_order
from ..solvers.harmonic_balance import HarmonicBalance, default_samples, half_peak_to_peak
from ..solvers.nonlinear import newton

__all__ = ["OrderTrial", "OrderSelection", "select_order", "amplitude_change", "pad_coefficients",
           "AUTO_TOLERANCE", "MAX_AUTO_HARMONICS", "COMPARISON_RESIDUAL",
           "MAX_AUTO_SAMPLES_DOUBLINGS"]

#: The relative change of the amplitudes (max over the curve) that counts as converged.
AUTO_TOLERANCE = 1e-6
#: The highest order ``harmonics="auto"`` tries (a warning if it is still not converged).
MAX_AUTO_HARMONICS = 20
#: Residual tolerance (relative to the force) of the comparison solves: tighter than a
#: curve's, so that a change below the solver's tolerance still shows.
COMPARISON_RESIDUAL = 1e-12
#: The AFT samples are doubled at most this many times.
MAX_AUTO_SAMPLES_DOUBLINGS = 4


@dataclass(frozen=True)
class OrderTrial:
    """One order tried: ``harmonics`` ``N``, AFT ``samples``, and the ``change`` of the
    amplitudes (relative, max over the curve) against ``N + 2`` (or twice the samples)."""

    harmonics: int
    samples: int
    change: float
    against: str       # "harmonics" (N + 2) or "samples" (twice the samples)


@dataclass(frozen=True)
class OrderSelection:
    """What ``harmonics="auto"`` chose and why.

    Attributes
    ----------
    harmonics, samples : int
        The order and AFT samples used.
    tolerance : float
        The change that counts as converged.
    trials : tuple of OrderTrial
        Every order (and sample count) tried, in order.
    converged : bool
        False when :data:`MAX_AUTO_HARMONICS` was reached first.
    """

    harmonics: int
    samples: int
    tolerance: float
    trials: tuple[OrderTrial, ...]
    converged: bool

    def as_dict(self) -> dict:
        """Plain numbers for JSON."""
        return {"harmonics": self.harmonics, "samples": self.samples,
                "tolerance": self.tolerance, "converged": self.converged,
                "tried": [{"harmonics": t.harmonics, "samples": t.samples,
                           "change": float(t.change), "against": t.against}
                          for t in self.trials]}


def pad_coefficients(x: np.ndarray, harmonics: int, to: int) -> np.ndarray:
    """HB coefficients (P, 2 (2N+1)) of order ``harmonics`` as order ``to >= N`` (zeros added)."""
    s, t = 2 * harmonics + 1, 2 * to + 1
    out = np.zeros(x.shape[:-1] + (2 * t,))
    out[..., :s] = x[..., :s]
    out[..., t:t + s] = x[..., s:]
    return out


def _amplitudes(hb: HarmonicBalance, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a, b = hb.split(X)
    return half_peak_to_peak(a, hb.harmonics), half_peak_to_peak(b, hb.harmonics)


def amplitude_change(hb: HarmonicBalance, X: np.ndarray, omega: np.ndarray,
                     finer: HarmonicBalance, along_path: bool, tol: float) -> float:
    """``change`` (module docstring) of the curve ``X`` (P, n) at ``omega`` (P,) against ``finer``.

    ``finer`` is the same HB with more harmonics or more AFT samples, solved to
    ``min(tol, COMPARISON_RESIDUAL)``.  A point where the finer HB does not
    converge makes the change infinite.
    """
    tol = min(tol, COMPARISON_RESIDUAL)
    Xf0 = pad_coefficients(X, hb.harmonics, finer.harmonics)
    xs, fs = finer.scales(omega)
    if along_path and omega.size > 1:
        w_scale = max(float(np.ptp(omega)), 1e-12)
        scale = np.concatenate([xs, np.full((omega.size, 1), w_scale)], axis=1)
        Z = np.concatenate([Xf0, omega[:, None]], axis=1) / scale
        chords = np.gradient(Z, axis=0)
        d = chords / np.linalg.norm(chords, axis=1, keepdims=True) / scale
        offset = np.sum(d * np.concatenate([Xf0, omega[:, None]], axis=1), axis=1)

        def fun(V: np.ndarray, idx: np.ndarray, jacobian: bool = True):
            ev = finer.evaluate(V[:, :-1], V[:, -1], jacobian=jacobian, omega_derivative=jacobian)
            if not jacobian:
                return ev.residual
            return ev.residual, np.concatenate([ev.jacobian, ev.d_omega[:, :, None]], axis=2)

        def border(V: np.ndarray, idx: np.ndarray):
            return np.sum(V * d[idx], axis=1) - offset[idx], d[idx]

        r = newton(fun, np.concatenate([Xf0, omega[:, None]], axis=1), tol=tol,
                   x_scale=scale, f_scale=fs, raise_on_failure=False, border=border)
        Xf = r.x[:, :-1]
    else:
        r = newton(finer.equations(omega), Xf0, tol=tol, x_scale=xs, f_scale=fs,
                   raise_on_failure=False)
        Xf = r.x
    if not np.all(r.success):
        return float("inf")
    change = 0.0
    for lo, hi in zip(_amplitudes(hb, X), _amplitudes(finer, Xf)):
        change = max(change, float(np.max(np.abs(hi - lo)) / max(np.max(np.abs(hi)), 1e-300)))
    return change


def select_order(model, force_amplitude: float, solve: Callable[[HarmonicBalance], tuple],
                 along_path: bool, tol: float, tolerance: float = AUTO_TOLERANCE,
                 samples: int | None = None, max_harmonics: int = MAX_AUTO_HARMONICS
                 ) -> tuple[HarmonicBalance, tuple, OrderSelection]:
    """The converged order of a curve (module docstring).

    Parameters
    ----------
    model : Isolator
    force_amplitude : float or MultiTone
        The force (a MultiTone of ``K`` tones starts the search at ``N = K``).
    solve : callable
        ``solve(hb) -> (X, omega, ...)``: the curve by the chosen strategy with the
        HB ``hb`` (coefficients (P, n) and frequencies (P,) first).
    along_path : bool
        The curve is a continuation path (compare on hyperplanes normal to it).
    tol : float
        Residual tolerance of the comparison solves.
    tolerance : float
        The change that counts as converged.
    samples : int, optional
        Fixed AFT samples (then they are not refined).

    Returns
    -------
    (hb, curve, selection)
        The HB of the order chosen, what ``solve`` returned for it, and the record.
    """
    trials: list[OrderTrial] = []
    N = lowest_order(force_amplitude)           # a multi-tone force needs N >= K
    converged = False
    while True:
        hb = HarmonicBalance(model, N, force_amplitude, samples)
        curve = solve(hb)
        finer_samples = None if samples is None else max(samples, default_samples(model, N + 2))
        finer = HarmonicBalance(model, N + 2, force_amplitude, finer_samples)
        change = amplitude_change(hb, curve[0], curve[1], finer, along_path, tol)
        trials.append(OrderTrial(N, hb.basis.samples, change, "harmonics"))
        if change <= tolerance:
            converged = True
            break
        if N >= max_harmonics:
            warnings.warn(f"harmonics='auto': the amplitudes still change by {change:.3g} "
                          f"(> {tolerance:g}) from N = {N} to N = {N + 2}; using N = {N}",
                          RuntimeWarning, stacklevel=3)
            break
        N += 1
    if samples is None and model.polynomial_degree is None:
        for _ in range(MAX_AUTO_SAMPLES_DOUBLINGS):
            M = hb.basis.samples
            finer = HarmonicBalance(model, N, force_amplitude, 2 * M - 1)
            change = amplitude_change(hb, curve[0], curve[1], finer, along_path, tol)
            trials.append(OrderTrial(N, M, change, "samples"))
            if change <= tolerance:
                break
            hb = HarmonicBalance(model, N, force_amplitude, 2 * M - 1)
            curve = solve(hb)
    return hb, curve, OrderSelection(harmonics=N, samples=hb.basis.samples, tolerance=tolerance,
                                     trials=tuple(trials), converged=converged)
