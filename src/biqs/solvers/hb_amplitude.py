"""Half peak-to-peak amplitudes of many HB orbits, compiled.

The amplitudes ``A_y1, A_y2`` of every point of every swept curve
(Section 4.4.4) are :func:`~biqs.solvers.harmonic_balance.half_peak_to_peak`
of the HB coefficients: the extrema of a trigonometric polynomial of order
``N``, found on ``64 N + 1`` samples per period and polished by six Newton
steps on ``dy/d(theta) = 0`` (each clipped to 0.05 rad).
:func:`half_peak_to_peak_many` runs that same procedure for each orbit in one
compiled loop (numba) instead of numpy passes over ``(..., 64 N + 1)``
arrays; the tests check it against the reference to rounding.
"""

from __future__ import annotations

import numpy as np

from .harmonic_balance import HarmonicBasis, half_peak_to_peak

try:
    import numba
except ImportError:              # the numpy path stays available without numba
    numba = None

__all__ = ["half_peak_to_peak_many"]

_POLISH_STEPS, _POLISH_CLIP = 6, 0.05


def _kernel(c, ST, phases, N, out):                        # pragma: no cover - compiled
    R, n = c.shape
    M = ST.shape[1]
    values = np.empty(M)
    for r in range(R):
        imax, imin = 0, 0
        vmax, vmin = -np.inf, np.inf
        for m in range(M):
            values[m] = 0.0
        for j in range(n):            # the samples together (vector instructions), each
            cj = c[r, j]              # summed over j in the same order as a dot product
            for m in range(M):
                values[m] += cj * ST[j, m]
        for m in range(M):
            v = values[m]
            if v > vmax:             # the first extreme sample, as numpy's argmax / argmin
                vmax, imax = v, m
            if v < vmin:
                vmin, imin = v, m
        if not (np.isfinite(vmax) and np.isfinite(vmin)):
            out[r] = np.nan
            continue
        ext = np.empty(2)
        for e in range(2):
            theta = phases[imax] if e == 0 else phases[imin]
            for _ in range(_POLISH_STEPS):
                d1, d2 = 0.0, 0.0
                c1, s1 = np.cos(theta), np.sin(theta)
                ct, st = c1, s1                     # cos i theta, sin i theta by recurrence
                for i in range(1, N + 1):
                    a, b = c[r, 2 * i - 1], c[r, 2 * i]
                    d1 += i * (-a * st + b * ct)
                    d2 += i * i * (-a * ct - b * st)
                    ct, st = ct * c1 - st * s1, st * c1 + ct * s1
                delta = d1 / d2 if d2 != 0 else 0.0
                theta -= min(max(delta, -_POLISH_CLIP), _POLISH_CLIP)
            y = c[r, 0]
            c1, s1 = np.cos(theta), np.sin(theta)
            ct, st = c1, s1
            for i in range(1, N + 1):
                y += c[r, 2 * i - 1] * ct + c[r, 2 * i] * st
                ct, st = ct * c1 - st * s1, st * c1 + ct * s1
            ext[e] = y
        out[r] = 0.5 * (ext[0] - ext[1])


_compiled = None if numba is None else numba.njit(cache=True, error_model="numpy")(_kernel)


def half_peak_to_peak_many(coefficients: np.ndarray, harmonics: int) -> np.ndarray:
    """``(max y - min y) / 2`` of each trigonometric polynomial ``coefficients`` (..., 2N+1).

    The procedure of :func:`~biqs.solvers.harmonic_balance.half_peak_to_peak`
    (which it falls back to without numba, or for ``N = 1``); shape (...).
    """
    c = np.asarray(coefficients, dtype=float)
    if _compiled is None or harmonics == 1:
        return half_peak_to_peak(c, harmonics)
    basis = HarmonicBasis(harmonics, 64 * harmonics + 1)
    flat = np.ascontiguousarray(c.reshape(-1, c.shape[-1]))
    out = np.empty(flat.shape[0])
    _compiled(flat, np.ascontiguousarray(basis.synthesis.T), np.ascontiguousarray(basis.phases),
              int(harmonics), out)
    return out.reshape(c.shape[:-1])
