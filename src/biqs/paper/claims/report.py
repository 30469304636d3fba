"""The claims report: ``claims.json`` (every record) and ``claims.md`` (two GFM tables)."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..compute import ResponseCache
from ..values import REF
from .record import TOLERANCE, Claim

__all__ = ["write_report", "convergence_note", "hb_order_difference", "table_row", "counts"]

#: The grid on which HB5 and HB7 are compared (A_y1 of the reference design).
CONVERGENCE_GRID = np.linspace(0.5, 30, 120)


def hb_order_difference(cache: ResponseCache) -> tuple[float, float]:
    """Largest relative difference of ``A_y1`` between HB5 and HB7 on the reference design,
    and the frequency (rad/s) where it occurs (evidence that ``N = 5`` is converged)."""
    a5 = cache.frf(REF, omega=CONVERGENCE_GRID, order=5).amplitude_y1
    a7 = cache.frf(REF, omega=CONVERGENCE_GRID, order=7).amplitude_y1
    rel = np.abs(a5 / a7 - 1)
    k = int(np.argmax(rel))
    return float(rel[k]), float(CONVERGENCE_GRID[k])


def convergence_note(cache: ResponseCache | None = None) -> str:
    """How far HB5 is from HB7 on the reference curve, as a sentence."""
    rel, at = hb_order_difference(ResponseCache() if cache is None else cache)
    return (f"HB5 and HB7 differ by at most {rel:.1e} (relative, at omega = {at:.3g}) on A_y1 of "
            f"the reference design over omega = {CONVERGENCE_GRID[0]:g}..{CONVERGENCE_GRID[-1]:g}")


def counts(claims: list[Claim]) -> dict[str, int]:
    """``{"total": ..., "reproduced": ..., "differs": ...}``."""
    return {"total": len(claims),
            "reproduced": sum(c.verdict == "reproduced" for c in claims),
            "differs": sum(c.verdict == "differs" for c in claims)}


def write_report(out: str | Path, claims: list[Claim],
                 cache: ResponseCache | None = None) -> tuple[Path, Path]:
    """Write ``claims.json`` and ``claims.md`` into ``out``; return their paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    js = out / "claims.json"
    js.write_text(json.dumps([asdict(c) for c in claims], indent=2))
    n = counts(claims)
    header = ["id", "where", "quantity", "paper", "computed", "rel. diff."]
    lines = ["# The paper's claims, checked by computation", "",
             f"{n['total']} claims: **{n['reproduced']} reproduced**, **{n['differs']} differ**. "
             f"Numbers: tolerance {100 * TOLERANCE:g} % unless stated. {convergence_note(cache)}; "
             "HB values are HB5 of the exact model unless stated, the paper's HB1 (Taylor "
             "form) is given where it matters.", ""]
    for title, verdict, last in (("Claims that differ", "differs", "why"),
                                 ("Claims reproduced", "reproduced", "note")):
        lines += [f"## {title}", "", table_row(header + [last]), table_row(["---"] * 7)]
        lines += [_row(c) for c in claims if c.verdict == verdict]
        lines.append("")
    md = out / "claims.md"
    md.write_text("\n".join(lines))
    return js, md


def _row(c: Claim) -> str:
    paper = "trend" if c.paper_value is None else f"{c.paper_value:.4g}"
    comp = c.computed_value if isinstance(c.computed_value, str) else f"{c.computed_value:.4g}"
    rel = "" if c.relative_difference is None else f"{100 * c.relative_difference:.2g} %"
    return table_row([c.id, c.where, c.quantity, paper, comp, rel, c.explanation])


def table_row(cells: list[str]) -> str:
    """One GFM table row; a ``|`` inside a cell is escaped as ``\\|`` (it would split the
    cell, even inside backticks)."""
    return "| " + " | ".join(str(cell).replace("|", r"\|") for cell in cells) + " |"
