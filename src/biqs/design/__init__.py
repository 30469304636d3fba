"""Design at scale: metrics of many designs without their time histories.

* :mod:`biqs.design.metrics` — the metrics a study computes, their units, and
  the design status codes.
* :mod:`biqs.design.impulse_metrics` — impulse metrics and stroke of many designs.
* :mod:`biqs.design.periodic_metrics` — natural frequency, resonance peaks and
  transmissibility of many designs; batched by :mod:`~biqs.design.batch_hb`
  (HB equations of many designs), :mod:`~biqs.design.batch_force` (the exact
  force, compiled), :mod:`~biqs.design.batch_sweep` (sweeps),
  :mod:`~biqs.design.batch_refine` (refined maxima) and
  :mod:`~biqs.design.batch_periodic` (a chunk's metrics).
"""

from .impulse_metrics import impulse_metrics
from .metrics import METRICS, STATUS, MetricBatch
from .periodic_metrics import periodic_metrics

__all__ = ["impulse_metrics", "periodic_metrics", "MetricBatch", "METRICS", "STATUS"]
