"""Sections 4.4.4-4.5: the displacement transmissibility (Fig. 15), the SMD comparison
(Fig. 17) and nonlinear against linear damping (Fig. 18)."""

from __future__ import annotations

import numpy as np

from ..compute import CONVERGED_ORDER, PAPER_ORDER, grid
from ..values import REF, STUDY_VALUES
from .record import Checker, Claim

__all__ = ["claims"]

HB = f"HB{CONVERGED_ORDER}"


def _td(ck: Checker, name: str) -> np.ndarray:
    """``T_d`` of each design of the study of ``name``, shape (3, K)."""
    return np.array([ck.cache.frf(REF.replace(**{name: v})).transmissibility
                     for v in STUDY_VALUES[name]])


def _section_4_4_4(ck: Checker) -> list[Claim]:
    out = []
    w_all = grid("main")
    for name, increasing in (("n", False), ("theta0", True), ("m2", False)):
        steps = np.diff(_td(ck, name)[:, w_all > 3.0], axis=0)
        out.append(ck.trend(f"td-{name}", np.all(steps > 0 if increasing else steps < 0),
                            f"T_d ordered by {name} for omega > 3", HB))
    for name, limit in (("l", 5.0), ("c", 3.5)):
        td = _td(ck, name)
        low = (w_all < limit) & (w_all > 2.0)
        spread = float(np.max(np.ptp(td[:, low], axis=0) / td[0, low]))
        out.append(ck.trend(f"td-{name}-low", spread < 0.05,
                            f"largest spread {100 * spread:.3g} % on 2 < omega < {limit}",
                            f"{HB} (the peak near omega ~ 1 excluded)",
                            "the curves separate before the stated frequency"))
    for name, increasing in (("l", False), ("c", True)):
        steps = np.diff(_td(ck, name)[:, w_all > 15], axis=0)
        out.append(ck.trend(f"td-{name}-high", np.all(steps > 0 if increasing else steps < 0),
                            f"T_d ordered by {name} for omega > 15", HB))
    td = _td(ck, "m1")
    mask = w_all > 2
    spread = float(np.max(np.ptp(td[:, mask], axis=0) / td[0, mask]))
    out.append(ck.trend("td-m1", spread < 0.1, f"largest spread {100 * spread:.3g} % for omega > 2",
                        HB))
    return out


def _section_4_5(ck: Checker) -> list[Claim]:
    cache, out = ck.cache, []
    td_b5 = cache.refined_max(REF)
    td_b1 = cache.refined_max(REF, form="taylor", order=PAPER_ORDER)
    td_s = cache.refined_max(REF, isolator="smd")
    td_s29 = cache.refined_max(REF.replace(c=0.29), isolator="smd")
    fine_grid = np.linspace(0.3, 30.0, 1000)
    # the largest sampled value, on purpose: what a plot of the grid shows
    td_grid = float(np.max(cache.frf(REF, form="taylor", order=PAPER_ORDER,
                                     omega=fine_grid).transmissibility))
    hb1_note = (f"only the converged response reproduces it: the paper's method (HB1, Taylor) "
                f"gives {td_b1[1]:.4g} at omega = {td_b1[0]:.4g}, because the T_d peak sits at the "
                "anti-resonance of y1, where the first harmonic of y1 nearly cancels")
    out.append(ck.number("fig17-td-max-biqs", td_b5[1], f"{HB}, exact model, refined near omega ~ 1",
                         f"the T_d peak sits at the anti-resonance of y1 (omega = {td_b5[0]:.4g}), "
                         f"where HB1 is least accurate: HB1 (Taylor) gives {td_b1[1]:.4g} at omega "
                         f"= {td_b1[0]:.4g}, {HB} {td_b5[1]:.4g}. The sharp peak also needs a fine "
                         f"grid: on the {fine_grid.size}-point grid of {fine_grid[0]:g}..{fine_grid[-1]:g} "
                         f"HB1 shows {td_grid:.3g}", hb1_note))
    out.append(ck.number("fig17-td-max-smd", td_s[1], "closed-form linear response (HB exact), refined",
                         f"the SMD's T_d has a closed form; its maximum is {td_s[1]:.4g} at omega = "
                         f"{td_s[0]:.4g} (the paper's value is probably read off a coarse grid)"))
    out.append(ck.trend("fig17-biqs-better", td_b5[1] < td_s[1],
                        f"BIQS {td_b5[1]:.4g} (HB1: {td_b1[1]:.4g}), SMD {td_s[1]:.4g}", HB,
                        "with HB1 on a coarse grid the BIQS peak can even appear above the SMD's"))
    out.append(ck.number("fig17-smd-c029", td_s29[1], "ratio of the two refined maxima",
                         "the SMD needs a different c to match the converged BIQS peak",
                         paper=td_b5[1]))
    f_b = cache.frf(REF)
    f_s29 = cache.frf(REF.replace(c=0.29), isolator="smd")
    hi = f_b.omega > 10
    out.append(ck.trend("fig17-smd-high-frequency",
                        np.all(f_s29.transmissibility[hi] > f_b.transmissibility[hi]),
                        f"T_d ratio SMD/BIQS at omega = {f_b.omega[-1]:g}: "
                        f"{f_s29.transmissibility[-1] / f_b.transmissibility[-1]:.3g}", HB))
    f_nl = cache.frf(REF, form="taylor")
    f_l = cache.frf(REF, form="taylor-linear-damping")
    lowf = f_nl.omega < 2
    dev = float(np.max(np.abs(f_nl.transmissibility[lowf] / f_l.transmissibility[lowf] - 1)))
    out.append(ck.trend("fig18-agree-low", dev < 0.05,
                        f"largest difference {100 * dev:.3g} % for omega < 2", f"{HB}, Taylor forms"))
    hi = f_nl.omega > 10
    ratio = f_l.transmissibility[hi] / f_nl.transmissibility[hi]
    gain = float(np.median(ratio))
    out.append(ck.trend("fig18-nonlinear-better", gain > 1.05,
                        f"median T_d(linear)/T_d(nonlinear) = {gain:.4g} for omega > 10",
                        f"{HB}, Taylor forms",
                        "the two curves are within "
                        f"{100 * float(np.max(np.abs(ratio - 1))):.2g} % of each other above "
                        "omega = 10: the nonlinear damping terms g1..g3 matter only where |u| is "
                        "large, near resonance"))
    return out


def claims(ck: Checker) -> list[Claim]:
    """Sections 4.4.4 and 4.5."""
    return _section_4_4_4(ck) + _section_4_5(ck)
