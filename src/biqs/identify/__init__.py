"""Identification from measurements: fit an isolator's parameters to measured records.

A designer who builds a prototype measures it — an impact test, a stepped
sine — and must know its real stiffness and damping before trusting any
prediction.  :func:`fit` (``biqs.fit``) identifies any free parameters of any
concept from time records (:class:`TimeRecord`: accelerations or displacements
after an impulse or a measured force) and frequency records
(:class:`FrequencyRecord`: amplitudes or the transmissibility along a sweep),
read from CSV by :func:`read_record` (several, with their loads shared out:
:func:`read_records`), and returns a :class:`FitResult` with the estimate,
its standard errors, 95 % intervals and correlations, and a warning where the
records cannot tell parameters apart.  :func:`compare_models` fits
several concepts to the same records and ranks them; :func:`restoring_force`
gives the nonparametric restoring-force surface of a record.

The package sits at the design layer: it evaluates the models through the
batched analyses (:mod:`biqs.analysis`) and the batch models of the concept
catalogue (:mod:`biqs.models.concepts`).
"""

from .estimate import fit
from .record_files import read_record, read_records
from .records import FrequencyRecord, TimeRecord
from .result import FitResult, ParameterEstimate
from .selection import ModelComparison, compare_models
from .surface import RestoringForce, restoring_force

__all__ = ["fit", "FitResult", "ParameterEstimate", "TimeRecord", "FrequencyRecord",
           "read_record", "read_records", "compare_models", "ModelComparison", "restoring_force",
           "RestoringForce"]
