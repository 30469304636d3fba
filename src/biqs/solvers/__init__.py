"""Solvers: time integration, harmonic balance, nonlinear solvers, continuation."""

from .integrate import RK4, ButcherTableau, TimeResponse, integrate

__all__ = ["integrate", "TimeResponse", "ButcherTableau", "RK4"]
