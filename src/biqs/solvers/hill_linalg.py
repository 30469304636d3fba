"""Newton on Hill's bordered eigenproblem, and the complex LU it factorises (numba).

For one orbit, :func:`_newton` finds the eigenpair of
``T(lambda) = L0 + lambda L1 + lambda**2 diag(m)`` (Hill's problem of
:mod:`biqs.solvers.stability`, size ``d'``) nearest a guess: Newton on
``[T(lambda) q; c . q - 1] = 0``, factorised by :func:`_lu` (partial pivoting,
complex) and iterated by chord steps until the correction of ``lambda`` falls
below :data:`TOL` of ``max(|lambda|, w)`` (or the steps' contraction says the
rest is below it), refactorised where the chord stalls.  The followers of
:mod:`biqs.solvers.hill_kernel` call it orbit after orbit.
"""

from __future__ import annotations

import numpy as np

try:
    import numba
except ImportError:              # the full computation stays available without numba
    numba = None

#: Whether the Hill kernels are compiled (numba installed); without, Hill's method computes
#: every orbit in full with numpy.
available = numba is not None


def compiled(function):
    """``function`` compiled as every Hill kernel is (numba, cached, numpy's error model,
    reassociation for vector instructions), or ``function`` itself without numba."""
    if not available:
        return function
    return numba.njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})(function)

__all__ = ["TOL", "CHORD_STEPS", "REFACTORISATIONS", "available", "compiled"]

#: Newton's last correction of ``lambda`` relative to ``max(|lambda|, w)`` at convergence.
TOL = 1e-12
#: Chord steps per factorisation, and refactorisations per exponent.
CHORD_STEPS, REFACTORISATIONS = 6, 6


def _modulus(z):                                            # pragma: no cover - compiled
    """``|z|`` without ``hypot``'s care for overflow (the values here are far from it)."""
    return np.sqrt(z.real * z.real + z.imag * z.imag)


def _lu(A, piv):                                            # pragma: no cover - compiled
    """In-place LU with partial pivoting of the complex ``A`` (n, n); False when singular.

    The diagonal holds the reciprocals of ``U``'s diagonal (the solves multiply)."""
    n = A.shape[0]
    for k in range(n):
        p = k
        big = abs(A[k, k].real) + abs(A[k, k].imag)    # the pivot by |Re| + |Im| (as LAPACK)
        for i in range(k + 1, n):
            size = abs(A[i, k].real) + abs(A[i, k].imag)
            if size > big:
                big, p = size, i
        if not big > 0.0:
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
        pr, pi = A[k, k].real, A[k, k].imag
        den = pr * pr + pi * pi
        inv = complex(pr / den, -pi / den)
        A[k, k] = inv
        for i in range(k + 1, n):
            f = A[i, k] * inv
            A[i, k] = f
            for j in range(k + 1, n):
                A[i, j] -= f * A[k, j]
    return True


def _lu_solve(A, piv, b):                                   # pragma: no cover - compiled
    """``b <- A^-1 b`` with the factors of :func:`_lu`."""
    n = A.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for i in range(n):
        acc = b[i]
        for j in range(i):
            acc -= A[i, j] * b[j]
        b[i] = acc
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, n):
            acc -= A[i, j] * b[j]
        b[i] = acc * A[i, i]


def _residual(L0, L1, m, lam, q, c, F):                     # pragma: no cover - compiled
    """``F = [T(lambda) q; c . q - 1]`` (d' + 1,)."""
    n = q.size
    lam2 = lam * lam
    acc = 0.0 + 0.0j
    for i in range(n):
        r0 = 0.0 + 0.0j
        r1 = 0.0 + 0.0j
        for j in range(n):
            r0 += L0[i, j] * q[j]
            r1 += L1[i, j] * q[j]
        F[i] = r0 + lam * r1 + lam2 * m[i] * q[i]
        acc += c[i] * q[i]
    F[n] = acc - 1.0


def _newton(L0, L1, m, lam, q, w, J, piv, F, stats):         # pragma: no cover - compiled
    """The eigenpair of ``T`` near ``(lam, q)``: (lambda, converged); ``q`` updated in place
    (``F`` (2 d' + 1,) is work space).

    ``stats[0]``, ``stats[1]`` count the factorisations and the chord steps."""
    n = q.size
    norm = 0.0
    for i in range(n):
        norm += q[i].real ** 2 + q[i].imag ** 2
    if not norm > 0.0:
        return lam, False
    c = F[n + 1:2 * n + 1]                         # the normalisation, in F's work space
    for i in range(n):
        c[i] = np.conj(q[i]) / norm
    for _ in range(REFACTORISATIONS + 1):
        lam2 = lam * lam
        for i in range(n):
            d = 0.0 + 0.0j
            for j in range(n):
                J[i, j] = L0[i, j] + lam * L1[i, j]
                d += L1[i, j] * q[j]
            J[i, i] += lam2 * m[i]
            J[i, n] = d + 2.0 * lam * m[i] * q[i]
            J[n, i] = c[i]
        J[n, n] = 0.0
        stats[0] += 1
        if not _lu(J, piv):
            return lam, False
        previous = np.inf
        for _ in range(CHORD_STEPS):
            stats[1] += 1
            _residual(L0, L1, m, lam, q, c, F)
            _lu_solve(J, piv, F)
            for i in range(n):
                q[i] -= F[i]
            lam -= F[n]
            size = _modulus(F[n])
            if not np.isfinite(size):
                return lam, False
            tol = TOL * max(_modulus(lam), w)
            if size <= tol or (previous < np.inf and size * size <= 0.1 * tol * previous):
                return lam, True                   # (the rest: about size**2 / previous)
            if size > 0.3 * previous:              # the chord stalls: refactorise here
                break
            previous = size
    return lam, False


_modulus = compiled(_modulus)
_lu = compiled(_lu)
_lu_solve = compiled(_lu_solve)
_residual = compiled(_residual)
_newton = compiled(_newton)
