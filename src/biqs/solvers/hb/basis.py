"""The harmonic basis of the harmonic balance (paper Section 3.2) and orbit amplitudes.

:class:`HarmonicBasis` holds, for an order ``N`` and ``M`` samples per period,
the synthesis and analysis matrices of the alternating frequency-time (AFT)
scheme and the derivative operators on the coefficients
``[c_0, c_1 cos, c_1 sin, ..., c_N sin]``; :func:`default_samples` chooses
``M`` from the Isolator contract (exact AFT for polynomial forces);
:func:`half_peak_to_peak` measures the amplitude of an orbit (Section 4.4.4).
:mod:`biqs.solvers.hb.balance` builds the equations on this basis.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from ..._validation import check_positive_integer
from ...errors import ParameterError
from ...models.base import Isolator
from .jacobian import product_tensor

__all__ = ["HarmonicBasis", "shared_basis", "default_samples", "half_peak_to_peak", "amplitude_grid",
           "candidate_margin", "parabola_offset", "AMPLITUDE_SAMPLES", "POLISH_STEPS", "POLISH_CLIP"]


def default_samples(model: Isolator, harmonics: int) -> int:
    """AFT samples per period ``M`` for an HB of order ``N = harmonics``.

    When ``Q(u, u')`` is a polynomial of total degree ``d``
    (:attr:`~biqs.models.base.Isolator.polynomial_degree`), ``Q`` and its
    derivatives along an orbit of order ``N`` are trigonometric polynomials of
    order at most ``d N``; their projection onto the harmonics ``0..N`` is free
    of aliasing, hence exact, for ``M >= (d + 1) N + 1``, and so are the
    harmonics ``0..2N`` of ``dQ/du`` and ``dQ/du'`` (order ``(d - 1) N``) that
    the Jacobian and Hill's matrix take.  The default is that bound,
    ``max(d + 1, 2) N + 1`` (``5N + 1`` for every BIQS Taylor form, ``d = 4``;
    ``2N + 1`` for a linear model): the residual is then the exact Galerkin
    residual, the same as on any finer grid to rounding.  A model that is not
    polynomial (the exact BIQS) gets ``32N + 1``, whose accuracy is tested.
    """
    degree = model.polynomial_degree
    if degree is None:
        return 32 * harmonics + 1
    return max(degree + 1, 2) * harmonics + 1


@dataclass(frozen=True)
class HarmonicBasis:
    """The HB sampling grid as data: synthesis, projection and derivative matrices.

    Attributes
    ----------
    harmonics : int
        Order ``N``.
    samples : int
        AFT samples ``M`` per period.
    """

    harmonics: int
    samples: int

    def __post_init__(self) -> None:
        check_positive_integer("harmonics", self.harmonics)
        check_positive_integer("samples", self.samples)
        if self.samples < 2 * self.harmonics + 1:
            raise ParameterError(f"samples must be >= 2 N + 1 = {2 * self.harmonics + 1}, "
                                 f"got {self.samples}")

    @property
    def size(self) -> int:
        """Coefficients per coordinate, ``2N + 1``."""
        return 2 * self.harmonics + 1

    @cached_property
    def phases(self) -> np.ndarray:
        """``theta_j = 2 pi j / M``."""
        return 2 * np.pi * np.arange(self.samples) / self.samples

    @cached_property
    def synthesis(self) -> np.ndarray:
        """``E`` of shape ``(M, 2N+1)``: values on the grid from coefficients."""
        return self.synthesis_at(self.phases)

    def synthesis_at(self, theta: np.ndarray) -> np.ndarray:
        """Synthesis matrix at arbitrary phases ``theta`` (shape ``(len(theta), 2N+1)``)."""
        i = np.arange(1, self.harmonics + 1)
        E = np.empty((theta.size, self.size))
        E[:, 0] = 1.0
        E[:, 1::2] = np.cos(np.outer(theta, i))
        E[:, 2::2] = np.sin(np.outer(theta, i))
        return E

    @cached_property
    def projection(self) -> np.ndarray:
        """``P`` of shape ``(2N+1, M)``: Galerkin coefficients from samples (``P E = I``)."""
        P = 2.0 * self.synthesis.T / self.samples
        P[0] *= 0.5
        return P

    @cached_property
    def derivative(self) -> np.ndarray:
        """``D1``: coefficients of ``dy/d(theta)`` (multiply by ``w`` for ``d/dt``)."""
        D = np.zeros((self.size, self.size))
        for i in range(1, self.harmonics + 1):
            c, s = 2 * i - 1, 2 * i
            D[c, s] = i      # d/dθ (s sin iθ) = i s cos iθ
            D[s, c] = -i     # d/dθ (c cos iθ) = -i c sin iθ
        return D

    @cached_property
    def derivative2(self) -> np.ndarray:
        """``D1 @ D1`` (diagonal ``-i**2``)."""
        return self.derivative @ self.derivative

    @cached_property
    def synthesis_stacked(self) -> np.ndarray:
        """``[E; E D1]`` of shape ``(2M, 2N+1)`` (for the AFT Jacobian in one product)."""
        return np.vstack([self.synthesis, self.synthesis_derivative])

    @cached_property
    def projection_twice(self) -> np.ndarray:
        """``[P, P]`` of shape ``(2N+1, 2M)``."""
        return np.hstack([self.projection, self.projection])

    @cached_property
    def synthesis_derivative(self) -> np.ndarray:
        """``E D1``: values of ``dy/d(theta)`` on the grid."""
        return self.synthesis @ self.derivative

    @cached_property
    def product_analysis(self) -> np.ndarray:
        """``G`` of shape ``(M, 4N+1)``: discrete Fourier sums of a weight up to order ``2N``.

        ``(w G)_0 = mean(w)``, ``(w G)_{2k-1} = mean(w cos k theta)``,
        ``(w G)_{2k} = mean(w sin k theta)`` for ``k = 1..2N``.
        """
        i = np.arange(1, 2 * self.harmonics + 1)
        G = np.empty((self.samples, 4 * self.harmonics + 1))
        G[:, 0] = 1.0
        G[:, 1::2] = np.cos(np.outer(self.phases, i))
        G[:, 2::2] = np.sin(np.outer(self.phases, i))
        return G / self.samples

    @property
    def product_tensor(self) -> np.ndarray:
        """``T`` of shape ``(2 (4N+1), (2N+1)**2)``: the AFT Jacobian from Fourier sums.

        ``P diag(w_u) E + P diag(w_v) E D1 = ([w_u G, w_v G] T)`` reshaped to
        ``(2N+1, 2N+1)``, exactly (the product-to-sum identities of the
        harmonics, e.g. ``cos a cos b = [cos(a-b) + cos(a+b)] / 2``, summed
        over the grid): the Jacobian of Section 3.2's AFT in
        ``O((4N+1) M + (4N+1) (2N+1)**2)`` per point instead of
        ``O(M (2N+1)**2)``.
        """
        return product_tensor(self.harmonics)

    @cached_property
    def derivative2_diagonal(self) -> np.ndarray:
        """The diagonal of ``D1 @ D1``: ``[0, -1, -1, -4, -4, ...]``."""
        return np.diag(self.derivative2).copy()


@lru_cache(maxsize=128)
def shared_basis(harmonics: int, samples: int) -> HarmonicBasis:
    """The :class:`HarmonicBasis` ``(N, M)``, built once per grid and shared (its
    matrices are computed on first use and must not be written)."""
    return HarmonicBasis(harmonics, samples)


@lru_cache(maxsize=64)
def _fine_basis(harmonics: int) -> HarmonicBasis:
    """The grid of the orbit range check: ``64 N + 1`` phases (built once per order)."""
    return HarmonicBasis(harmonics, 64 * harmonics + 1)


#: Samples per period and per harmonic of the grid on which :func:`half_peak_to_peak`
#: brackets the extrema (``8 N``: the nearest sample is within ``pi / (8 N)`` of each).
AMPLITUDE_SAMPLES = 8
#: Newton steps on ``dy/d(theta) = 0`` that polish each candidate, each clipped to this (rad).
#: A flat extremum (``|y''|`` a hundredth of ``sum i**2 |c_i|``) started a few clipped steps
#: away needs eight to reach rounding; ten leave a margin (the compiled polish stops as soon
#: as a step is negligible).
POLISH_STEPS, POLISH_CLIP = 10, 0.05


@lru_cache(maxsize=64)
def amplitude_grid(harmonics: int) -> HarmonicBasis:
    """The grid of :func:`half_peak_to_peak`: :data:`AMPLITUDE_SAMPLES` ``N`` phases."""
    return HarmonicBasis(harmonics, max(AMPLITUDE_SAMPLES * harmonics, 2 * harmonics + 1))


def candidate_margin(coefficients: np.ndarray, harmonics: int, samples: int) -> np.ndarray:
    """How far below the best sample the sample nearest the true maximum can lie (...,).

    With ``y'(theta*) = 0`` and ``|y''| <= sum_i i**2 r_i`` (``r_i`` the
    magnitude of harmonic ``i``), a sample within ``h / 2 = pi / M`` of
    ``theta*`` is below ``y(theta*)`` by at most ``(pi / M)**2 / 2 sum_i i**2 r_i``.
    """
    c = coefficients
    i = np.arange(1, harmonics + 1)
    curvature = np.sum(i**2 * np.hypot(c[..., 1::2], c[..., 2::2]), axis=-1)
    return 0.5 * (np.pi / samples) ** 2 * curvature


def parabola_offset(before, at, after, spacing: float):
    """Where the parabola through three samples peaks, from the middle one (rad).

    For a sample ``at`` no lower than its neighbours ``before`` and ``after``
    (``spacing`` apart), the vertex offset ``spacing / 2 (before - after) /
    (before - 2 at + after)``, within half a spacing; 0 for any other sample.
    The start of each polish: ``O(spacing**3)`` from a smooth maximum.
    """
    den = before - 2.0 * at + after
    peak = (at >= before) & (at >= after) & (den < 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(peak, 0.5 * spacing * (before - after) / np.where(peak, den, -1.0), 0.0)


def half_peak_to_peak(coefficients: np.ndarray, harmonics: int) -> np.ndarray:
    """``(max y - min y) / 2`` over a period of trigonometric polynomials (Section 4.4.4).

    Exact for ``N = 1`` (the first-harmonic magnitude).  Otherwise ``y`` is
    sampled on :func:`amplitude_grid` (``8 N`` phases); every sample within
    :func:`candidate_margin` of the best one is a candidate (the sample nearest
    the global maximum always is), started at the vertex of the parabola
    through it and its neighbours where it is a discrete maximum
    (:func:`parabola_offset`) and polished by :data:`POLISH_STEPS` Newton
    steps on ``dy/d(theta) = 0`` (each clipped to :data:`POLISH_CLIP`); the
    maximum is the largest of the polished values and the best sample (the
    minimum likewise).  This is the reference of the compiled
    :func:`~biqs.solvers.hb.amplitude.half_peak_to_peak_many`.

    Parameters
    ----------
    coefficients : ndarray (..., 2N+1)

    Returns
    -------
    ndarray (...)
        NaN where a coefficient is not finite.
    """
    c = np.asarray(coefficients, dtype=float)
    if harmonics == 1:
        return np.hypot(c[..., 1], c[..., 2])
    lead = c.shape[:-1]
    flat = c.reshape(-1, c.shape[-1])
    grid = amplitude_grid(harmonics)
    values = flat @ grid.synthesis.T
    margin = candidate_margin(flat, harmonics, grid.samples)
    i = np.arange(1, harmonics + 1)
    extremes = []
    with np.errstate(invalid="ignore"):
        for sign in (1.0, -1.0):                     # the maxima of y, then those of -y
            v = sign * values
            best = np.max(v, axis=1)
            rows, cols = np.nonzero(v >= (best - margin)[:, None])
            cos_c, sin_c = flat[rows, 1::2], flat[rows, 2::2]
            M = grid.samples
            theta = grid.phases[cols] + parabola_offset(
                v[rows, (cols - 1) % M], v[rows, cols], v[rows, (cols + 1) % M], 2 * np.pi / M)
            for _ in range(POLISH_STEPS):
                ct, st = np.cos(theta[:, None] * i), np.sin(theta[:, None] * i)
                d1 = np.sum(i * (-cos_c * st + sin_c * ct), axis=-1)
                d2 = np.sum(i**2 * (-cos_c * ct - sin_c * st), axis=-1)
                with np.errstate(divide="ignore"):
                    delta = np.where(d2 != 0, d1 / d2, 0.0)
                theta = theta - np.clip(delta, -POLISH_CLIP, POLISH_CLIP)
            ct, st = np.cos(theta[:, None] * i), np.sin(theta[:, None] * i)
            polished = sign * (flat[rows, 0] + np.sum(cos_c * ct + sin_c * st, axis=-1))
            top = best.copy()
            np.maximum.at(top, rows, polished)
            extremes.append(np.where(np.isfinite(best), sign * top, np.nan))
    return (0.5 * (extremes[0] - extremes[1])).reshape(lead)
