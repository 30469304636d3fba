"""The paper's design and study values, defined once for the figures and the claims.

``REF`` is the reference design of Section 4 (:class:`~biqs.params.Params` with
its defaults); ``FORCE`` the amplitude of ``F = 2 cos(ω t)`` (Figs. 8-18);
``IMPULSE`` the impulse of Section 4.6 (N s); ``STUDY_VALUES`` the values of
each parameter study (Figs. 7, 10-15 and 22-29).  The paper does not state the
values of ``l`` (Figs. 12, 26) and ``m2`` (Figs. 14, 29): those used here
bracket the reference value.
"""

from __future__ import annotations

import math

from ..params import Params

__all__ = ["REF", "FORCE", "IMPULSE", "STUDY_VALUES"]

REF = Params()
FORCE = 2.0
IMPULSE = 0.6

#: parameter -> the values of its study; ``"impulse"`` (N s) is the study of Fig. 22.
STUDY_VALUES: dict[str, list[float]] = {
    "impulse": [0.6, 0.8, 1.0],
    "n": [2, 3, 4],
    "theta0": [math.pi / 6, math.pi / 4, math.pi / 3],
    "l": [0.2, 0.3, 0.4],
    "c": [0.2, 0.3, 0.4],
    "m1": [2.0, 3.0, 4.0],
    "m2": [50.0, 100.0, 200.0],
    "k": [1200.0, 1500.0, 2000.0],
}
