"""Cached computations shared by the figures and the claims report.

Every curve of Section 4 is computed once per run: :func:`frf` caches
frequency responses by design, form, HB order and grid.  ``CONVERGED_ORDER``
is the HB order used for the converged values (the report shows that
``N = 5`` and ``N = 7`` agree); ``PAPER_ORDER = 1`` with the Taylor form is
the paper's own method.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..analysis.frequency_response import FrequencyResponse, frequency_response, peaks
from ..analysis.studies import make_isolator
from ..params import Params
from .values import FORCE, REF

__all__ = ["CONVERGED_ORDER", "PAPER_ORDER", "grid", "frf", "refined_peak", "refined_max"]

CONVERGED_ORDER = 5
PAPER_ORDER = 1


def grid(name: str, quick: bool = False) -> np.ndarray:
    """Frequency grids: ``"main"`` 0.3-30 (the paper's Figs. 8, 10-18), ``"wide"`` to 300."""
    if name == "main":
        return np.linspace(0.3, 30.0, 120 if quick else 600)
    if name == "wide":
        return np.geomspace(0.3, 300.0, 80 if quick else 400)
    raise KeyError(name)


@lru_cache(maxsize=256)
def _frf(params: Params, isolator: str, form: str, order: int, omega: tuple[float, ...],
         stability: bool) -> FrequencyResponse:
    model = make_isolator(params, isolator, form)
    return frequency_response(model, np.array(omega), FORCE, harmonics=order, stability=stability)


def frf(params: Params = REF, *, isolator: str = "biqs", form: str = "exact",
        order: int = CONVERGED_ORDER, omega: np.ndarray | None = None, quick: bool = False,
        stability: bool = False) -> FrequencyResponse:
    """A cached frequency response under ``F = 2 cos(w t)``."""
    w = grid("main", quick) if omega is None else omega
    return _frf(params, isolator, form, order, tuple(np.round(w, 12)), stability)


def refined_peak(params: Params = REF, which: str = "amplitude_y1", *, isolator: str = "biqs",
                 form: str = "exact", order: int = CONVERGED_ORDER, quick: bool = False,
                 omega_min: float = 2.0) -> tuple[float, float]:
    """The resonance peak ``(omega, value)``: the highest interior maximum above
    ``omega_min``, refined on a fine local grid and by a parabola."""
    coarse = frf(params, isolator=isolator, form=form, order=order, quick=quick)
    found = peaks(coarse.omega, getattr(coarse, which), omega_min)
    if not found:
        raise ValueError(f"no peak of {which} above omega = {omega_min}")
    w0 = max(found, key=lambda p: p[1])[0]
    step = coarse.omega[1] - coarse.omega[0]
    local = np.linspace(w0 - 2 * step, w0 + 2 * step, 41 if quick else 201)
    fine = frf(params, isolator=isolator, form=form, order=order, omega=local)
    return max(peaks(fine.omega, getattr(fine, which)), key=lambda p: p[1])


def refined_max(params: Params = REF, which: str = "transmissibility", *, isolator: str = "biqs",
                form: str = "exact", order: int = CONVERGED_ORDER, quick: bool = False
                ) -> tuple[float, float]:
    """The global maximum ``(omega, value)`` of a curve over the main grid, refined locally."""
    coarse = frf(params, isolator=isolator, form=form, order=order, quick=quick)
    values = getattr(coarse, which)
    k = int(np.nanargmax(values))
    step = coarse.omega[1] - coarse.omega[0]
    local = np.linspace(max(coarse.omega[k] - 2 * step, 1e-3), coarse.omega[k] + 2 * step,
                        81 if quick else 801)
    fine = frf(params, isolator=isolator, form=form, order=order, omega=local)
    v = getattr(fine, which)
    j = int(np.nanargmax(v))
    found = peaks(fine.omega, v)
    return max(found, key=lambda p: p[1]) if found else (float(fine.omega[j]), float(v[j]))
