"""A claim and its verdict; the table of the paper's values; the checker that joins them.

The paper's values live in ``claims.csv`` (package data), one row per claim:
``id, where, quantity, paper_value, tolerance, unit`` (``paper_value`` and
``tolerance`` empty for a trend).  A section module computes each claim's value
and hands it to a :class:`Checker`, which looks the claim up in the table and
gives the verdict: a number is *reproduced* when
``|computed - paper| / |paper| <= tolerance``, a trend when it holds.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from importlib import resources

import numpy as np

from ...errors import ParameterError
from ..compute import ResponseCache

__all__ = ["Claim", "PaperValue", "load_table", "Checker", "number_claim", "trend_claim",
           "TOLERANCE", "fmt", "monotone"]

#: Default tolerance of the table: numbers read off plots or printed with 2-3 digits.
TOLERANCE = 0.02


@dataclass(frozen=True)
class Claim:
    """One claim of the paper and its computed verdict."""

    id: str
    where: str
    quantity: str
    paper_value: float | None
    computed_value: float | str | None
    relative_difference: float | None
    verdict: str
    explanation: str
    tolerance: float | None
    method: str


@dataclass(frozen=True)
class PaperValue:
    """One row of ``claims.csv``: where the paper says what, with which tolerance."""

    id: str
    where: str
    quantity: str
    value: float | None
    tolerance: float | None
    unit: str

    @property
    def label(self) -> str:
        """The quantity with its unit, e.g. ``"|y1|max (m)"``."""
        return f"{self.quantity} ({self.unit})" if self.unit else self.quantity


def load_table() -> dict[str, PaperValue]:
    """The paper's values by claim id, read from the package's ``claims.csv``."""
    text = resources.files(__package__).joinpath("claims.csv").read_text()
    table = {}
    for row in csv.DictReader(io.StringIO(text)):
        table[row["id"]] = PaperValue(row["id"], row["where"], row["quantity"],
                                      float(row["paper_value"]) if row["paper_value"] else None,
                                      float(row["tolerance"]) if row["tolerance"] else None,
                                      row["unit"])
    return table


def number_claim(cid: str, where: str, quantity: str, paper: float, computed: float, method: str,
                 explain_differs: str = "", tol: float = TOLERANCE, explain_ok: str = "") -> Claim:
    """The verdict on a number: reproduced when within ``tol`` (relative) of ``paper``."""
    rel = abs(computed - paper) / abs(paper)
    ok = rel <= tol
    return Claim(cid, where, quantity, float(paper), float(computed), float(rel),
                 "reproduced" if ok else "differs",
                 explain_ok if ok else (explain_differs or "computed value stands"), tol, method)


def trend_claim(cid: str, where: str, quantity: str, holds: bool, computed: str, method: str,
                explain_differs: str = "", explain_ok: str = "") -> Claim:
    """The verdict on a trend (``holds``), with what was computed as text."""
    return Claim(cid, where, quantity, None, computed, None,
                 "reproduced" if holds else "differs",
                 explain_ok if holds else explain_differs, None, method)


class Checker:
    """Joins computed values to the table: ``number`` and ``trend`` return a :class:`Claim`.

    ``cache`` holds the run's computations (shared with the figures).
    """

    def __init__(self, cache: ResponseCache | None = None,
                 table: dict[str, PaperValue] | None = None) -> None:
        self.cache = ResponseCache() if cache is None else cache
        self.table = load_table() if table is None else table

    def row(self, cid: str) -> PaperValue:
        """The table row of claim ``cid``."""
        if cid not in self.table:
            raise ParameterError(f"claim id {cid!r} is not in claims.csv")
        return self.table[cid]

    def paper(self, cid: str) -> float:
        """The paper's value of claim ``cid``."""
        value = self.row(cid).value
        if value is None:
            raise ParameterError(f"claim {cid!r} has no paper value in claims.csv")
        return value

    def number(self, cid: str, computed: float, method: str, explain_differs: str = "",
               explain_ok: str = "", paper: float | None = None) -> Claim:
        """A numerical claim; ``paper`` only for a claim that compares with a computed value
        (its table row has no paper value)."""
        row = self.row(cid)
        target = row.value if paper is None else paper
        if target is None or row.tolerance is None:
            raise ParameterError(f"claim {cid!r} needs a paper value and a tolerance")
        return number_claim(cid, row.where, row.label, target, computed, method,
                            explain_differs, row.tolerance, explain_ok)

    def trend(self, cid: str, holds: bool, computed: str, method: str, explain_differs: str = "",
              explain_ok: str = "") -> Claim:
        """A stated trend and whether it holds."""
        row = self.row(cid)
        return trend_claim(cid, row.where, row.label, bool(holds), computed, method,
                           explain_differs, explain_ok)


def fmt(values) -> str:
    """Numbers as ``"a, b, c"`` with four significant digits."""
    return ", ".join(f"{v:.4g}" for v in values)


def monotone(values, increasing: bool) -> bool:
    """Whether ``values`` are strictly increasing (or decreasing)."""
    d = np.diff(np.asarray(values, dtype=float))
    return bool(np.all(d > 0) if increasing else np.all(d < 0))
