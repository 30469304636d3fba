"""Analyses built on the solvers: impulse responses, frequency responses, studies.

* :mod:`.impulse` — responses to an impulse (Section 4.3);
* :mod:`.frequency_response` — the HB driver and its result (Sections 4.1-4.5), with
  :mod:`.sweep` (the sweep strategy), :mod:`.curves` (peaks, refinement) and
  :mod:`.steady_state` (the RK4 check of Fig. 8);
* :mod:`.studies` — one parameter varied over a list of values.

The function :func:`biqs.frequency_response` is not re-exported here, where
its name would hide the module :mod:`biqs.analysis.frequency_response`.
"""

from .curves import Peak
from .frequency_response import FrequencyResponse
from .impulse import ImpulseMetrics, ImpulseResponse, impulse_metrics, impulse_response
from .steady_state import SteadyState, SteadyStateComparison, steady_state_amplitudes

__all__ = ["impulse_response", "impulse_metrics", "ImpulseResponse", "ImpulseMetrics",
           "FrequencyResponse", "Peak", "steady_state_amplitudes",
           "SteadyState", "SteadyStateComparison"]
