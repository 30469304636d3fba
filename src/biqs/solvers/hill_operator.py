"""Hill's problem of one orbit: its real-basis matrices, and its form in complex
exponentials, assembled and applied (numba).

:func:`matrices` builds ``L0``, ``L1`` on the HB's real harmonics (the full
eigen-decomposition of :mod:`biqs.solvers.stability` starts from them).

The Hill problem ``T(lambda) q = 0`` of :mod:`biqs.solvers.stability`
(``T = L0 + lambda L1 + lambda**2 diag(m)`` on the HB's real harmonics) takes
a simpler form on the complex exponentials ``p_k e^{i k w t}``,
``k = -N..N`` (the similarity ``p_0 = q_0``, ``p_{+-k} = (a_k -+ i b_k) / 2``
of the real coefficients ``[q_0, a_1, b_1, ...]``, which keeps every
eigenvalue and the determinant).  With ``Lambda = diag(lambda + i k w)`` and
the Toeplitz matrices ``K_{jk} = kappa_{j-k}``, ``C_{jk} = gamma_{j-k}`` of the
Fourier coefficients of ``dQ/du`` and ``dQ/du'`` along the orbit
(``kappa_l = mean(dQ/du e^{-i l theta})``, ``|l| <= 2N``):

* relative motion (``d = 2``): ``T(lambda) = K + C Lambda + m_eq Lambda**2``;
* two masses (``d = 4``, base stiffness ``kb``): with the link ``S = K + C Lambda``
  acting on ``p_1 - p_2``,
  ``T = [[S + m1 Lambda**2, -S], [-S, S + m2 Lambda**2 + kb]]``.

An orbit's operator is the tuple ``op = (kappa, gamma, masses, kb)``:
``kappa``, ``gamma`` (4N+1,) complex at index ``l + 2N``, ``masses`` (1,) or (2,).
Each entry of ``T`` costs one complex multiply-add (no matrices ``L0``,
``L1`` to build per orbit), and ``T(lambda) p`` two Toeplitz products.  The
follower (:mod:`biqs.solvers.hill_kernel`) truncates it at an order ``H <= N``
by passing the central ``4H+1`` coefficients, and the harmonics ``|k| <= H`` of
the eigenvectors (:func:`_window`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .hb_jacobian import product_tensor

try:
    import numba
except ImportError:              # the full computation stays available without numba
    numba = None

__all__ = ["operator", "matrices", "to_exponentials", "to_real", "available", "compiled"]

#: Whether the Hill kernels are compiled (numba installed); without, Hill's method computes
#: every orbit in full with numpy.
available = numba is not None


def compiled(function, inline: bool = False):
    """``function`` compiled as every Hill kernel is (numba, cached, numpy's error model,
    reassociation for vector instructions), or ``function`` itself without numba.

    ``inline``: compiled into each caller (numba's IR inlining): for the small functions
    called once per chord step, where a call's own cost (about 30 ns) is that of the
    arithmetic at HB1."""
    if not available:
        return function
    return numba.njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"},
                      inline="always" if inline else "never")(function)


def _spectra(spec, kappa, gamma):                           # pragma: no cover - compiled
    """``kappa``, ``gamma`` (4N+1,) from the Fourier sums ``spec`` (2, 4N+1)
    (``[mean(w), mean(w cos l theta), mean(w sin l theta), ...]``, l = 1..2N)."""
    H = (spec.shape[1] - 1) // 2
    kappa[H] = spec[0, 0]
    gamma[H] = spec[1, 0]
    for l in range(1, H + 1):
        kappa[H + l] = complex(spec[0, 2 * l - 1], -spec[0, 2 * l])
        kappa[H - l] = complex(spec[0, 2 * l - 1], spec[0, 2 * l])
        gamma[H + l] = complex(spec[1, 2 * l - 1], -spec[1, 2 * l])
        gamma[H - l] = complex(spec[1, 2 * l - 1], spec[1, 2 * l])


def _fill(op, w, lam, A):                                   # pragma: no cover - compiled
    """``A[:n, :n] = T(lam)`` (n = d' = blocks (2N+1))."""
    kappa, gamma, masses, kb = op
    H = (kappa.size - 1) // 2
    N = H // 2
    s = 2 * N + 1
    two = masses.size == 2
    for j in range(s):
        for k in range(s):
            e = kappa[j - k + H] + gamma[j - k + H] * complex(lam.real, lam.imag + (k - N) * w)
            A[j, k] = e
            if two:
                A[j, s + k] = -e
                A[s + j, k] = -e
                A[s + j, s + k] = e
    for b in range(masses.size):
        for j in range(s):
            x = complex(lam.real, lam.imag + (j - N) * w)
            A[b * s + j, b * s + j] += masses[b] * x * x
    if two:
        for j in range(s):
            A[s + j, s + j] += kb


def _apply(op, w, lam, q, out, derivative, work):           # pragma: no cover - compiled
    """``out = T(lam) q`` (n,), and with ``derivative`` ``out = T'(lam) q`` instead;
    ``work`` (2, s) complex."""
    kappa, gamma, masses, kb = op
    H = (kappa.size - 1) // 2
    N = H // 2
    s = 2 * N + 1
    two = masses.size == 2
    for k in range(s):                             # z = p_1 - p_2 (or p), y = Lambda z
        z = q[k] - q[s + k] if two else q[k]
        work[0, k] = 0.0 if derivative else z
        work[1, k] = z if derivative else complex(lam.real, lam.imag + (k - N) * w) * z
    for j in range(s):
        link = 0.0 + 0.0j                          # the link: K z + C y (Toeplitz)
        for k in range(s):
            link += kappa[j - k + H] * work[0, k] + gamma[j - k + H] * work[1, k]
        x = complex(lam.real, lam.imag + (j - N) * w)
        scale = 2.0 * x if derivative else x * x
        out[j] = link + masses[0] * scale * q[j]
        if two:
            out[s + j] = masses[1] * scale * q[s + j] - link
            if not derivative:
                out[s + j] += kb * q[s + j]


def _mean_harmonic(p, N):                                   # pragma: no cover - compiled
    """``kappa = sum_k k |p_k|**2 / sum_k |p_k|**2`` of an eigenvector ``p`` (d',) in
    complex exponentials (:func:`~biqs.solvers.hill_members.centroid` on the real basis)."""
    s = 2 * N + 1
    num = 0.0
    den = 0.0
    for a in range(p.size):
        size = p[a].real ** 2 + p[a].imag ** 2
        num += (a % s - N) * size
        den += size
    return num / den if den > 0 else 0.0


def _shift(p, N, j, out):                                   # pragma: no cover - compiled
    """``out`` = the eigenvector of the member ``lambda + i j w``: ``p'_k = p_{k+j}``."""
    s = 2 * N + 1
    for a in range(p.size):
        o = a - a % s
        k = a % s + j
        out[a] = p[o + k] if 0 <= k < s else 0.0


def _conjugate(p, N, out):                                  # pragma: no cover - compiled
    """``out`` = the eigenvector of ``conj(lambda)`` from ``p`` of ``lambda``:
    ``conj(p_{-k})`` (Hill's matrices are those of a real equation)."""
    s = 2 * N + 1
    for a in range(p.size):
        o = a - a % s
        out[a] = np.conj(p[o + s - 1 - a % s])


def _window(full, N, H, out):                               # pragma: no cover - compiled
    """``out`` (blocks (2H+1),) = the harmonics ``|k| <= H`` of ``full`` (blocks (2N+1),)."""
    s, t = 2 * N + 1, 2 * H + 1
    for b in range(full.size // s):
        for k in range(t):
            out[b * t + k] = full[b * s + k + N - H]


def _unwindow(window, N, H, out):                           # pragma: no cover - compiled
    """``out`` (blocks (2N+1),) = ``window`` (blocks (2H+1),), zero beyond ``|k| = H``."""
    s, t = 2 * N + 1, 2 * H + 1
    for a in range(out.size):
        out[a] = 0.0
    for b in range(out.size // s):
        for k in range(t):
            out[b * s + k + N - H] = window[b * t + k]


def _tail(p, H, depth):                                     # pragma: no cover - compiled
    """``max |p_k|**2 / max |p|**2`` over the harmonics ``|k| = H - depth`` of ``p``
    (blocks (2H+1),): the size of the truncated eigenvector at its edge (``depth = 0``)."""
    t = 2 * H + 1
    big = 0.0
    edge = 0.0
    for a in range(p.size):
        size = p[a].real ** 2 + p[a].imag ** 2
        big = max(big, size)
        k = a % t
        if k == depth or k == t - 1 - depth:
            edge = max(edge, size)
    return edge / big if big > 0 else 0.0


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


_spectra = compiled(_spectra, inline=True)
_window = compiled(_window, inline=True)
_unwindow = compiled(_unwindow, inline=True)
_tail = compiled(_tail, inline=True)
_matrices = compiled(_matrices)
_conjugate = compiled(_conjugate, inline=True)
_fill = compiled(_fill, inline=True)
_apply = compiled(_apply, inline=True)
_mean_harmonic = compiled(_mean_harmonic, inline=True)
_shift = compiled(_shift, inline=True)


def operator(spec: np.ndarray, masses: np.ndarray, kb: float) -> tuple:
    """The operator ``(kappa, gamma, masses, kb)`` of one orbit from its Fourier sums
    ``spec`` (2, 4N+1) (module docstring)."""
    L = spec.shape[1]
    kappa, gamma = np.empty(L, dtype=complex), np.empty(L, dtype=complex)
    _spectra(np.ascontiguousarray(spec, dtype=float), kappa, gamma)
    return kappa, gamma, np.ascontiguousarray(masses, dtype=float), float(kb)


def to_exponentials(q: np.ndarray, harmonics: int) -> np.ndarray:
    """Real-basis coefficients ``q`` (..., d') per block ``[q_0, a_1, b_1, ...]`` as
    ``p_k``, ``k = -N..N`` (..., d')."""
    N = int(harmonics)
    s = 2 * N + 1
    q = np.asarray(q)
    blocks = q.reshape(*q.shape[:-1], -1, s)
    a, b = blocks[..., 1::2], blocks[..., 2::2]
    p = np.concatenate([((a + 1j * b) / 2)[..., ::-1], blocks[..., :1], (a - 1j * b) / 2],
                       axis=-1)
    return np.ascontiguousarray(p.reshape(q.shape))


def to_real(p: np.ndarray, harmonics: int) -> np.ndarray:
    """The inverse of :func:`to_exponentials`."""
    N = int(harmonics)
    s = 2 * N + 1
    p = np.asarray(p)
    blocks = p.reshape(*p.shape[:-1], -1, s)
    plus, minus = blocks[..., N + 1:], blocks[..., N - 1::-1]
    q = np.empty(blocks.shape, dtype=complex)
    q[..., 0] = blocks[..., N]
    q[..., 1::2] = plus + minus
    q[..., 2::2] = 1j * (plus - minus)
    return q.reshape(p.shape)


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
