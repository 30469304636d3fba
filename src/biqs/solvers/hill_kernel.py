"""Hill's Floquet exponents followed along a curve, orbit by orbit (numba; Section 3.2).

Hill's method (:mod:`biqs.solvers.stability`) reads the Floquet exponents of an
HB orbit from the quadratic eigenproblem ``T(lambda) q = 0``,
``T(lambda) = L0 + lambda L1 + lambda**2 diag(m)``, of size ``d' = d (2N+1)``.
Its full solution (the ``2 d'`` eigenvalues of the companion matrix) costs
``O(d'**3)`` with a large constant: at HB7 some twenty times one Newton step
of the HB itself.  Along a curve the ``d`` exponents move little from one orbit
to the next, so :func:`follow` computes each of them from the previous one:

* the guess is the previous exponent, extrapolated linearly in the orbit
  index from the two before (the previous eigenvector starts ``q``);
* Newton on the bordered system ``[T(lambda) q; c . q - 1] = 0``
  (``c = conj(q_prev) / |q_prev|**2``), factorised once and then iterated with
  that factorisation (chord steps, linear convergence at the rate of the
  guess's error over the spectral gap) until the correction of ``lambda``
  falls below :data:`TOL` of ``max(|lambda|, w)``, refactorised at most
  :data:`REFACTORISATIONS` times;
* the member of the family ``lambda + i k w`` kept is the one whose
  eigenvector is centred on the harmonic ``0`` (``|kappa| <= 1/2``, see
  :func:`centroid`); when the followed member drifts off centre the
  neighbour is computed and kept if it is more centred;
* a complex-conjugate pair is followed by one member (Hill's matrices are
  real: the other is its conjugate).

An orbit is taken only when every exponent converged and lies closer to its
guess than :data:`GAP_FRACTION` of its distance to the other exponents'
families (``lambda_j + i k w`` and their conjugates, or ``w`` for its own);
at the first orbit that fails (a collision of two exponents, a jump of the
curve, a non-finite matrix) :func:`follow` returns, and the caller computes
that orbit in full and calls it again from there.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .hb_jacobian import product_tensor

try:
    import numba
except ImportError:              # the full computation stays available without numba
    numba = None

__all__ = ["follow", "centroid", "matrices", "select", "canonical", "SAME_FAMILY",
           "SAME_FAMILY_TURNS", "TOL", "GAP_FRACTION", "CENTRE_SLACK", "EDGE_SLACK", "available"]

#: Two Hill eigenvalues belong to one family ``lambda + i k w`` when their real parts agree
#: to this (relative to ``max(|lambda|, w)``) ...
SAME_FAMILY = 1e-7
#: ... and ``Im / w`` modulo 1 to this: the truncated Hill matrix places a negative real
#: multiplier's exponents at ``Im = +-w/2`` only to its truncation error (e.g. ``0.24999991``
#: for ``w/2 = 0.25`` at HB9), while the real parts of such a conjugate pair agree to rounding.
SAME_FAMILY_TURNS = 1e-4
#: Newton's last correction of ``lambda`` relative to ``max(|lambda|, w)`` at convergence.
TOL = 1e-12
#: A followed exponent must lie closer to its guess than this fraction of its gap.
GAP_FRACTION = 0.25
#: The followed member is moved to its neighbour when ``|kappa| > 1/2 + CENTRE_SLACK`` and the
#: neighbour is more centred; it is kept when the neighbour is not (the two members
#: ``a +- i w/2`` of a negative real multiplier, ``|kappa|`` near 1/2 for both) while
#: ``|kappa| <= 1/2 + EDGE_SLACK``.
CENTRE_SLACK, EDGE_SLACK = 1e-6, 0.05
#: Chord steps per factorisation, and refactorisations per exponent.
CHORD_STEPS, REFACTORISATIONS = 6, 6
#: Muller iterations per root where following fails (:func:`_recover`).
MULLER_ITERATIONS = 60


def centroid(q: np.ndarray, harmonics: int) -> float:
    """The mean harmonic ``kappa`` of a Hill eigenvector ``q`` (d',) in complex exponentials.

    ``q`` holds, per coordinate, the coefficients ``[c_0, c_1 cos, c_1 sin, ...]``
    of the periodic factor ``p(t)`` of a Floquet solution ``p(t) e^{lambda t}``;
    ``p = sum_k p_k e^{i k w t}`` with ``p_{+-k} = (a_k -+ i b_k) / 2``, and
    ``kappa = sum_k k |p_k|**2 / sum_k |p_k|**2``.  The member
    ``lambda + i j w`` of the same family has ``kappa - j``: the physically
    meaningful member (Guillot, Lazarus, Thomas, Vergez & Cochelin 2020: the
    most symmetric eigenvector) has ``|kappa| <= 1/2``.
    """
    return float(_centroid(np.ascontiguousarray(q, dtype=complex), int(harmonics)))


def _centroid(q, N):                                        # pragma: no cover - compiled
    s = 2 * N + 1
    num = 0.0
    den = 0.0
    for b in range(q.size // s):
        o = b * s
        den += q[o].real ** 2 + q[o].imag ** 2
        for k in range(1, N + 1):
            a, c = q[o + 2 * k - 1], q[o + 2 * k]
            plus = ((a.real + c.imag) ** 2 + (a.imag - c.real) ** 2) * 0.25     # |a - i c|^2 / 4
            minus = ((a.real - c.imag) ** 2 + (a.imag + c.real) ** 2) * 0.25    # |a + i c|^2 / 4
            num += k * (plus - minus)
            den += plus + minus
    return num / den if den > 0 else 0.0


def _shift(q, N, j, out):                                   # pragma: no cover - compiled
    """``out`` = the eigenvector of the member ``lambda + i j w``: ``p'_k = p_{k+j}``."""
    s = 2 * N + 1
    p = np.empty(s, dtype=np.complex128)           # p_k at p[k + N]
    for b in range(q.size // s):
        o = b * s
        p[N] = q[o]
        for k in range(1, N + 1):
            a, c = q[o + 2 * k - 1], q[o + 2 * k]
            p[N + k] = (a - 1j * c) * 0.5
            p[N - k] = (a + 1j * c) * 0.5
        out[o] = p[N + j] if abs(j) <= N else 0.0
        for k in range(1, N + 1):                  # a_k = p_k + p_-k, b_k = i (p_k - p_-k)
            plus = p[N + k + j] if abs(k + j) <= N else 0.0
            minus = p[N - k + j] if abs(-k + j) <= N else 0.0
            out[o + 2 * k - 1] = plus + minus
            out[o + 2 * k] = 1j * (plus - minus)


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


def _det(L0, L1, m, lam, scale, A, piv):                    # pragma: no cover - compiled
    """``det(T(lam) / scale)`` (complex) by LU; 0 when singular."""
    n = m.size
    lam2 = lam * lam
    for i in range(n):
        for j in range(n):
            A[i, j] = (L0[i, j] + lam * L1[i, j]) / scale
        A[i, i] += lam2 * m[i] / scale
    if not _lu(A, piv):
        return 0.0 + 0.0j
    inverse = 1.0 + 0.0j                           # the product of U's reciprocal diagonal
    for i in range(n):
        inverse *= A[i, i]
        if piv[i] != i:
            inverse = -inverse
    return 1.0 / inverse


def _muller(L0, L1, m, g, h, roots, count, w, scale, A, piv):  # pragma: no cover - compiled
    """A root of ``det T(lambda)`` (deflated by ``roots[:count]``) near ``g`` by Muller's
    method from ``g - h, g + h, g``: (root, converged)."""
    xs = np.empty(3, dtype=np.complex128)
    fs = np.empty(3, dtype=np.complex128)
    xs[0], xs[1], xs[2] = g - h, g + h, g
    for t in range(3):
        f = _det(L0, L1, m, xs[t], scale, A, piv)
        for j in range(count):
            f /= xs[t] - roots[j]
        fs[t] = f
    for _ in range(MULLER_ITERATIONS):
        x0, x1, x2 = xs[0], xs[1], xs[2]
        f0, f1, f2 = fs[0], fs[1], fs[2]
        if f2 == 0:
            return x2, True
        r = (x2 - x1) / (x1 - x0)
        a = r * f2 - r * (1 + r) * f1 + r * r * f0
        b = (2 * r + 1) * f2 - (1 + r) ** 2 * f1 + r * r * f0
        c = (1 + r) * f2
        root = np.sqrt(b * b - 4 * a * c)
        den = b + root if abs(b + root) >= abs(b - root) else b - root
        if den == 0:
            return x2, False
        x3 = x2 - (x2 - x1) * 2 * c / den
        if not (np.isfinite(x3.real) and np.isfinite(x3.imag)):
            return x2, False
        f = _det(L0, L1, m, x3, scale, A, piv)
        for j in range(count):
            f /= x3 - roots[j]
        xs[0], xs[1], xs[2] = x1, x2, x3
        fs[0], fs[1], fs[2] = f1, f2, f
        if abs(x3 - x2) <= TOL * max(abs(x3), w):
            return x3, True
    return xs[2], False


def _self_conjugate(lam, w):                                # pragma: no cover - compiled
    """Is ``conj(lam)`` of ``lam``'s own family (``lam`` real, or ``Im lam = w/2`` to
    ``1e-4`` of a turn: a positive or negative real multiplier)?"""
    turns = 2.0 * lam.imag / w
    return abs(turns - np.floor(turns + 0.5)) <= 1e-4


#: :func:`_centre`'s answer when no member is centred.
NOT_CENTRED = 1 << 30


def _centre(L0, L1, m, N, w, x, q, moved, J, piv, F, stats):  # pragma: no cover - compiled
    """The centred member of ``x``'s family: ``(lambda, j)`` with ``lambda = x + i j w``
    (``q`` its eigenvector, in place), ``j = 0`` when ``x`` is; ``j = NOT_CENTRED`` when
    neither ``x`` nor its neighbour is."""
    kappa = _centroid(q, N)
    if abs(kappa) <= 0.5 + CENTRE_SLACK:
        return x, 0
    jj = int(np.floor(kappa + 0.5))
    _shift(q, N, jj, moved)
    y, ok = _newton(L0, L1, m, x + 1j * jj * w, moved, w, J, piv, F, stats)
    if ok and abs(_centroid(moved, N)) < abs(kappa):
        for j in range(q.size):
            q[j] = moved[j]
        return y, jj
    if abs(kappa) <= 0.5 + EDGE_SLACK:
        return x, 0
    return x, NOT_CENTRED


def _eigenvector(L0, L1, m, r, w, v, polished, J, piv, work, A, stats
                 ):                                           # pragma: no cover - compiled
    """The eigenvector ``v`` (in place, from the start in ``v``) of the root ``r`` of
    ``det T`` by one inverse iteration, then ``(r, v)`` polished by :func:`_newton` where it
    converges nearby: (lambda, ok)."""
    n = m.size
    x = r + 1e-9 * max(abs(r), w)
    lam2 = x * x
    for a in range(n):
        for b in range(n):
            A[a, b] = L0[a, b] + x * L1[a, b]
        A[a, a] += lam2 * m[a]
    if not _lu(A, piv):
        return r, False
    _lu_solve(A, piv, v)
    norm = 0.0
    for a in range(n):
        norm += v[a].real ** 2 + v[a].imag ** 2
    if not (norm > 0 and np.isfinite(norm)):
        return r, False
    for a in range(n):
        v[a] /= np.sqrt(norm)
        polished[a] = v[a]
    y, ok = _newton(L0, L1, m, r, polished, w, J, piv, work, stats)
    if ok and abs(y - r) <= 1e-6 * max(abs(y), w):
        for a in range(n):
            v[a] = polished[a]
        return y, True
    return r, True


def _recover(L0, L1, m, N, w, guess, Q, pair, new, Qnew, J, piv, A, stats
             ):                                               # pragma: no cover - compiled
    """Both exponents (``d = 2``) near their guesses where following failed (a collision):
    roots of ``det T`` by :func:`_muller` (the second deflated by the first and its
    conjugate), their eigenvectors (:func:`_eigenvector`), centred (:func:`_centre`);
    ``pair`` rebuilt.  False where a root is missing, off centre or far from its guess."""
    d, n = Q.shape
    if d != 2:
        return False
    polished = np.empty(n, dtype=np.complex128)
    work = np.empty(2 * n + 1, dtype=np.complex128)
    scale = 0.0
    for i in range(n):
        for j in range(n):
            scale = max(scale, abs(L0[i, j]))
        scale = max(scale, abs(m[i]) * w * w)
    for i in range(2):
        if i == 0:
            g = guess[0]
            count = 0
        else:                  # the member of the second guess nearest the first exponent
            g = guess[1] + 1j * w * np.floor((new[0].imag - guess[1].imag) / w + 0.5)
            new[1] = np.conj(new[0])
            count = 2 if new[0].imag != 0 else 1
        r, ok = _muller(L0, L1, m, g, 0.02 * w, new, count, w, scale, A, piv)
        if not ok or abs(r - g) > GAP_FRACTION * w:
            return False
        v = Qnew[i]
        for a in range(n):
            v[a] = Q[i, a]
        r, ok = _eigenvector(L0, L1, m, r, w, v, polished, J, piv, work, A, stats)
        if not ok:
            return False
        r, jj = _centre(L0, L1, m, N, w, r, v, polished, J, piv, work, stats)
        if jj == NOT_CENTRED:
            return False
        if abs(r.imag) <= 1e-12 * max(abs(r), w):
            r = r.real + 0.0j
        new[i] = r
        if i == 0 and not _self_conjugate(r, w):       # a complex pair
            new[1] = np.conj(r)
            for a in range(n):
                Qnew[1, a] = np.conj(v[a])
            pair[0], pair[1] = 1, 0
            return True
        if i == 1 and not _self_conjugate(r, w):
            return False
    pair[0], pair[1] = -1, -1
    return True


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


def _select_one(lam, vec, w, d, N, chosen, columns):         # pragma: no cover - compiled
    """:func:`biqs.solvers.stability._select` for one orbit: the ``d`` exponents among the
    eigenvalues ``lam`` (m,) with eigenvectors ``vec`` (d', m), into ``chosen`` (d,) and
    ``columns`` (d,); how many were found."""
    m = lam.size
    kappa = np.empty(m)
    for j in range(m):
        kappa[j] = abs(_centroid(vec[:, j], N))
    order = np.argsort(kappa, kind="mergesort")
    count = 0
    for t in range(m):
        j = order[t]
        c = lam[j]
        scale = max(abs(c), w)
        same = False
        for i in range(count):
            turns = (c.imag - chosen[i].imag) / w
            whole = np.floor(turns + 0.5)
            if (abs(c.real - chosen[i].real) <= SAME_FAMILY * scale
                    and abs(turns - whole) <= SAME_FAMILY_TURNS and abs(whole) >= 1):
                same = True
        if not same:
            chosen[count] = c
            columns[count] = j
            count += 1
            if count == d:
                break
    return count


def _canonical(lam, omega, out):                            # pragma: no cover - compiled
    """:func:`biqs.solvers.stability._canonical` of ``lam`` (K, d) into ``out``."""
    K, d = lam.shape
    for k in range(K):
        w = omega[k]
        for i in range(d):
            x = lam[k, i]
            x = x - 1j * w * np.floor(x.imag / w + 0.5)
            if abs(abs(x.imag) / w - 0.5) <= SAME_FAMILY_TURNS:
                partner = False
                for j in range(d):
                    if j != i and abs(lam[k, j] - np.conj(lam[k, i])) <= \
                            1e-12 * max(abs(lam[k, i]), w):
                        partner = True
                if not partner:
                    x = x.real + 1j * abs(x.imag)
            out[k, i] = x
        for i in range(1, d):                      # by real part, then imaginary, descending
            x = out[k, i]
            j = i - 1
            while j >= 0 and (out[k, j].real < x.real or
                              (out[k, j].real == x.real and out[k, j].imag < x.imag)):
                out[k, j + 1] = out[k, j]
                j -= 1
            out[k, j + 1] = x


available = numba is not None
if available:
    _jit = numba.njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
    _modulus = _jit(_modulus)
    _centroid, _shift, _lu, _lu_solve = _jit(_centroid), _jit(_shift), _jit(_lu), _jit(_lu_solve)
    _residual, _newton, _gap = _jit(_residual), _jit(_newton), _jit(_gap)
    _matrices, _det, _muller, _recover = _jit(_matrices), _jit(_det), _jit(_muller), _jit(_recover)
    _self_conjugate, _centre = _jit(_self_conjugate), _jit(_centre)
    _eigenvector = _jit(_eigenvector)
    _select_one, _canonical = _jit(_select_one), _jit(_canonical)
    _follow = _jit(_follow)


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


def select(lam: np.ndarray, vec: np.ndarray, omega: float, d: int, harmonics: int
           ) -> tuple[np.ndarray, np.ndarray]:
    """The ``d`` centred exponents among one orbit's Hill eigenvalues ``lam`` (m,) with
    eigenvectors ``vec`` (d', m): ``(exponents (d,), columns (d,))`` (NaN where fewer)."""
    chosen = np.full(d, np.nan, dtype=complex)
    columns = np.zeros(d, dtype=np.int64)
    _select_one(np.ascontiguousarray(lam, dtype=complex), np.ascontiguousarray(vec, dtype=complex),
                float(omega), int(d), int(harmonics), chosen, columns)
    return chosen, columns


def canonical(lam: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """:func:`biqs.solvers.stability._canonical` (compiled): the strip members (K, d), sorted."""
    out = np.empty_like(lam)
    _canonical(np.ascontiguousarray(lam), np.ascontiguousarray(omega, dtype=float), out)
    return out
