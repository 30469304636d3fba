"""Closed-form references shared by the tests."""

from __future__ import annotations

import numpy as np


def smd_receptance(p, smd, omega, A):
    """Amplitudes ``(A_y1, A_y2)`` of the SMD under ``F = A cos(omega t)``, in closed form.

    Relative motion ``m_eq u'' + Cd u' + k u = (m_eq/m1) F`` and centre of mass
    ``M yc'' = F`` (free floating, ``kb = 0``).
    """
    M = p.m1 + p.m2
    meq = p.m1 * p.m2 / M
    k, cd = float(smd.k), float(smd.Cd)
    U = (meq / p.m1) * A / (k - meq * omega**2 + 1j * cd * omega)
    Yc = -A / (M * omega**2)
    return np.abs(Yc + p.m2 / M * U), np.abs(Yc - p.m1 / M * U)
