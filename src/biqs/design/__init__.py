"""Design at scale: metrics of many designs without their time histories.

* :mod:`biqs.design.metrics` — the metrics a study computes, their units, and
  the design status codes.
* :mod:`biqs.design.impulse_metrics` — impulse metrics and stroke of many designs
  (``backend="auto"``: the compiled kernel when numba is installed).
* :mod:`biqs.design.stream` and :mod:`biqs.design.kernels` — the numba RK4 over
  designs that streams those metrics without keeping time histories.
* :mod:`biqs.design.periodic_metrics` — natural frequency, resonance peaks and
  transmissibility of many designs.
"""

from .impulse_metrics import impulse_metrics
from .metrics import METRICS, STATUS, MetricBatch
from .periodic_metrics import periodic_metrics

__all__ = ["impulse_metrics", "periodic_metrics", "MetricBatch", "METRICS", "STATUS"]
