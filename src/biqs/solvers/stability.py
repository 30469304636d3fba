"""Stability of periodic solutions: Floquet multipliers by Hill's method or by RK4.

Two computations of the same multipliers ``mu`` of an HB orbit (paper
Section 3.2), one per :data:`STABILITY_METHODS` entry:

* ``"hill"`` (:func:`hill_multipliers`, the default): a perturbation
  ``p(t) e^{lambda t}`` with ``p`` periodic, expanded on the HB's harmonics,
  turns the variational equation of Eq. (18) into the quadratic eigenproblem
  ``(L0 + lambda L1 + lambda**2 L2) q = 0`` (Hill's method, Lazarus & Thomas
  2010), where ``L0`` is the HB Jacobian ``dR/dx``,
  ``L1 = 2 w M D1 + C`` (``C`` the AFT projection of ``dQ/du'``) and ``L2 = M``.
  Of its ``2 d (2N+1)`` eigenvalues, ``d`` are the Floquet exponents, one per
  family ``lambda + i k w`` (the truncated Hill matrix holds ``2N+1`` copies of
  each, the central ones accurate): the smallest ``|Im lambda|`` (the
  imaginary-part criterion), one member per family.  ``mu = exp(lambda T)``.
  Along a curve the eigenvalues are computed in full at every
  :data:`ANCHOR_STRIDE`-th orbit and followed by Newton on the Hill problem
  between (where that is certain; elsewhere in full): the same exponents
  at a fraction of the cost.
* ``"floquet"`` (:func:`floquet_multipliers`, the reference): the monodromy matrix
  from the variational equations ``x' = A(t) x`` (``A`` the Jacobian of Eq. (18)
  along the orbit, :mod:`biqs.models.equations`) integrated over one period
  (batched RK4 over all orbits, with the :data:`~biqs.solvers.rk.RK4` tableau).

With ``kb = 0`` the rigid-body pair (a double multiplier at 1: translation and
drift of the centre of mass) is excluded by working on the relative motion
``m_eq du'' + Q_u du + Q_u' du' = 0`` (``d = 2``); with ``kb > 0`` the full
system is used (``d = 4``).  An orbit is stable when every multiplier lies
inside the unit circle (:func:`is_stable`).
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..models.equations import CentreOfMass, tangent_matrix
from .blas import one_blas_thread
from .harmonic_balance import HarmonicBalance, HarmonicBasis
from .rk import RK4

__all__ = ["floquet_multipliers", "hill_exponents", "hill_multipliers", "multipliers",
           "is_stable", "STABILITY_METHODS"]

#: The ways of computing the multipliers (None: not at all).
STABILITY_METHODS = ("hill", "floquet")


def _linearisation(hb: HarmonicBalance, x: np.ndarray, omega: np.ndarray):
    """``(Ku, Cu)`` (K, s, s): AFT projections of ``dQ/du`` and ``dQ/du'`` along the orbits."""
    basis = hb.basis
    a, b = hb.split(x)
    cu = a - b
    u = cu @ basis.synthesis.T
    du = omega[:, None] * (cu @ basis.synthesis_derivative.T)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        _, q_u, q_v = hb.model.force_derivatives(u, du)
    # P diag(w) E from the Fourier sums of the weight w (HarmonicBasis.product_tensor)
    G, s = basis.product_analysis, basis.size
    Tu = basis.product_tensor[:G.shape[1]]
    sums = np.stack([q_u, q_v]) @ G
    Ku, Cu = (sums @ Tu).reshape(2, -1, s, s)
    return Ku, Cu


def _hill_matrices(hb: HarmonicBalance, x: np.ndarray, omega: np.ndarray):
    """``(L0, L1, m)``: the Hill problem ``(L0 + lambda L1 + lambda**2 diag(m)) q = 0``.

    Shapes (K, d', d') and (d',): ``d' = 2N+1`` (relative motion, ``kb = 0``)
    or ``2 (2N+1)``.
    """
    basis = hb.basis
    s = basis.size
    D1, D2 = basis.derivative, basis.derivative2
    Ku, Cu = _linearisation(hb, x, omega)
    w = omega[:, None, None]
    stiff = Ku + w * (Cu @ D1)
    if hb.free:
        meq = hb.m1 * hb.m2 / (hb.m1 + hb.m2)
        L0 = meq * w**2 * D2 + stiff
        L1 = 2 * meq * w * D1 + Cu
        return L0, L1, np.full(s, meq)
    K = x.shape[0]
    L0 = np.empty((K, 2 * s, 2 * s))
    L1 = np.empty_like(L0)
    for i, mi in enumerate((hb.m1, hb.m2)):
        sl = slice(i * s, (i + 1) * s)
        L0[:, sl, sl] = mi * w**2 * D2 + stiff
        L1[:, sl, sl] = 2 * mi * w * D1 + Cu
    L0[:, :s, s:] = L0[:, s:, :s] = -stiff
    L1[:, :s, s:] = L1[:, s:, :s] = -Cu
    L0[:, s:, s:] += hb.kb * np.eye(s)
    return L0, L1, np.concatenate([np.full(s, hb.m1), np.full(s, hb.m2)])


#: Two Hill eigenvalues belong to one family ``lambda + i k w`` when their real parts agree
#: to this (relative to ``max(|lambda|, w)``) ...
SAME_FAMILY = 1e-7
#: ... and ``Im / w`` modulo 1 to this: the truncated Hill matrix places a negative real
#: multiplier's exponents at ``Im = +-w/2`` only to its truncation error (e.g. ``0.24999991``
#: for ``w/2 = 0.25`` at HB9), while the real parts of such a conjugate pair agree to rounding.
SAME_FAMILY_TURNS = 1e-4


def _select(lam: np.ndarray, omega: np.ndarray, d: int) -> np.ndarray:
    """The ``d`` Floquet exponents (K, d) among the Hill eigenvalues ``lam`` (K, m).

    Candidates in order of ``|Im lambda|`` (the family member in the strip
    ``|Im| <= w / 2``); a candidate of a family already chosen (``lambda`` and
    ``lambda + i w`` when a real multiplier is negative) is passed over.
    """
    K, m = lam.shape
    order = np.argsort(np.abs(lam.imag), axis=1, kind="stable")
    cand = np.take_along_axis(lam, order, axis=1)
    chosen = np.zeros((K, d), dtype=complex)
    count = np.zeros(K, dtype=int)
    rows = np.arange(K)
    w = omega[:, None]
    for j in range(m):
        c = cand[:, j]
        scale = np.maximum(np.abs(c), omega)
        turns = (c[:, None].imag - chosen.imag) / w
        same = ((np.abs(c[:, None].real - chosen.real) <= SAME_FAMILY * scale[:, None])
                & (np.abs(turns - np.round(turns)) <= SAME_FAMILY_TURNS)
                & (np.abs(np.round(turns)) >= 1) & (np.arange(d)[None, :] < count[:, None]))
        take = (count < d) & ~np.any(same, axis=1)
        chosen[rows[take], count[take]] = c[take]
        count += take
    return chosen


@one_blas_thread()
def hill_exponents(hb: HarmonicBalance, x: np.ndarray, omega: np.ndarray,
                   tracked: bool = True) -> np.ndarray:
    """Floquet exponents ``lambda`` (K, d) of the HB orbits ``x`` (K, n) at ``omega`` (K,).

    ``d = 2`` for ``kb = 0`` (relative motion), 4 otherwise; sorted by real part,
    largest first.  See the module docstring for the selection.  With
    ``tracked`` (default) the Hill eigenvalues of a batch of neighbouring
    orbits (a curve) are computed in full only at every :data:`ANCHOR_STRIDE`-th
    orbit; between, each exponent is followed by Newton on the Hill problem
    (:func:`_follow`), and every orbit where that is not certain gets the full
    computation (``tracked=False`` everywhere; the two agree to rounding).
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    omega = np.broadcast_to(np.asarray(omega, dtype=float), x.shape[:1])
    L0, L1, m = _hill_matrices(hb, x, omega)
    d = 2 if hb.free else 4
    if tracked and omega.size > 2 * ANCHOR_STRIDE:
        chosen = _follow(L0, L1, m, omega, d)
    else:
        chosen = _select(_eigenvalues(L0, L1, m), omega, d)
    order = np.argsort(-chosen.real, axis=1, kind="stable")
    return np.take_along_axis(chosen, order, axis=1)


#: Hill's eigenvalues are computed in full at every ``ANCHOR_STRIDE``-th orbit of a curve.
ANCHOR_STRIDE = 8
#: A followed exponent is kept when it lies closer to its anchors' interpolated value than
#: this fraction of its anchors' distance to their other eigenvalues ...
TRACK_GAP_FRACTION = 0.25
#: ... and Newton's last correction is below this (relative to ``max(|lambda|, w)``).
TRACK_TOL = 1e-12
#: Newton iterations on the Hill problem from the interpolated exponent.
TRACK_ITERATIONS = 3


def _eigenvalues(L0: np.ndarray, L1: np.ndarray, m: np.ndarray) -> np.ndarray:
    """All eigenvalues (K, 2 d') of ``L0 + lambda L1 + lambda**2 diag(m)`` (companion form)."""
    K, dq = L0.shape[0], L0.shape[1]
    companion = np.zeros((K, 2 * dq, 2 * dq))
    companion[:, :dq, dq:] = np.eye(dq)
    companion[:, dq:, :dq] = -L0 / m[:, None]
    companion[:, dq:, dq:] = -L1 / m[:, None]
    with np.errstate(invalid="ignore", over="ignore"):
        return np.linalg.eigvals(companion)


def _follow(L0: np.ndarray, L1: np.ndarray, m: np.ndarray, omega: np.ndarray, d: int
            ) -> np.ndarray:
    """The exponents (K, d) along a curve: full at anchors, followed by Newton between.

    Between two anchors whose exponents match one to one (each moved by less
    than :data:`TRACK_GAP_FRACTION` of its distance to the other eigenvalues),
    each exponent starts from the linear interpolation of the anchors' and is
    corrected by Newton on ``[T(lambda) v; c.v - 1] = 0``,
    ``T = L0 + lambda L1 + lambda**2 diag(m)``.  It is kept when it converged,
    stayed that close to its start, and lies inside the strip
    ``|Im| < w/2`` by that margin (so it is the family member :func:`_select`
    picks); every other orbit gets the full eigenvalues.
    """
    K = omega.size
    anchors = np.unique(np.r_[np.arange(0, K, ANCHOR_STRIDE), K - 1])
    lam_a = _eigenvalues(L0[anchors], L1[anchors], m)
    chosen = np.full((K, d), np.nan, dtype=complex)
    chosen[anchors] = _select(lam_a, omega[anchors], d)
    with np.errstate(invalid="ignore"):
        gap = np.sort(np.abs(lam_a[:, None, :] - chosen[anchors][:, :, None]), axis=2)[:, :, 1]
    lo, hi = chosen[anchors[:-1]], chosen[anchors[1:]]
    rows = np.arange(lo.shape[0])
    matched, limit = np.empty_like(lo), np.empty(lo.shape)
    used = np.zeros(lo.shape, dtype=bool)
    for i in range(d):                        # pair each exponent with its nearest successor
        dist = np.where(used, np.inf, np.abs(hi - lo[:, i:i + 1]))
        j = np.argmin(dist, axis=1)
        matched[:, i], used[rows, j] = hi[rows, j], True
        limit[:, i] = TRACK_GAP_FRACTION * np.minimum(gap[:-1, i], gap[1:][rows, j])
    with np.errstate(invalid="ignore"):
        intervals = np.all(np.abs(matched - lo) < limit, axis=1)
    k = np.setdiff1d(np.arange(K), anchors)
    j = np.searchsorted(anchors, k, side="right") - 1
    k, j = k[intervals[j]], j[intervals[j]]
    t = ((k - anchors[j]) / (anchors[j + 1] - anchors[j]))[:, None]
    guess = lo[j] + t * (matched[j] - lo[j])
    # a complex-conjugate pair (d = 2, both anchors) is followed by one member: Hill's
    # matrices are real, so the other is its conjugate
    pair = np.zeros(k.size, dtype=bool)
    if d == 2:
        both = [(np.abs(z[:, 0] - np.conj(z[:, 1])) <= 1e-9 * np.maximum(np.abs(z[:, 0]), 1.0))
                & (np.abs(z[:, 0].imag) > limit[:, 0]) for z in (lo, matched)]
        pair = (both[0] & both[1])[j]
    solo = np.ones((k.size, d), dtype=bool)
    solo[pair, 1:] = False
    found, conv = _newton_on_hill(L0, L1, m, np.broadcast_to(k[:, None], (k.size, d))[solo],
                                  guess[solo])
    lam, ok = np.empty_like(guess), np.empty(guess.shape, dtype=bool)
    lam[solo], ok[solo] = found, conv
    lam[pair, 1], ok[pair, 1] = np.conj(lam[pair, 0]), ok[pair, 0]
    with np.errstate(invalid="ignore"):
        inside = np.abs(lam.imag) < 0.5 * omega[k, None] - limit[j]
        ok &= (np.abs(lam - guess) < limit[j]) & inside
    keep = np.all(ok, axis=1)
    chosen[k[keep]] = lam[keep]
    rest = np.flatnonzero(np.isnan(chosen[:, 0]) & ~np.isin(np.arange(K), anchors))
    if rest.size:
        chosen[rest] = _select(_eigenvalues(L0[rest], L1[rest], m), omega[rest], d)
    return chosen


def _newton_on_hill(L0, L1, m, k, lam):
    """Eigenvalues of ``T_k(lambda)`` (P,) near ``lam`` (P,) for the orbits ``k`` (P,), and
    whether Newton converged (:data:`TRACK_TOL`)."""
    if k.size == 0:
        return lam, np.zeros(0, dtype=bool)
    A0, A1 = L0[k].astype(complex), L1[k].astype(complex)
    dq, M = A0.shape[1], np.diag(m)

    def T(lam):
        return A0 + lam[:, None, None] * A1 + (lam**2)[:, None, None] * M
    try:
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            v = np.linalg.solve(T(lam), np.ones((k.size, dq, 1), dtype=complex))[..., 0]
            c = np.conj(v) / np.sum(np.abs(v) ** 2, axis=1, keepdims=True)     # c.v = 1
            J = np.zeros((k.size, dq + 1, dq + 1), dtype=complex)
            J[:, dq, :dq] = c
            for _ in range(TRACK_ITERATIONS):
                Tl = T(lam)
                J[:, :dq, :dq] = Tl
                J[:, :dq, dq] = ((A1 + 2 * lam[:, None, None] * M) @ v[..., None])[..., 0]
                F = np.concatenate([(Tl @ v[..., None])[..., 0],
                                    np.sum(c * v, axis=1, keepdims=True) - 1.0], axis=1)
                step = np.linalg.solve(J, F[..., None])[..., 0]
                v, lam = v - step[:, :dq], lam - step[:, dq]
    except np.linalg.LinAlgError:
        return lam, np.zeros(k.size, dtype=bool)
    scale = np.maximum(np.abs(lam), 1.0)
    return lam, np.isfinite(lam) & (np.abs(step[:, dq]) <= TRACK_TOL * scale)


def hill_multipliers(hb: HarmonicBalance, x: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Floquet multipliers ``exp(lambda T)`` (K, d) by Hill's method (:func:`hill_exponents`)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    lam = hill_exponents(hb, x, omega)
    T = 2 * np.pi / np.broadcast_to(omega, lam.shape[:1])
    with np.errstate(over="ignore", invalid="ignore"):
        return np.exp(lam * T[:, None])


def floquet_multipliers(hb: HarmonicBalance, x: np.ndarray, omega: np.ndarray,
                        steps: int | None = None) -> np.ndarray:
    """Floquet multipliers of the HB orbits ``x`` (K, n) at ``omega`` (K,) by RK4.

    ``steps`` RK4 steps per period (default ``256 + 64 N``).  Returns an
    array (K, 2) for ``kb = 0`` (relative motion) or (K, 4).
    """
    x = np.atleast_2d(x)
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    N = hb.harmonics
    S = steps or 256 + 64 * N
    fine = HarmonicBasis(N, 2 * S)                     # phases at every half step
    a, b = hb.split(x)
    cu = a - b
    theta = np.concatenate([fine.phases, [2 * np.pi]])
    E = fine.synthesis_at(theta)
    ED = E @ fine.derivative
    u = cu @ E.T
    du = omega[:, None] * (cu @ ED.T)
    _, q_u, q_v = hb.model.force_derivatives(u, du)
    T = 2 * np.pi / omega
    h = (T / S)[:, None, None]
    model = hb.model
    if hb.free:
        split = CentreOfMass.of(model)

        def A(j: int) -> np.ndarray:
            return split.relative_tangent_matrix(q_u[:, j], q_v[:, j])
        dim = 2
    else:
        def A(j: int) -> np.ndarray:
            return tangent_matrix(model, q_u[:, j], q_v[:, j])
        dim = 4
    K = x.shape[0]
    Phi = np.broadcast_to(np.eye(dim), (K, dim, dim)).copy()
    # the RK4 tableau (nodes 0, 1/2, 1: the orbit is sampled at every half step)
    end = A(0)
    for s in range(S):
        matrices = {0: end, 1: A(2 * s + 1), 2: A(2 * s + 2)}
        end = matrices[2]
        stages: list[np.ndarray] = []
        for row, c in zip(RK4.a, RK4.c):
            arg = Phi + h * sum(a * k for a, k in zip(row, stages) if a) if any(row) else Phi
            stages.append(matrices[round(2 * c)] @ arg)
        Phi = Phi + h * sum(b * k for b, k in zip(RK4.b, stages))
    return np.linalg.eigvals(Phi)


def multipliers(hb: HarmonicBalance, x: np.ndarray, omega: np.ndarray,
                method: str = "hill") -> np.ndarray:
    """Floquet multipliers (K, d) of the HB orbits by ``method`` (:data:`STABILITY_METHODS`)."""
    if method == "hill":
        return hill_multipliers(hb, x, omega)
    if method == "floquet":
        return floquet_multipliers(hb, x, omega)
    raise ParameterError(f"stability must be one of {', '.join(STABILITY_METHODS)} or None, "
                         f"got {method!r}", field="stability", value=method)


def is_stable(multipliers: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    """``max |mu| < 1 + tol`` per orbit."""
    return np.max(np.abs(multipliers), axis=-1) < 1.0 + tol
