"""Analyses built on the solvers: impulse responses, frequency responses, studies."""

from .impulse import ImpulseMetrics, ImpulseResponse, impulse_metrics, impulse_response

__all__ = ["impulse_response", "impulse_metrics", "ImpulseResponse", "ImpulseMetrics"]
# (frequency responses: biqs.analysis.frequency_response; parameter studies: biqs.analysis.studies)
