"""Solvers: time integration, harmonic balance, nonlinear solvers, continuation, stability.

Time integration: :mod:`~biqs.solvers.integrate` (the driver and
:class:`TimeResponse`), :mod:`~biqs.solvers.rk` (Butcher tableaus and the
batched explicit Runge-Kutta engine), :mod:`~biqs.solvers.dop853` (the
adaptive reference) and :mod:`~biqs.solvers.progress` (the progress bar).
"""

from .continuation import ContinuationResult, Fold, continue_curve
from .harmonic_balance import HarmonicBalance, HarmonicBasis, half_peak_to_peak
from .integrate import TimeResponse, integrate
from .nonlinear import SolveResult, newton, oia
from .rk import RK4, ButcherTableau
from .stability import floquet_multipliers, is_stable

__all__ = ["integrate", "TimeResponse", "ButcherTableau", "RK4",
           "HarmonicBalance", "HarmonicBasis", "half_peak_to_peak",
           "newton", "oia", "SolveResult",
           "continue_curve", "ContinuationResult", "Fold",
           "floquet_multipliers", "is_stable"]
