"""Design at scale: metrics of many designs without their time histories.

* :mod:`biqs.design.metrics` — the metrics a study computes, their units, and
  the design status codes.
* :mod:`biqs.design.impulse_metrics` — impulse metrics and stroke of many designs
  (``backend="auto"``: the compiled kernel when numba is installed).
* :mod:`biqs.design.stream` and :mod:`biqs.design.kernels` — the numba RK4 over
  designs that streams those metrics without keeping time histories.
* :mod:`biqs.design.periodic_metrics` — natural frequency, resonance peaks and
  transmissibility of many designs; batched by :mod:`~biqs.design.batch_hb`
  (HB equations of many designs), :mod:`~biqs.design.batch_force` (the exact
  force, compiled), :mod:`~biqs.design.batch_newton` (Newton on them,
  compiled), :mod:`~biqs.design.batch_sweep` (sweeps),
  :mod:`~biqs.design.batch_refine` (refined maxima, with the curves' amplitudes
  compiled in :mod:`~biqs.solvers.hb_amplitude`) and
  :mod:`~biqs.design.batch_periodic` (a chunk's metrics).
* :mod:`biqs.design.space` — :class:`DesignSpace`: which designs, chunk by chunk.
* :mod:`biqs.design.config` — :class:`StudyConfig` and its TOML file.
* :mod:`biqs.design.study` — :func:`run_study`: the engine (serial or Dask).
* :mod:`biqs.design.objectives` and :mod:`biqs.design.optimize` —
  :func:`optimize`: the best design or a Pareto front under metric limits.
* :mod:`biqs.design.sobol` — :func:`sensitivity`: Sobol' indices of the metrics.
* :mod:`biqs.design.monte_carlo` — :func:`robustness`: Monte Carlo over the
  impulse and the tolerances of one design.
* :mod:`biqs.design.uq_config` — their ``[sensitivity]``, ``[uncertainty]``
  and ``[constraints]`` tables.
* :mod:`biqs.design.store` — the study's zarr store, :func:`open_study`,
  :func:`export_netcdf`.
"""

from .impulse_metrics import impulse_metrics
from .metrics import METRICS, STATUS, MetricBatch
from .periodic_metrics import periodic_metrics
from .space import DesignSpace
from .config import FrequencySettings, ImpulseSettings, StudyConfig, load_config, parse_config
from .store import export_netcdf, open_study
from .study import StudySummary, run_study
from .objectives import (Constraint, OptimizationConfig, load_optimization_config,
                         parse_optimization_config)
from .optimize import OptimizationResult, optimize, reference_metrics
from .uq_config import (RobustnessConfig, SensitivityConfig, load_robustness_config,
                        load_sensitivity_config)
from .sobol import SobolResult, sensitivity
from .monte_carlo import RobustnessResult, robustness

__all__ = ["impulse_metrics", "periodic_metrics", "MetricBatch", "METRICS", "STATUS",
           "DesignSpace", "StudyConfig", "ImpulseSettings", "FrequencySettings", "load_config",
           "parse_config", "run_study", "StudySummary", "open_study", "export_netcdf",
           "optimize", "OptimizationResult", "OptimizationConfig", "Constraint",
           "load_optimization_config", "parse_optimization_config", "reference_metrics",
           "sensitivity", "SobolResult", "SensitivityConfig", "load_sensitivity_config",
           "robustness", "RobustnessResult", "RobustnessConfig", "load_robustness_config"]
