"""Solvers: time integration, harmonic balance, nonlinear solvers, continuation, stability."""

from .continuation import ContinuationResult, Fold, continue_curve
from .harmonic_balance import HarmonicBalance, HarmonicBasis, half_peak_to_peak
from .integrate import RK4, ButcherTableau, TimeResponse, integrate
from .nonlinear import SolveResult, newton, oia
from .stability import floquet_multipliers, is_stable

__all__ = ["integrate", "TimeResponse", "ButcherTableau", "RK4",
           "HarmonicBalance", "HarmonicBasis", "half_peak_to_peak",
           "newton", "oia", "SolveResult",
           "continue_curve", "ContinuationResult", "Fold",
           "floquet_multipliers", "is_stable"]
