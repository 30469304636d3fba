"""Hill's Floquet exponents followed along a curve, orbit by orbit (numba; Section 3.2).

Hill's method (:mod:`biqs.solvers.stability`) reads the Floquet exponents of an
HB orbit from the quadratic eigenproblem ``T(lambda) q = 0``,
``T(lambda) = L0 + lambda L1 + lambda**2 diag(m)``, of size ``d' = d (2N+1)``.
Its full solution (the ``2 d'`` eigenvalues and eigenvectors of the companion
matrix) costs ``O(d'**3)`` with a large constant: about 0.2 ms per orbit at HB7
against 7 us followed (``benchmarks/bench_hb_orders.py``).  Along a curve the ``d`` exponents move little from one orbit
to the next, so :func:`follow` computes each of them from the previous one:

* the guess is the previous exponent, extrapolated quadratically in the orbit
  index from the three before (the previous eigenvector starts ``q``);
* Newton on the bordered system ``[T(lambda) q; c . q - 1] = 0``
  (``c = conj(q_prev) / |q_prev|**2``), factorised once and then iterated with
  that factorisation (chord steps, linear convergence at the rate of the
  guess's error over the spectral gap) until the correction of ``lambda``
  falls below :data:`~biqs.solvers.hill_linalg.TOL` of ``max(|lambda|, w)``,
  refactorised where the chord stalls (:mod:`biqs.solvers.hill_linalg`);
* the member of the family ``lambda + i k w`` kept is the one whose
  eigenvector is centred on the harmonic ``0`` (``|kappa| <= 1/2``, see
  :func:`~biqs.solvers.hill_members.centroid`); when the followed member drifts off centre the
  neighbour is computed and kept if it is more centred;
* a complex-conjugate pair is followed by one member (Hill's matrices are
  real: the other is its conjugate).

An orbit is taken only when every exponent converged and lies closer to its
guess than :data:`GAP_FRACTION` of its distance to the other exponents'
families (``lambda_j + i k w`` and their conjugates, or ``w`` for its own);
at the first orbit that fails (a collision of two exponents, a jump of the
curve, a non-finite matrix) both exponents are sought again as roots of
``det T`` (:mod:`biqs.solvers.hill_recovery`), and where that fails too
:func:`follow` returns, and the caller computes that orbit in full and calls it
again from there.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .hb_jacobian import product_tensor
from .hill_linalg import _modulus, _newton, available, compiled
from .hill_members import NOT_CENTRED, _centre
from .hill_recovery import _recover

__all__ = ["follow", "matrices", "GAP_FRACTION", "available"]

#: A followed exponent must lie closer to its guess than this fraction of its gap.
GAP_FRACTION = 0.25


def _matrices(spec, w, iu, vu, iv, vv, masses, kb, L0, L1):  # pragma: no cover - compiled
    """Hill's ``L0``, ``L1`` (d', d') of one orbit from the Fourier sums ``spec`` (2, L) of
    ``dQ/du`` and ``dQ/du'`` (``HarmonicBasis.product_analysis``), as
    :func:`biqs.solvers.stability._hill_matrices` builds them.

    ``(iu, vu)`` and ``(iv, vv)`` (s*s, c) are the nonzero entries of the two halves of
    :func:`~biqs.solvers.hb_jacobian.product_tensor` (:func:`_split_entries`);
    ``masses`` (1,) holds ``m_eq`` (relative motion) or (2,) ``m1, m2``.
    """
    s = int(np.sqrt(iu.shape[0]) + 0.5)
    blocks = masses.size
    for i in range(s):
        for j in range(s):
            e = i * s + j
            stiff = 0.0
            damp = 0.0
            for t in range(iu.shape[1]):
                r = iu[e, t]
                stiff += spec[0, r] * vu[e, t]
                damp += spec[1, r] * vu[e, t]
            turn = 0.0
            for t in range(iv.shape[1]):
                turn += spec[1, iv[e, t]] * vv[e, t]
            stiff += w * turn
            if blocks == 1:
                L0[i, j] = stiff
                L1[i, j] = damp
            else:
                for bi in range(2):
                    for bj in range(2):
                        sign = 1.0 if bi == bj else -1.0
                        L0[bi * s + i, bj * s + j] = sign * stiff
                        L1[bi * s + i, bj * s + j] = sign * damp
    for bi in range(blocks):
        mi = masses[bi]
        o = bi * s
        for k in range(1, (s - 1) // 2 + 1):
            c, sn = o + 2 * k - 1, o + 2 * k
            L0[c, c] -= mi * w * w * k * k
            L0[sn, sn] -= mi * w * w * k * k
            L1[c, sn] += 2.0 * mi * w * k      # 2 m w D1
            L1[sn, c] -= 2.0 * mi * w * k
    if blocks == 2:
        for i in range(s):
            L0[s + i, s + i] += kb


def _gap(lam, pair, i, d, w):                               # pragma: no cover - compiled
    """Distance of ``lam[i]`` to the other exponents' families (``lam[j] + i k w`` and their
    conjugates) and to its own neighbours (``w``)."""
    gap = w
    for j in range(d):
        if j == i:
            continue                   # its own conjugate is its partner, or its own family
        for conj in range(2):
            if j == pair[i] and conj == 1:
                continue               # the partner's conjugate: itself
            mu = np.conj(lam[j]) if conj else lam[j]
            k = np.floor((lam[i].imag - mu.imag) / w + 0.5)
            gap = min(gap, _modulus(lam[i] - mu - 1j * k * w))
    return gap


def _follow(spec, omega, iu, vu, iv, vv, masses, kb, m, N, lam, Q, pair, start, why
            ):                                                # pragma: no cover - compiled
    """Fill ``lam[k]`` (K, d) for ``k = start, ...`` from ``lam[start - 1]`` and its
    eigenvectors ``Q`` (d, d'); the first orbit not taken (``why``: see :func:`follow`)."""
    K, d = lam.shape
    n = m.size
    L0 = np.empty((n, n))
    L1 = np.empty((n, n))
    J = np.empty((n + 1, n + 1), dtype=np.complex128)
    piv = np.empty(n + 1, dtype=np.int64)
    F = np.empty(2 * n + 1, dtype=np.complex128)
    q = np.empty(n, dtype=np.complex128)
    moved = np.empty(n, dtype=np.complex128)
    new = np.empty(d, dtype=np.complex128)
    guess = np.empty(d, dtype=np.complex128)
    Qnew = np.empty_like(Q)
    A = np.empty((n, n), dtype=np.complex128)
    recovered = 0
    why[0] = 0
    stats = why[2:4]
    for k in range(start, K):
        w = omega[k]
        _matrices(spec[k], w, iu, vu, iv, vv, masses, kb, L0, L1)
        for i in range(d):                         # extrapolated in the orbit index
            g = lam[k - 1, i]
            if k - 2 >= start - 1:
                step = lam[k - 1, i] - lam[k - 2, i]
                if _modulus(step) < GAP_FRACTION * w:
                    g = g + step
                    if k - 3 >= start - 1:
                        before = lam[k - 2, i] - lam[k - 3, i]
                        if _modulus(before) < GAP_FRACTION * w:
                            g = g + (step - before)
            guess[i] = g
        for i in range(d):
            if pair[i] >= 0 and pair[i] < i:
                continue                           # the conjugate of a followed exponent
            for j in range(n):
                q[j] = Q[i, j]
            x, ok = _newton(L0, L1, m, guess[i], q, w, J, piv, F, stats)
            if not ok:
                why[0] = 1
                break
            y, jj = _centre(L0, L1, m, N, w, x, q, moved, J, piv, F, stats)
            if jj == NOT_CENTRED:
                why[0] = 2
                break
            guess[i] = guess[i] + 1j * jj * w
            x = y
            new[i] = x
            for j in range(n):
                Qnew[i, j] = q[j]
            if pair[i] >= 0:
                new[pair[i]] = np.conj(x)
                guess[pair[i]] = np.conj(guess[i])
                for j in range(n):
                    Qnew[pair[i], j] = np.conj(q[j])
        if why[0] == 0:
            for i in range(d):
                if not _modulus(new[i] - guess[i]) < GAP_FRACTION * _gap(new, pair, i, d, w):
                    why[0] = 3
        if why[0] != 0:
            for i in range(d):
                if pair[i] >= 0 and pair[i] < i:
                    guess[i] = np.conj(guess[pair[i]])
            if not _recover(L0, L1, m, N, w, guess, Q, pair, new, Qnew, J, piv, A, stats):
                return k
            recovered += 1
            why[0] = 0
        for i in range(d):
            lam[k, i] = new[i]
            for j in range(n):
                Q[i, j] = Qnew[i, j]
        why[1] = recovered
    return K


_matrices = compiled(_matrices)
_gap = compiled(_gap)
_follow = compiled(_follow)


@lru_cache(maxsize=32)
def _split_entries(harmonics: int) -> tuple[np.ndarray, ...]:
    """The nonzero entries of the ``dQ/du`` and ``dQ/du'`` halves of
    :func:`~biqs.solvers.hb_jacobian.product_tensor` by column: ``(iu, vu, iv, vv)``, each
    ``((2N+1)**2, c)`` (zero-padded; rows of ``iv`` counted within its half)."""
    T = product_tensor(harmonics)
    L = T.shape[0] // 2
    out = []
    for half in (T[:L], T[L:]):
        count = max(int(np.max(np.count_nonzero(half, axis=0))), 1)
        rows = np.zeros((half.shape[1], count), dtype=np.int64)
        values = np.zeros((half.shape[1], count))
        for e in range(half.shape[1]):
            nz = np.flatnonzero(half[:, e])
            rows[e, :nz.size], values[e, :nz.size] = nz, half[nz, e]
        out += [rows, values]
    return tuple(out)


def follow(spec: np.ndarray, omega: np.ndarray, harmonics: int, masses: np.ndarray, kb: float,
           lam: np.ndarray, Q: np.ndarray, pair: np.ndarray, start: int,
           why: np.ndarray | None = None) -> int:
    """Follow the exponents from orbit ``start - 1`` on; the first orbit not taken.

    Parameters
    ----------
    spec : ndarray (K, 2, 4N+1)
        Fourier sums of ``dQ/du`` and ``dQ/du'`` along each orbit
        (``[q_u, q_v] @ HarmonicBasis.product_analysis``).
    omega : ndarray (K,)
    harmonics : int
        The HB order ``N``.
    masses : ndarray (1,) or (2,)
        ``m_eq`` (relative motion, ``d = 2``) or ``m1, m2`` (``d = 4``).
    kb : float
        The base stiffness (``d = 4`` only).
    lam : ndarray (K, d), complex
        ``lam[start - 1]`` given (the centred members); ``lam[start:stop]`` filled in place.
    Q : ndarray (d, d'), complex
        The eigenvectors of ``lam[start - 1]``; on return those of ``lam[stop - 1]``.
    pair : ndarray (d,), int
        ``pair[i] = j`` when ``lam[:, j]`` is the conjugate of ``lam[:, i]``, else ``-1``.
    start : int
        ``1 <= start < K``.
    why : ndarray (4,), int, optional
        Diagnostics: ``why[0]``, where the following stopped, why (1 Newton did not
        converge, 2 no centred member, 3 an exponent too far from its guess for its gap,
        and :func:`_recover` failed too); ``why[1]`` orbits recovered by Muller;
        ``why[2]``, ``why[3]`` factorisations and chord steps (added to).
    """
    c = np.ascontiguousarray
    masses = c(masses, dtype=float)
    m = np.repeat(masses, 2 * int(harmonics) + 1)
    return int(_follow(c(spec, dtype=float), c(omega, dtype=float), *_split_entries(int(harmonics)),
                       masses, float(kb),
                       m, int(harmonics), lam, Q, c(pair, dtype=np.int64), int(start),
                       np.zeros(4, dtype=np.int64) if why is None else why))


def matrices(spec: np.ndarray, omega: float, harmonics: int, masses: np.ndarray, kb: float
             ) -> tuple[np.ndarray, np.ndarray]:
    """Hill's ``L0``, ``L1`` (d', d') of one orbit from its Fourier sums ``spec`` (2, 4N+1)
    (as :func:`follow` builds them; ``masses`` as there)."""
    masses = np.ascontiguousarray(masses, dtype=float)
    n = masses.size * (2 * int(harmonics) + 1)
    L0, L1 = np.empty((n, n)), np.empty((n, n))
    _matrices(np.ascontiguousarray(spec, dtype=float), float(omega),
              *_split_entries(int(harmonics)), masses, float(kb), L0, L1)
    return L0, L1
