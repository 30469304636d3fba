"""The linearised isolator: natural frequencies (Eqs. 21-22) and state matrix."""

from __future__ import annotations

import numpy as np

from .base import Isolator

__all__ = ["natural_frequencies", "linear_state_matrix", "fastest_linear_rate"]


def natural_frequencies(model: Isolator) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies ``(Omega1, Omega2)`` of the linearised isolator.

    Solves ``|K - Omega**2 M| = 0`` (Eq. 21) with
    ``K = [[a1, -a1], [-a1, a1 + kb]]`` and ``M = diag(m1, m2)``, where
    ``a1 = G'(0)`` is the linear stiffness.  For ``kb = 0`` this is Eq. (22):
    ``Omega1 = 0`` (rigid-body mode) and
    ``Omega2 = sqrt(a1 (m1 + m2) / (m1 m2))``.

    Returns
    -------
    (Omega1, Omega2) : floats for one design, arrays of shape (B,) for a batch
    """
    a1, m1, m2, kb = model.linear_stiffness, model.m1, model.m2, model.kb
    b = a1 * (m1 + m2) + kb * m1
    root = np.sqrt(np.maximum(b * b - 4.0 * m1 * m2 * a1 * kb, 0.0))
    high = (b + root) / (2.0 * m1 * m2)
    low = np.where(high > 0, a1 * kb / (m1 * m2 * np.where(high > 0, high, 1.0)), 0.0)
    omega1, omega2 = np.sqrt(low), np.sqrt(high)
    if np.ndim(omega1) == 0:
        return float(omega1), float(omega2)
    return omega1, omega2


def linear_state_matrix(model: Isolator) -> np.ndarray:
    """State matrix ``A`` of the linearisation at rest, ``x' = A x``.

    The state is ``x = [y1, y2, y1', y2']``; the shape is ``batch_shape + (4, 4)``.
    """
    a1 = np.asarray(model.linear_stiffness, dtype=float)
    g0 = np.asarray(model.linear_damping, dtype=float)
    m1, m2, kb = (np.asarray(x, dtype=float) for x in (model.m1, model.m2, model.kb))
    shape = np.broadcast_shapes(a1.shape, g0.shape, m1.shape, m2.shape, kb.shape)
    A = np.zeros(shape + (4, 4))
    A[..., 0, 2] = 1.0
    A[..., 1, 3] = 1.0
    A[..., 2, 0], A[..., 2, 1] = -a1 / m1, a1 / m1
    A[..., 2, 2], A[..., 2, 3] = -g0 / m1, g0 / m1
    A[..., 3, 0], A[..., 3, 1] = a1 / m2, -(a1 + kb) / m2
    A[..., 3, 2], A[..., 3, 3] = g0 / m2, -g0 / m2
    return A


def fastest_linear_rate(model: Isolator) -> np.ndarray:
    """Largest ``|lambda|`` of the linearised system (per design), in 1/s."""
    return np.max(np.abs(np.linalg.eigvals(linear_state_matrix(model))), axis=-1)
