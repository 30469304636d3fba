"""Synthetic measurements from an independent integration (scipy's DOP853 of forces written here).

The forces are written out in this file, not taken from biqs: the SMD
``Q = k u + Cd u'``, the exact BIQS of Eqs. (13), (14), (23) and a hardening
Duffing ``Q = k1 u + k3 u**3 + c0 u'``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp


def smd_force(k: float, Cd: float):
    return lambda u, du: k * u + Cd * du


def duffing_force(k1: float, k3: float, c0: float):
    return lambda u, du: k1 * u + k3 * u**3 + c0 * du


def biqs_force(k: float, c: float, Cd: float, n: int = 2, theta0: float = math.pi / 6,
               l: float = 0.2):
    nx = 3 * n + 1

    def q(u, du):
        s = l * math.sin(theta0) - u / (2 * n)
        r2 = l * l - s * s
        D = nx * c / (2 * n * n * r2) + Cd
        G = -k * u / n**2 - (2 * k * l * math.cos(theta0) / n) * s / np.sqrt(r2) \
            + 2 * k * l * math.sin(theta0) / n
        return D * du + G
    return q


def impulse_history(force, t: np.ndarray, impulse: float, m1: float = 2.0, m2: float = 100.0,
                    trigger: float = 0.0) -> dict[str, np.ndarray]:
    """``y1, y2, u, a1, a2`` at times ``t`` after an impulse on m1 at ``trigger`` (rest before)."""
    def rhs(_, y):
        q = force(y[0] - y[1], y[2] - y[3])
        return [y[2], y[3], -q / m1, q / m2]

    after = t >= trigger
    sol = solve_ivp(rhs, (0.0, float(t[-1] - trigger)), [0.0, 0.0, impulse / m1, 0.0],
                    method="DOP853", t_eval=t[after] - trigger, rtol=1e-12, atol=1e-14)
    y1, y2, v1, v2 = (np.zeros(t.size) for _ in range(4))
    y1[after], y2[after], v1[after], v2[after] = sol.y
    q = np.where(after, force(y1 - y2, v1 - v2), 0.0)
    return {"y1": y1, "y2": y2, "u": y1 - y2, "a1": -q / m1, "a2": q / m2}


def swept_amplitudes(force, omega: np.ndarray, A: float, m1: float = 2.0, m2: float = 100.0,
                     periods: int = 60, settle: int = 45) -> dict[str, np.ndarray]:
    """Half peak-to-peak amplitudes of ``y1`` and ``y2`` along a slow sweep of ``omega``
    (each frequency started from the previous one's end state), by long DOP853 runs of the
    relative motion ``m_eq u'' + Q = (m_eq/m1) A cos(w t)`` (kb = 0), with the centre of
    mass's periodic motion ``y_c = -A cos(w t) / (M w**2)`` added:
    ``y1 = y_c + (m2/M) u``, ``y2 = y_c - (m1/M) u``."""
    m_eq = m1 * m2 / (m1 + m2)
    state = np.zeros(2)
    M = m1 + m2
    out = {"amplitude_y1": [], "amplitude_y2": []}
    for w in omega:
        T = 2 * math.pi / w
        def rhs(t, z):
            return [z[1], (m_eq / m1 * A * math.cos(w * t) - force(z[0], z[1])) / m_eq]
        t_eval = np.linspace(settle * T, periods * T, 200 * (periods - settle))
        # rtol 1e-8: the amplitudes within 1e-10 of rtol 1e-10's, far below a record's noise
        sol = solve_ivp(rhs, (0.0, periods * T), state, method="DOP853", t_eval=t_eval,
                        rtol=1e-8, atol=1e-11)
        u = sol.y[0]
        yc = -A * np.cos(w * sol.t) / (M * w * w)
        for name, y in (("amplitude_y1", yc + m2 / M * u), ("amplitude_y2", yc - m1 / M * u)):
            out[name].append(0.5 * (y.max() - y.min()))
        state = sol.y[:, -1]
    return {k: np.array(v) for k, v in out.items()}


def forced_history(force, t: np.ndarray, t_F: np.ndarray, F: np.ndarray, m1: float = 2.0,
                   m2: float = 100.0) -> dict[str, np.ndarray]:
    """``a1`` and ``u`` at times ``t`` under the force ``F`` (linear between the samples
    ``t_F``, zero after them) on m1 from rest at ``t_F[0]``: DOP853 restarted at every
    sample where the force is non-zero (its slope changes there)."""
    def rhs(s, y):
        q = force(y[0] - y[1], y[2] - y[3])
        f = float(np.interp(s, t_F, F, right=0.0))
        return [y[2], y[3], (f - q) / m1, q / m2]

    active = np.flatnonzero(F != 0.0)
    edges = np.unique(np.r_[t_F[0], t_F[:active[-1] + 2], t[-1]])
    state, pieces = np.zeros(4), []
    for a, b in zip(edges[:-1], edges[1:]):
        inside = t[(t >= a) & (t < b)] if b < t[-1] else t[t >= a]
        sol = solve_ivp(rhs, (a, b), state, method="DOP853", rtol=1e-12, atol=1e-14,
                        dense_output=True)
        pieces.append(sol.sol(inside).reshape(4, -1))
        state = sol.y[:, -1]
    y = np.concatenate(pieces, axis=1)
    q = force(y[0] - y[1], y[2] - y[3])
    f = np.interp(t, t_F, F, right=0.0)
    return {"a1": (f - q) / m1, "u": y[0] - y[1]}
