"""Curve tools: peaks of sampled curves."""

from __future__ import annotations

import numpy as np

__all__ = ["peaks"]


def peaks(omega: np.ndarray, values: np.ndarray, omega_min: float | None = None
          ) -> list[tuple[float, float]]:
    """Interior local maxima ``(omega, value)`` of a curve, refined by a parabola.

    ``omega_min`` skips the rise towards ``omega -> 0`` of a free-floating system.
    """
    out = []
    for i in range(1, len(values) - 1):
        if values[i] >= values[i - 1] and values[i] > values[i + 1]:
            if omega_min is not None and omega[i] < omega_min:
                continue
            x0, x1, x2 = omega[i - 1:i + 2]
            y0, y1, y2 = values[i - 1:i + 2]
            den = (x0 - x1) * (x0 - x2) * (x1 - x2)
            A_ = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
            B_ = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / den
            if A_ < 0:
                xv = -B_ / (2 * A_)
                C_ = y1 - A_ * x1**2 - B_ * x1
                out.append((float(xv), float(A_ * xv**2 + B_ * xv + C_)))
            else:
                out.append((float(omega[i]), float(values[i])))
    return out
