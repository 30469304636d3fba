"""The result of an identification: :class:`FitResult`.

It carries the estimate with its uncertainty (values, standard errors, 95 %
intervals, correlations, condition), the residual and the information
criteria, the status and the warnings, the fitted model, the records and the
model's predictions of them, and what the search did (its starts and its
evaluations); it owns its summaries: :meth:`FitResult.summary` (text),
:meth:`FitResult.as_dict` (the ``fit.json`` of ``biqs fit``),
:meth:`FitResult.residual_rows` (``residuals.csv``), :meth:`FitResult.design`
(the fitted design's keys, as a design file writes them), :meth:`FitResult.to_xarray`
and :meth:`FitResult.to_dataframe`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..models.base import Isolator
from ..status import Status
from .problem import Channel
from .records import CHANNEL_UNITS, Record, TimeRecord

__all__ = ["FitResult", "ParameterEstimate", "LocalFit"]


@dataclass(frozen=True)
class ParameterEstimate:
    """One free parameter's estimate.

    Attributes
    ----------
    name, units : str
    value, std : float
        The estimate and its standard error.
    ci95 : (float, float)
        Its 95 % interval (linearised; the bootstrap's percentiles when one was run).
    bounds : (float, float)
        The search's bounds.
    """

    name: str
    units: str
    value: float
    std: float
    ci95: tuple[float, float]
    bounds: tuple[float, float]

    @property
    def at_bound(self) -> bool:
        """Whether the estimate lies on (within 1e-6 of the width of) a bound."""
        lo, hi = self.bounds
        return min(self.value - lo, hi - self.value) <= 1e-6 * (hi - lo)


@dataclass(frozen=True)
class LocalFit:
    """One local least-squares run of the multi-start search.

    Attributes
    ----------
    start, end : ndarray (p,)
        Where it started and where it ended (the parameters' units).
    cost : float
        ``r.r / 2`` at its end.
    iterations : int
        Residual evaluations of :func:`scipy.optimize.least_squares`.
    message : str
        Why it stopped, in biqs's words (e.g. ``"converged: the cost changed by
        less than 1e-08 (relative) in a step"``).
    """

    start: np.ndarray
    end: np.ndarray
    cost: float
    iterations: int
    message: str


def _plain(x: float) -> float | None:
    return None if not math.isfinite(x) else float(x)


@dataclass(frozen=True)
class FitResult:
    """An identified model with its uncertainty (module docstring).

    Attributes
    ----------
    concept : str
        The catalogue name of the model's concept; ``options`` its options.
    free : tuple of str
    parameters : dict of str to ParameterEstimate
    values : dict of str to float
        Every design parameter of the fitted design.
    correlation, covariance : ndarray (p, p)
    condition : float
        Of the column-scaled Jacobian at the optimum.
    residual_rms : float
        RMS of the weighted residual ``(model - data) / sigma`` (about 1 when the
        model explains the data to their noise).
    chi2 : float
        Its sum of squares; ``samples`` the residual's entries, ``dof = samples - p``.
    aic, bic : float
        ``N ln(chi2 / N) + 2 p`` and ``N ln(chi2 / N) + p ln N``.
    status : Status
        ``OK`` or ``NOT_CONVERGED`` (the local search did not converge).
    message : str
        Why the best local search stopped (:attr:`LocalFit.message`).
    warnings : tuple of str
        Identifiability, estimates on a bound, a changed HB order.
    model : Isolator
        The fitted design.
    records, channels : tuple
        The records, and every channel with its noise level.
    predictions : tuple of dict
        Per record, the fitted model's channels (arrays (n,)).
    fits : tuple of LocalFit
        The local runs of the multi-start search (the best first).
    screened : int
        Sobol points screened before them.
    evaluations : int
        Designs evaluated in all.
    bootstrap : ndarray (S, p) or None
        The bootstrap replicas' estimates, when asked for.
    """

    concept: str
    options: dict
    free: tuple[str, ...]
    parameters: dict
    values: dict
    correlation: np.ndarray
    covariance: np.ndarray
    condition: float
    residual_rms: float
    chi2: float
    samples: int
    dof: int
    aic: float
    bic: float
    status: Status
    message: str
    warnings: tuple[str, ...]
    model: Isolator = field(repr=False)
    records: tuple[Record, ...] = field(repr=False)
    channels: tuple[Channel, ...] = field(repr=False)
    predictions: tuple[dict, ...] = field(repr=False)
    fits: tuple[LocalFit, ...] = field(repr=False)
    screened: int = 0
    evaluations: int = 0
    bootstrap: np.ndarray | None = field(default=None, repr=False)

    # ---------------------------------------------------------------- views
    def value(self, name: str) -> float:
        """The estimate of free parameter ``name``."""
        return self.parameters[name].value

    def channel_rms(self) -> dict[str, float]:
        """RMS of ``model - data`` per channel, in its units (key ``"record:channel"``)."""
        out = {}
        for c in self.channels:
            e = self.predictions[c.record][c.name] - c.data
            out[f"{self.records[c.record].name}:{c.name}"] = float(np.sqrt(np.mean(e * e)))
        return out

    def design(self) -> dict[str, float | str]:
        """The fitted design as a design file holds it: ``isolator``, its options, and every
        parameter (the BIQS angle as ``theta0_deg``)."""
        out: dict[str, float | str] = {"isolator": self.concept}
        out.update({k: v for k, v in self.options.items() if k in ("form", "force")})
        for name, value in self.values.items():
            if name == "theta0":
                out["theta0_deg"] = math.degrees(value)
            elif name == "n":
                out[name] = int(round(value))
            else:
                out[name] = value
        return out

    def summary(self) -> str:
        """The estimate in a few lines of text."""
        sizes = "; ".join(f"{r.samples:,} sample{'s' * (r.samples != 1)} of "
                          f"{len(r.channel_names)} channel{'s' * (len(r.channel_names) != 1)}"
                          for r in self.records)
        count = len(self.records)
        lines = [f"{self.concept} fitted to {count} record{'s' * (count != 1)} ({sizes}): "
                 f"{self.status.label} ({self.message})"]
        for p in self.parameters.values():
            lo, hi = p.ci95
            lines.append(f"  {p.name:10s} {p.value:12.6g} +- {p.std:.3g} {p.units:6s} "
                         f"95 % [{lo:.6g}, {hi:.6g}]")
        lines.append(f"  weighted residual rms {self.residual_rms:.4g}, AIC {self.aic:.6g}, "
                     f"BIC {self.bic:.6g}")
        for c in self.channels:
            lines.append(f"  {self.records[c.record].name}:{c.name} noise {c.sigma:.3g} "
                         f"{CHANNEL_UNITS[c.name]} ({c.source})")
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)

    def as_dict(self) -> dict:
        """Plain data for JSON (``fit.json``): NaN and infinity as None."""
        return {
            "isolator": self.concept,
            "options": {k: (list(v) if isinstance(v, tuple) else v)
                        for k, v in self.options.items()},
            "parameters": {p.name: {"value": p.value, "std": _plain(p.std),
                                    "ci95": [_plain(p.ci95[0]), _plain(p.ci95[1])],
                                    "units": p.units, "bounds": list(p.bounds)}
                           for p in self.parameters.values()},
            "correlation": [[_plain(x) for x in row] for row in self.correlation.tolist()],
            "condition": _plain(self.condition),
            "residual_rms": self.residual_rms,
            "channel_rms": self.channel_rms(),
            "noise": {f"{self.records[c.record].name}:{c.name}": {"sigma": c.sigma,
                                                                  "source": c.source}
                      for c in self.channels},
            "chi2": self.chi2, "samples": self.samples, "dof": self.dof,
            "aic": self.aic, "bic": self.bic,
            "status": self.status.label, "message": self.message,
            "warnings": list(self.warnings),
            "design": self.design(),
            "starts": [{"start": f.start.tolist(), "end": f.end.tolist(), "cost": f.cost,
                        "iterations": f.iterations} for f in self.fits],
            "screened": self.screened, "evaluations": self.evaluations,
            "records": [{"name": r.name, "kind": r.kind, "samples": r.samples,
                         "channels": list(r.channel_names), "load": r.describe_load()}
                        for r in self.records],
        }

    def residual_rows(self) -> dict[str, list]:
        """Columns of ``residuals.csv``: every sample of every channel with the model's value
        and the residual ``data - model`` (and divided by the noise level)."""
        cols: dict[str, list] = {"record": [], "channel": [], "x": [], "measured": [],
                                 "model": [], "residual": [], "weighted": []}
        for c in self.channels:
            record = self.records[c.record]
            x = record.t if isinstance(record, TimeRecord) else record.omega
            m = self.predictions[c.record][c.name]
            cols["record"] += [record.name] * x.size
            cols["channel"] += [c.name] * x.size
            cols["x"] += x.tolist()
            cols["measured"] += c.data.tolist()
            cols["model"] += m.tolist()
            cols["residual"] += (c.data - m).tolist()
            cols["weighted"] += ((c.data - m) / c.sigma).tolist()
        return cols

    def to_dataframe(self):
        """The estimates as a table (one row per free parameter)."""
        import pandas as pd

        rows = [{"parameter": p.name, "value": p.value, "std": p.std, "ci95_low": p.ci95[0],
                 "ci95_high": p.ci95[1], "units": p.units} for p in self.parameters.values()]
        return pd.DataFrame(rows).set_index("parameter")

    def to_xarray(self):
        """The estimates, their correlation, and every record's data and fit as a Dataset.

        Dimension ``parameter`` (and ``parameter_2`` for the correlation); per record
        ``i`` a dimension ``t_i`` or ``omega_i`` with variables ``measured_i_<channel>`` and
        ``model_i_<channel>``; units in the attributes.
        """
        import xarray as xr

        names = list(self.free)
        est = list(self.parameters.values())
        ds = xr.Dataset(
            {"value": ("parameter", [p.value for p in est]),
             "std": ("parameter", [p.std for p in est]),
             "ci95_low": ("parameter", [p.ci95[0] for p in est]),
             "ci95_high": ("parameter", [p.ci95[1] for p in est]),
             "correlation": (("parameter", "parameter_2"), self.correlation)},
            coords={"parameter": names, "parameter_2": names})
        ds["value"].attrs.update(long_name="estimate", units=[p.units for p in est])
        ds["std"].attrs.update(long_name="standard error")
        ds["correlation"].attrs.update(long_name="correlation of the estimates", units="1")
        for i, record in enumerate(self.records):
            dim = f"t_{i}" if isinstance(record, TimeRecord) else f"omega_{i}"
            x = record.t if isinstance(record, TimeRecord) else record.omega
            ds = ds.assign_coords({dim: x})
            ds[dim].attrs["units"] = CHANNEL_UNITS[dim.split("_")[0]]
            for name, data in record.channels.items():
                for what, values in (("measured", data), ("model", self.predictions[i][name])):
                    key = f"{what}_{i}_{name}"
                    ds[key] = (dim, values)
                    ds[key].attrs.update(units=CHANNEL_UNITS[name], long_name=f"{what} {name}")
        ds.attrs.update(isolator=self.concept, status=int(self.status), message=self.message,
                        residual_rms=self.residual_rms, aic=self.aic, bic=self.bic,
                        warnings="; ".join(self.warnings))
        return ds
